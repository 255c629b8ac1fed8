"""Cutting an upright cylinder out of a segment: a cylinder against a box, two cylinders, a box on a cylinder
come apart; a cylinder, a cup with its handle, a box, a tool or a ball alone stay whole.

The clouds are those of the concave-split tests (a Kinect at the robot's head, depth noise, the pipeline's
voxels and normals): :func:`test_perception_convexity._seen`.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_perception_convexity import _TOOL, TABLE_Z, _ball, _box, _cup, _disc, _purity, _seen, _tube

from semantic_map.errors import InputError
from semantic_map.perception.cylinders import CylinderSplit, best_cylinder, fit_circle, split_cylinders


def _cylinder(cx: float, cy: float, r: float, h: float, z0: float = TABLE_Z) -> list:
    return [_tube(cx, cy, r, z0, z0 + h), _disc(cx, cy, r, z0 + h)]


def _cup_with_handle(cx: float, cy: float, r: float, h: float) -> list:
    # a handle of 8 mm bars sticking 2.4 cm out of the wall on the camera's side (-y), two thirds of the height
    return [*_cup(cx, cy, r, h), *_box(cx, cy - r - 0.012, 0.008, 0.024, 0.6 * h, TABLE_Z + 0.2 * h)]


def test_fit_circle_recovers_centre_and_radius() -> None:
    a = np.linspace(0.0, 2.0, 50)
    c, r = fit_circle(np.stack([0.6 + 0.04 * np.cos(a), -0.1 + 0.04 * np.sin(a)], axis=1))
    np.testing.assert_allclose(c, [0.6, -0.1], atol=1e-9)
    assert r == pytest.approx(0.04, abs=1e-9)


@pytest.mark.parametrize(
    "name, surfaces",
    [
        ("thin cylinder", _cylinder(0.6, 0.0, 0.012, 0.1)),
        ("thick cylinder", _cylinder(0.6, 0.0, 0.04, 0.07)),
        ("cup with a handle", _cup_with_handle(0.6, 0.0, 0.04, 0.09)),
        ("box", _box(0.6, 0.0, 0.06, 0.05, 0.07)),
        ("tall thin box", _box(0.6, 0.0, 0.025, 0.06, 0.12)),
        ("tool", _TOOL),
        ("ball", [_ball(0.6, 0.0, 0.03, TABLE_Z)]),
    ],
)
def test_a_single_object_is_not_cut(name: str, surfaces: list) -> None:
    vox, normals, _ = _seen(surfaces)
    assert split_cylinders(vox, normals).max() == 0, name


@pytest.mark.parametrize(
    "name, surfaces, first_of_second",
    [
        ("cylinder against a box", [*_cylinder(0.6, 0.0, 0.03, 0.09), *_box(0.6, 0.06, 0.06, 0.06, 0.05)], 2),
        ("two cylinders", [*_cylinder(0.6, -0.03, 0.03, 0.08), *_cylinder(0.6, 0.03, 0.03, 0.11)], 2),
        (
            "box on a cylinder",
            [*_cylinder(0.6, 0.0, 0.035, 0.07), *_box(0.6, 0.0, 0.09, 0.05, 0.04, TABLE_Z + 0.07)],
            2,
        ),
    ],
)
def test_touching_objects_are_cut_apart(name: str, surfaces: list, first_of_second: int) -> None:
    vox, normals, who = _seen(surfaces)
    owner = (who >= first_of_second).astype(int)
    pieces = split_cylinders(vox, normals)
    assert pieces.max() >= 1, name
    assert _purity(pieces, owner) >= 0.9, name


def test_the_wall_found_is_the_cylinder() -> None:
    vox, normals, _ = _seen([*_cylinder(0.6, 0.0, 0.03, 0.09), *_box(0.6, 0.06, 0.06, 0.06, 0.05)])
    cyl = best_cylinder(vox, normals)
    assert cyl is not None
    np.testing.assert_allclose(cyl.axis_xy, [0.6, 0.0], atol=0.003)
    assert cyl.radius_m == pytest.approx(0.03, abs=0.003)
    assert cyl.top_m == pytest.approx(TABLE_Z + 0.09, abs=0.01)


def test_the_cut_is_deterministic_and_order_free() -> None:
    vox, normals, _ = _seen([*_cylinder(0.6, 0.0, 0.03, 0.09), *_box(0.6, 0.06, 0.06, 0.06, 0.05)])
    first = split_cylinders(vox, normals)
    np.testing.assert_array_equal(first, split_cylinders(vox, normals))
    perm = np.random.default_rng(3).permutation(len(vox))
    np.testing.assert_array_equal(split_cylinders(vox[perm], normals[perm]), first[perm])


def test_bad_parameters_and_inputs_are_named() -> None:
    with pytest.raises(InputError, match="min_radius_m"):
        CylinderSplit(min_radius_m=0.06)
    with pytest.raises(InputError, match="max_wall_tilt_deg"):
        CylinderSplit(max_wall_tilt_deg=0.0)
    with pytest.raises(InputError, match=r"\(N, 3\)"):
        split_cylinders(np.zeros((10, 3)), np.zeros((9, 3)))
    with pytest.raises(InputError, match="N >= 3"):
        fit_circle(np.zeros((2, 2)))
