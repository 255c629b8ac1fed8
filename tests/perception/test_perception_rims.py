"""Cutting a cup out of a stack at its rim or its foot: a box set on a cup and a tool laid across one come apart
from the cup, a cup standing on a box from the box; a cup, a cup with its handle, a closed cylinder, a box and a
cup beside a box stay whole.
Each acceptance rule is one that can fail: a flat lid on the rim stays with the cup only by the rise test; on
real robot-regime percepts the cup is cut only because the wall and ridge shares are lowered (with the cylinder
cut's own shares it is not).

The synthetic clouds are those of the concave-split tests (a Kinect at the robot's head, depth noise, the
pipeline's voxels and normals): :func:`test_perception_convexity._seen`.
"""

from __future__ import annotations

import numpy as np
import pytest
from stored_segments import stored_segment
from test_perception_convexity import TABLE_Z, _box, _cup, _disc, _purity, _rim, _seen, _tube

from semantic_map.errors import InputError
from semantic_map.perception.cylinders import CylinderSplit, split_cylinders
from semantic_map.perception.rims import RimSplit, split_rims

_CUP = _cup(0.6, 0.0, 0.035, 0.07)


def _lid(thickness: float) -> list:
    """A flat plate ``thickness`` thick lying on the cup's rim, a little wider than the cup."""
    return _box(0.6, 0.0, 0.085, 0.085, thickness, TABLE_Z + 0.07)


@pytest.mark.parametrize(
    "name, load",
    [
        ("box set on a cup", _box(0.6, 0.0, 0.06, 0.05, 0.04, TABLE_Z + 0.07)),
        ("tool laid across a cup", _box(0.6, 0.0, 0.018, 0.16, 0.02, TABLE_Z + 0.07)),
    ],
)
def test_what_rests_on_the_rim_comes_apart_from_the_cup(name: str, load: list) -> None:
    surfaces = [*_CUP, *load]
    vox, normals, who = _seen(surfaces)
    owner = (who >= len(_CUP)).astype(int)
    pieces = split_rims(vox, normals)
    assert pieces.max() == 1, name
    assert _purity(pieces, owner) >= 0.9, name
    # the cup is the cut piece, what rested on it keeps the segment's label (but for its foot over the mouth,
    # within top_margin_m of the rim, which goes with the cup)
    assert np.mean(pieces[owner == 0] == 1) >= 0.9, name
    assert np.mean(pieces[owner == 1] == 0) >= 0.8, name


@pytest.mark.parametrize(
    "name, surfaces",
    [
        ("cup", _CUP),
        ("cup with a handle", [*_CUP, *_box(0.6, -0.047, 0.008, 0.024, 0.042, TABLE_Z + 0.014)]),
        ("closed cylinder", [_tube(0.6, 0.0, 0.035, TABLE_Z, TABLE_Z + 0.09), _disc(0.6, 0.0, 0.035, TABLE_Z + 0.09)]),
        ("box", _box(0.6, 0.0, 0.06, 0.05, 0.07)),
        ("cup beside a taller box", [*_CUP, *_box(0.6, 0.075, 0.06, 0.06, 0.12)]),
    ],
)
def test_nothing_on_a_rim_is_not_cut(name: str, surfaces: list) -> None:
    vox, normals, _ = _seen(surfaces)
    assert split_rims(vox, normals).max() == 0, name


def test_a_flat_layer_on_the_rim_is_no_load_by_the_rise_test() -> None:
    vox, normals, _ = _seen([*_CUP, *_lid(0.004)])
    assert split_rims(vox, normals).max() == 0
    assert split_rims(vox, normals, RimSplit(min_load_rise_m=0.0)).max() == 1  # the rule is what keeps it whole


