"""Cutting a plate out of a segment: a tool or a box set against a dish's rim, a tool lying across it and a small
ball on its floor come apart from the dish; a dish alone (whole or partly hidden), a cup, a wide ball, a box and a
tool stay whole. Each acceptance rule is one that can fail: on real robot-regime percepts the plate is cut only
because the ridge test is left out (with the cylinder cut's ridge share it is not), a plate alone stays whole only
because its rim's top and edge go back to it (without the sliver rule they are cut off), and the small ball comes
off the floor only by the floor rule.

The synthetic clouds are those of the concave-split tests (a Kinect at the robot's head, depth noise, the
pipeline's voxels and normals): :func:`test_perception_convexity._seen`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from stored_segments import stored_segment
from test_perception_convexity import _TOOL, TABLE_Z, _ball, _box, _cup, _dish, _hidden_dish, _purity, _seen

from semantic_map.errors import InputError
from semantic_map.perception.convexity import ConvexSplit, split_concave
from semantic_map.perception.cylinders import CylinderSplit
from semantic_map.perception.plates import PlateSplit, find_plate, split_plates
from semantic_map.perception.visual import _PlateReads, _split_concave_but_plates

_DISH = _dish(0.6, 0.0)  # 14 cm across, 2.4 cm tall


@pytest.mark.parametrize(
    "name, other",
    [
        ("tool beside the dish", _box(0.6, 0.085, 0.12, 0.03, 0.02)),
        ("box set against the dish", _box(0.6, 0.1, 0.06, 0.06, 0.07)),
        ("tool laid across the dish", _box(0.6, 0.0, 0.17, 0.03, 0.02, TABLE_Z + 0.024)),
    ],
)
def test_what_touches_or_rests_on_a_dish_comes_apart_from_it(name: str, other: list) -> None:
    vox, normals, who = _seen([*_DISH, *other])
    owner = (who >= len(_DISH)).astype(int)
    pieces = split_plates(vox, normals)
    assert pieces.max() == 1, name
    assert _purity(pieces, owner) >= 0.85, name
    assert np.mean(pieces[owner == 0] == 1) >= 0.9, name  # the dish is the cut piece
    assert np.mean(pieces[owner == 1] == 0) >= 0.75, name  # what touched it keeps the label


def test_a_small_ball_on_a_dish_floor_comes_apart_by_the_floor_rule() -> None:
    """A ball 2.4 cm across on the dish's floor (9 mm up), beside a tool against its rim: the ball rises less than
    1.2 cm over the rim and stays inside it, so the rim rules would give it back to the plate; the floor rule cuts
    it off."""
    ball = [_ball(0.62, -0.02, 0.012, TABLE_Z + 0.009)]
    tool = _box(0.6, 0.085, 0.12, 0.03, 0.02)
    vox, normals, who = _seen([*_DISH, *ball, *tool])
    is_ball = who == len(_DISH)
    assert is_ball.sum() >= 12
    pieces = split_plates(vox, normals)
    assert np.mean(pieces[who < len(_DISH)] == 1) >= 0.9
    assert np.mean(pieces[is_ball] == 0) >= 0.7  # the ball is off the plate (its foot on the floor stays)
    no_floor_rule = split_plates(vox, normals, PlateSplit(min_floor_object_points=10_000))
    assert np.mean(no_floor_rule[is_ball] == 0) < 0.3  # without the floor rule it goes back to the plate


@pytest.mark.parametrize(
    "name, surfaces",
    [
        ("dish", _DISH),
        ("dish, far half hidden", _hidden_dish(0.6, 0.0, 0.0)),
        ("dish, a third hidden", _hidden_dish(0.6, 0.0, 0.025)),
        ("cup", _cup(0.6, 0.0, 0.045, 0.09)),
        ("ball as wide as a dish", [_ball(0.6, 0.0, 0.06, TABLE_Z)]),
        ("box", _box(0.6, 0.0, 0.14, 0.14, 0.025)),
        ("tool", _TOOL),
    ],
)
def test_an_object_alone_is_not_cut(name: str, surfaces: list) -> None:
    vox, normals, _ = _seen(surfaces)
    assert split_plates(vox, normals).max() == 0, name


def _segment(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(voxels, normals, which voxels are the plate's) of one stored robot-regime segment."""
    return stored_segment("plate_segments.npz", name, "is_plate")


