"""Cutting an upright cylinder out of a segment: a cylinder against a box, two cylinders, a box on a cylinder
come apart; a cylinder, a cup with its handle, a box, a tool or a ball alone stay whole. The side-by-side
rules each bring back their merge when switched off: a short cylinder in front of a tall thin one is no handle
(it stands on the table), a thin cylinder's wall is found through its leaning normals, a tool's side facing
the cylinder does not count against its wall; a box's vertical edge is not taken for a thin cylinder.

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


def _smoothed_corner(x0: float, y0: float, side: float, h: float, reach: float = 0.015) -> tuple:
    """Two ``side``-wide faces of a box meeting at a vertical edge (x0, y0), on a 4 mm grid, whose normals turn
    from one face's to the other's within ``reach`` of the edge (as normals fitted over a patch there do)."""
    step = 0.004
    grid_s, grid_z = np.meshgrid(np.arange(0.0, side, step) + step / 2, TABLE_Z + np.arange(0.0, h, step))
    s, z = grid_s.ravel(), grid_z.ravel()
    pts = np.concatenate([np.stack([np.full_like(s, x0), y0 - s, z], 1), np.stack([x0 + s, np.full_like(s, y0), z], 1)])
    to_b = np.concatenate([np.clip(0.5 * (1 - s / reach), 0, 1), np.clip(0.5 * (1 + s / reach), 0, 1)])
    nrm = np.stack([to_b - 1.0, to_b, np.zeros_like(to_b)], 1)
    return pts, nrm / np.linalg.norm(nrm, axis=1, keepdims=True)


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


@pytest.mark.parametrize(
    "name, surfaces, first_of_second, off",
    [
        (  # what a handle would be but for its foot on the table
            "short cylinder in front of a tall thin one",
            [*_cylinder(0.52, 0.03, 0.015, 0.15), *_cylinder(0.52 - 0.0275, 0.03, 0.0125, 0.045)],
            2,
            CylinderSplit(handle_lift_m=0.0),
        ),
        (  # the thin wall's normals lean past normal_tolerance_deg and its circle fits under 9 mm
            "thin cylinder behind a low box",
            [*_box(0.64, 0.0, 0.09, 0.12, 0.035), *_cylinder(0.695, 0.013, 0.010, 0.1)],
            5,
            CylinderSplit(min_radius_m=0.009, normal_patch_m=0.0),
        ),
        (  # the head's side faces the cylinder within wall_reach_m of its wall
            "cylinder beside a tool's head",
            [*_cylinder(0.525, 0.162, 0.0115, 0.1), *_box(0.525, 0.1985, 0.08, 0.05, 0.09)],
            2,
            CylinderSplit(skip_facing_walls=False),
        ),
    ],
)
def test_side_by_side_objects_come_apart_and_the_rule_is_what_parts_them(
    name: str, surfaces: list, first_of_second: int, off: CylinderSplit
) -> None:
    vox, normals, who = _seen(surfaces)
    owner = (who >= first_of_second).astype(int)
    pieces = split_cylinders(vox, normals)
    assert pieces.max() >= 1, name
    assert _purity(pieces, owner) >= 0.95, name
    assert split_cylinders(vox, normals, off).max() == 0, name  # the rule switched off: one segment again


def test_a_box_edge_is_no_thin_cylinder() -> None:
    pts, nrm = _smoothed_corner(0.5, -0.1, 0.02, 0.05)
    assert best_cylinder(pts, nrm) is None
    assert best_cylinder(pts, nrm, CylinderSplit(min_bend_share=0.0)) is not None  # taken for one without the bend test
    with pytest.raises(InputError, match="min_bend_share"):
        CylinderSplit(min_bend_share=1.5)
