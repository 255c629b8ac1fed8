"""Cutting a stack at the seam where the lower object's flat walls end: a box set on an open square cup, a ball in
one and a square cup standing on a box come apart; a square cup, a box, a ball, a round cup and a tool alone stay
whole, and so do a box beside a taller ball or a taller cylinder. Each rule is one that can fail: a ball alone is
cut without the flat-face test (its sides' normals turn), the ball beside the box without the rule that the load
ends at the seam, and the cylinder beside it without the rule that no face runs through the seam.

The synthetic clouds are those of the concave-split tests (a Kinect at the robot's head, depth noise, the
pipeline's voxels and normals): :func:`test_perception_convexity._seen`; the stored segments are real
robot-regime percepts (development seeds 142, 113, 134, 104 and 114) that every other cut left whole.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from stored_segments import stored_segment
from test_perception_convexity import _TOOL, TABLE_Z, Surface, _ball, _box, _cup, _disc, _seen, _tube

from semantic_map.errors import InputError
from semantic_map.perception.seams import SeamSplit, find_seam, split_seams, vertical_faces


def _turned(surfaces: list[Surface], cx: float, cy: float, yaw_deg: float) -> list[Surface]:
    """The surfaces turned by ``yaw_deg`` about the vertical through (cx, cy)."""
    rot = Rotation.from_euler("z", yaw_deg, degrees=True)
    centre = np.array([cx, cy, 0.0])
    return [(rot.apply(p - centre) + centre, rot.apply(n)) for p, n in surfaces]


def _square_cup(
    cx: float, cy: float, side: float, h: float, z0: float = TABLE_Z, yaw_deg: float = 0.0,
    wall: float = 0.006, base: float = 0.012,
) -> list[Surface]:  # fmt: skip
    """An open square cup: four outer walls, four inner walls facing in, its floor and the rim's top."""
    inner = side - 2 * wall
    outer_walls = _box(cx, cy, side, side, h, z0)[:4]
    inner_walls = [(p, -n) for p, n in _box(cx, cy, inner, inner, h - base, z0 + base)[:4]]
    floor = _box(cx, cy, inner, inner, 0.0, z0 + base)[4]
    top, up = _box(cx, cy, side, side, h, z0)[4]
    on_rim = np.max(np.abs(top[:, :2] - [cx, cy]), axis=1) > inner / 2
    return _turned([*outer_walls, *inner_walls, floor, (top[on_rim], up[on_rim])], cx, cy, yaw_deg)


_CUP = _square_cup(0.6, 0.0, 0.08, 0.09, yaw_deg=20.0)
_BOX_ON_CUP = _turned(_box(0.6, 0.0, 0.1, 0.09, 0.06, TABLE_Z + 0.09), 0.6, 0.0, -15.0)
_CUP_ON_BOX = _square_cup(0.6, 0.0, 0.075, 0.07, TABLE_Z + 0.08, 25.0)