@pytest.mark.parametrize("name", ["tool_beside_plate", "tool_across_plate", "box_against_plate"])
def test_robot_frames_plates_are_cut_without_the_ridge_test(name: str) -> None:
    """Real percepts of the robot regime (development seeds 124 scene 0, a thin tool lying against a plate; 125
    scene 3, a tool lying across one; 180 scene 1, a box against one): the segment the plate cut is given, its
    voxels, normals and which voxels are the plate's by the simulator's pixel ids. With the cylinder cut's ridge
    share the low rim is rejected (its ridge share is under 0.25); without the ridge test the plate comes out."""
    vox, normals, is_plate = _segment(name)
    with_ridge = PlateSplit(cylinder=replace(PlateSplit().cylinder, min_ridge_share=CylinderSplit().min_ridge_share))
    assert split_plates(vox, normals, with_ridge).max() == 0
    pieces = split_plates(vox, normals)
    assert pieces.max() == 1
    assert np.mean(pieces[is_plate] == 1) >= 0.95
    assert np.mean(pieces[~is_plate] == 0) >= 0.6


def test_robot_frames_a_lone_plate_stays_whole_by_the_sliver_rule() -> None:
    """A real plate alone (development seed 101 scene 2): the wall's inliers stop short of its rim's top, which
    without the sliver rule is cut off; with it, it goes back to the plate."""
    vox, normals, is_plate = _segment("lone_plate")
    assert is_plate.mean() >= 0.95
    assert split_plates(vox, normals).max() == 0
    assert split_plates(vox, normals, PlateSplit(sliver_reach_m=0.0, rise_m=0.0)).max() == 1


def test_find_plate_reads_a_dish_alone_as_one_plate_and_a_box_as_none() -> None:
    vox, normals, _ = _seen(_DISH)
    plate = find_plate(vox, normals)
    assert plate is not None and plate.all()
    vox, normals, who = _seen([*_DISH, *_box(0.6, 0.085, 0.12, 0.03, 0.02)])
    plate = find_plate(vox, normals)
    assert plate is not None and np.mean(plate[who < len(_DISH)]) >= 0.9 and np.mean(plate[who >= len(_DISH)]) <= 0.25
    vox, normals, _ = _seen(_box(0.6, 0.0, 0.14, 0.14, 0.025))
    assert find_plate(vox, normals) is None


def test_the_concave_split_leaves_a_whole_plate_alone() -> None:
    """A real plate alone (development seed 193 scene 4, the segment the concave split is given): the crease
    where its floor meets its rim is concave and the split cuts the plate in two there; the frame pipeline's
    concave stage asks the plate cut first and, the segment being one whole plate, leaves it whole."""
    vox, normals, is_plate = _segment("plate_alone_creased")
    assert is_plate.all()
    assert split_concave(vox, normals, ConvexSplit()).max() >= 1  # the failure the guard is for
    plate = find_plate(vox, normals)
    assert plate is not None and plate.all()
    assert _split_concave_but_plates(vox, normals, ConvexSplit(), _PlateReads(PlateSplit())).max() == 0
    assert _split_concave_but_plates(vox, normals, ConvexSplit(), None).max() >= 1  # no plate cut, no guard


def test_the_cut_is_deterministic_and_order_free() -> None:
    vox, normals, _ = _seen([*_DISH, *_box(0.6, 0.085, 0.12, 0.03, 0.02)])
    first = split_plates(vox, normals)
    np.testing.assert_array_equal(first, split_plates(vox, normals))
    perm = np.random.default_rng(5).permutation(len(vox))
    np.testing.assert_array_equal(split_plates(vox[perm], normals[perm]), first[perm])


def test_bad_parameters_and_inputs_are_named() -> None:
    with pytest.raises(InputError, match="rise_m"):
        PlateSplit(rise_m=-0.001)
    with pytest.raises(InputError, match="max_rim_height_m"):
        PlateSplit(max_rim_height_m=0.005)
    with pytest.raises(InputError, match="floor_tilt_deg"):
        PlateSplit(floor_tilt_deg=90.0)
    with pytest.raises(InputError, match=r"split_plates needs \(N, 3\) points and normals"):
        split_plates(np.zeros((10, 3)), np.zeros((9, 3)))