def _segment(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(voxels, normals, which voxels are the cut cup's) of one stored robot-regime segment."""
    return stored_segment("rim_segments.npz", name, "is_cup")


@pytest.mark.parametrize("name", ["box_on_cup", "tool_across_cup", "tool_on_cup"])
def test_robot_frames_cups_under_loads_are_cut_with_the_shares_lowered(name: str) -> None:
    """Real percepts of the robot regime (development seeds 124 scene 3, 140 scene 1, 110 scene 1: the segment
    the rim cut is given, its voxels, normals and which voxels are the cup's by the simulator's pixel ids). The
    cylinder cut rejects each cup (wall share 0.57-0.65 < 0.7; two of them by ridge share 0.29, 0.35 < 0.4 too);
    so does the rim cut with the
    cylinder cut's own shares; with the lowered shares the cup comes out."""
    vox, normals, is_cup = _segment(name)
    assert split_cylinders(vox, normals).max() == 0
    assert split_rims(vox, normals, RimSplit(cylinder=CylinderSplit(max_cylinders=1))).max() == 0
    pieces = split_rims(vox, normals)
    assert pieces.max() == 1
    assert np.mean(pieces[is_cup] == 1) >= 0.95
    assert np.mean(pieces[~is_cup] == 0) >= 0.8  # but for the load's foot over the mouth (top_margin_m)


def _cup_at(cx: float, cy: float, r: float, h: float, z0: float) -> list:
    """An open cup (6 mm wall, 12 mm floor) standing at height ``z0``."""
    return [
        _tube(cx, cy, r, z0, z0 + h),
        _tube(cx, cy, r - 0.006, z0 + 0.012, z0 + h, outward=False),
        _disc(cx, cy, r - 0.006, z0 + 0.012),
        _rim(cx, cy, r - 0.006, r, z0 + h),
    ]


def test_a_cup_standing_on_a_box_comes_off_it_by_the_support_rule() -> None:
    box = _box(0.6, 0.0, 0.09, 0.09, 0.08)
    cup = _cup_at(0.6, 0.0, 0.035, 0.07, TABLE_Z + 0.08)
    vox, normals, who = _seen([*box, *cup])
    upper = who >= len(box)
    pieces = split_rims(vox, normals)
    assert pieces.max() == 1
    assert np.mean(pieces[upper] == 1) >= 0.9 and np.mean(pieces[~upper] == 0) >= 0.9
    assert split_rims(vox, normals, RimSplit(min_support_height_m=None)).max() == 0  # the rule is what cuts it


@pytest.mark.parametrize("name", ["cup_on_box", "cup_on_cup"])
def test_robot_frames_cups_standing_on_supports_are_cut_by_the_support_rule(name: str) -> None:
    """Real percepts of the robot regime (development seeds 129 scene 2, a cup standing on a box whose top it
    mostly hides; 117 scene 4, a cup on a wider cup): the cylinder cut rejects the upper cup, the rim cut without
    the support rule finds nothing, with it the upper cup comes out."""
    vox, normals, upper = _segment(name)  # upper: the upper cup's voxels
    assert split_cylinders(vox, normals).max() == 0
    assert split_rims(vox, normals, RimSplit(min_support_height_m=None)).max() == 0
    pieces = split_rims(vox, normals)
    assert pieces.max() == 1
    assert np.mean(pieces[upper] == 1) >= 0.95
    assert np.mean(pieces[~upper] == 0) >= 0.9


def test_the_cut_is_deterministic_and_order_free() -> None:
    vox, normals, _ = _seen([*_CUP, *_box(0.6, 0.0, 0.06, 0.05, 0.04, TABLE_Z + 0.07)])
    first = split_rims(vox, normals)
    np.testing.assert_array_equal(first, split_rims(vox, normals))
    perm = np.random.default_rng(5).permutation(len(vox))
    np.testing.assert_array_equal(split_rims(vox[perm], normals[perm]), first[perm])


def test_bad_parameters_and_inputs_are_named() -> None:
    with pytest.raises(InputError, match="min_load_rise_m"):
        RimSplit(min_load_rise_m=-0.001)
    with pytest.raises(InputError, match="min_load_points"):
        RimSplit(min_load_points=0)
    with pytest.raises(InputError, match="min_support_height_m"):
        RimSplit(min_support_height_m=0.005)
    with pytest.raises(InputError, match=r"split_rims needs \(N, 3\) points and normals"):
        split_rims(np.zeros((10, 3)), np.zeros((9, 3)))