def _split(lower: list[Surface], load: list[Surface], config: SeamSplit | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(pieces, which voxels are the load's) of the two seen as one segment."""
    vox, normals, who = _seen([*lower, *load])
    return split_seams(vox, normals, config), who >= len(lower)


@pytest.mark.parametrize(
    "name, lower, load",
    [
        ("box set askew on a square cup", _CUP, _BOX_ON_CUP),
        ("ball in a square cup", _CUP, [_ball(0.6, 0.0, 0.05, TABLE_Z + 0.06)]),
        ("square cup on a box", _box(0.6, 0.0, 0.09, 0.07, 0.08), _CUP_ON_BOX),
    ],
)
def test_what_rests_on_a_flat_walled_object_is_cut_off_at_the_seam(name: str, lower: list, load: list) -> None:
    pieces, is_load = _split(lower, load)
    assert pieces.max() == 1, name
    assert np.mean(pieces[is_load] == 1) >= 0.85, name
    assert np.mean(pieces[~is_load] == 0) >= 0.95, name


@pytest.mark.parametrize(
    "name, surfaces",
    [
        ("square cup", _CUP),
        ("tall square cup", _square_cup(0.6, 0.0, 0.09, 0.13, yaw_deg=-30.0)),
        ("box", _box(0.6, 0.0, 0.08, 0.06, 0.1)),
        ("ball", [_ball(0.6, 0.0, 0.06, TABLE_Z)]),
        ("round cup", _cup(0.6, 0.0, 0.045, 0.09)),
        ("tool", _TOOL),
    ],
)
def test_an_object_alone_is_not_cut(name: str, surfaces: list) -> None:
    vox, normals, _ = _seen(surfaces)
    assert split_seams(vox, normals).max() == 0, name
    assert find_seam(vox, normals) is None, name


@pytest.mark.parametrize("where", ["beside", "behind"])
def test_a_ball_taller_than_the_box_beside_it_is_not_cut_because_it_goes_on_down(where: str) -> None:
    """A 12 cm ball against a 7 cm box (beside it or behind it as the camera sees them): the box's faces end at its
    top and the ball rises over it, but the ball's surface goes on down past that height; without the rule that
    the load ends at the seam the ball is torn in two."""
    box = _box(0.6, 0.0, 0.07, 0.07, 0.07)
    ball = [_ball(0.6, 0.095, 0.06, TABLE_Z) if where == "beside" else _ball(0.695, 0.0, 0.06, TABLE_Z)]
    pieces, _ = _split(box, ball)
    assert pieces.max() == 0
    no_rule, _ = _split(box, ball, SeamSplit(max_through_points=10_000))
    assert no_rule.max() == 1


@pytest.mark.parametrize("cx, cy", [(0.6, 0.066), (0.666, 0.0)])
def test_a_cylinder_taller_than_the_box_beside_it_is_not_cut_as_its_wall_runs_through(cx: float, cy: float) -> None:
    """A 12 cm cylinder, 3 cm in radius, against a 7 cm box (beside it, behind it): the chords of its wall pass for
    flat faces running from the table past the box's top, so there is no seam; without that rule its top is cut."""
    box = _box(0.6, 0.0, 0.07, 0.07, 0.07)
    cylinder = [_tube(cx, cy, 0.03, TABLE_Z, TABLE_Z + 0.12), _disc(cx, cy, 0.03, TABLE_Z + 0.12)]
    pieces, _ = _split(box, cylinder)
    assert pieces.max() == 0
    no_rule, _ = _split(box, cylinder, SeamSplit(crossing_m=1.0))
    assert no_rule.max() == 1


def test_a_box_has_flat_faces_and_a_ball_none() -> None:
    """A box beside the camera's line of sight shows two faces (normals -x and -y), each standing from the table to
    its top; a ball shows none, because its sides' normals turn with height."""
    vox, normals, _ = _seen(_box(0.6, 0.1, 0.08, 0.06, 0.1))
    faces = vertical_faces(vox, normals)
    big = [f for f in faces if len(f.inliers) >= 60]
    assert sorted(round(f.azimuth_deg / 90.0) % 4 for f in big) == [2, 3]  # 180 and -90 degrees
    for f in big:
        assert abs(f.bottom_m - TABLE_Z) <= 0.01 and abs(f.top_m - (TABLE_Z + 0.1)) <= 0.01
        assert f.turn <= 0.2  # a ball's side turns by its height over its radius, 0.5 and more
    vox, normals, _ = _seen([_ball(0.6, 0.0, 0.06, TABLE_Z)])
    assert vertical_faces(vox, normals) == []
    assert vertical_faces(vox, normals, SeamSplit(max_face_turn=10.0))  # the flat-face test is what rejects them


def _segment(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(voxels, normals, which voxels are the load's) of one stored robot-regime segment."""
    return stored_segment("seam_segments.npz", name, "is_load")


@pytest.mark.parametrize("name", ["box_on_square_cup", "ball_in_square_cup", "square_cup_on_box", "cup_under_strips"])
def test_real_stacks_come_apart_at_the_seam(name: str) -> None:
    """A box on a square cup (seed 142), a ball in one (113), a square cup on a box (134), and a round cup with a
    neighbour's strips seen over its rim (114): the load is cut off, the object under it kept whole."""
    points, normals, is_load = _segment(name)
    pieces = split_seams(points, normals)
    assert np.mean(pieces[is_load] == 1) >= 0.85, name
    assert np.mean(pieces[~is_load] == 0) >= 0.95, name


def test_a_real_ball_alone_is_cut_only_without_both_the_flat_face_and_the_load_end_rules() -> None:
    """A 12 cm ball alone (seed 104): chords of its sides pass for faces only without the flat-face test, and the
    seam they give is refused by the rule that the load ends at the seam; each rule alone keeps it whole."""
    points, normals, _ = _segment("lone_ball")
    assert split_seams(points, normals).max() == 0
    assert split_seams(points, normals, SeamSplit(max_face_turn=10.0)).max() == 0
    assert split_seams(points, normals, SeamSplit(max_through_points=10_000)).max() == 0
    assert split_seams(points, normals, SeamSplit(max_face_turn=10.0, max_through_points=10_000)).max() == 1


def test_the_cut_is_deterministic_and_independent_of_voxel_order() -> None:
    points, normals, _ = _segment("box_on_square_cup")
    first = split_seams(points, normals)
    assert np.array_equal(first, split_seams(points, normals))
    order = np.random.default_rng(5).permutation(len(points))
    assert np.array_equal(split_seams(points[order], normals[order]), first[order])


@pytest.mark.parametrize(
    "bad, word",
    [
        ({"offset_step_m": 0.0}, "offset_step_m"),
        ({"max_wall_tilt_deg": 90.0}, "max_wall_tilt_deg"),
        ({"clearance_m": -0.001}, "lengths"),
        ({"max_face_turn": -1.0}, "max_face_turn"),
        ({"min_load_points": 0}, "min_load_points"),
        ({"max_through_points": 0}, "max_through_points"),
        ({"through_angle_deg": 90.0}, "through_angle_deg"),
    ],
)
def test_bad_parameters_are_refused_with_their_names(bad: dict, word: str) -> None:
    with pytest.raises(InputError, match=word):
        SeamSplit(**bad)


def test_bad_input_is_refused_with_what_to_pass() -> None:
    with pytest.raises(InputError, match=r"split_seams needs .* pass the segment's voxels and their normals"):
        split_seams(np.zeros((10, 3)), np.zeros((9, 3)))
    with pytest.raises(InputError, match="vertical_faces needs"):
        vertical_faces(np.zeros((10, 2)), np.zeros((10, 2)))
