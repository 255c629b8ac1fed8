"""Cutting a ball out of a segment: a ball against a cylinder or in a cup comes apart, single objects stay whole;
a small ball against a box or beside a large cup comes apart, a rod lying on the table keeps its rounded end.

The clouds are those of the concave-split tests (a Kinect at the robot's head, depth noise, the pipeline's
voxels and normals): :func:`test_perception_convexity._seen`.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_perception_convexity import _TOOL, DENSITY, TABLE_Z, _ball, _box, _cup, _disc, _purity, _seen, _tube

from semantic_map.errors import InputError
from semantic_map.perception.spheres import SphereSplit, best_sphere, fit_sphere, split_spheres


def _cylinder(cx: float, cy: float, r: float, h: float) -> list:
    return [_tube(cx, cy, r, TABLE_Z, TABLE_Z + h), _disc(cx, cy, r, TABLE_Z + h)]


def _rod(x0: float, x1: float, r: float, toward_camera: bool = False) -> list:
    """A rod of radius r lying on the table along x from x0 to x1, its end at x1 rounded into a hemisphere; the
    rounded end faces the camera (at x = 0) when ``toward_camera`` (the rod mirrored about x = (x0 + x1) / 2)."""
    rng = np.random.default_rng(5)
    n = int(DENSITY * 2 * np.pi * r * (x1 - x0))
    a, x = rng.uniform(0, 2 * np.pi, n), rng.uniform(x0, x1, n)
    radial = np.stack([np.zeros(n), np.cos(a), np.sin(a)], axis=1)
    side = np.stack([x, r * np.cos(a), TABLE_Z + r + r * np.sin(a)], axis=1)
    v = rng.standard_normal((int(DENSITY * 2 * np.pi * r * r), 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    v[:, 0] = np.abs(v[:, 0])
    cap = np.array([x1, 0.0, TABLE_Z + r]) + r * v
    surfaces = [(side, radial), (cap, v)]
    if toward_camera:
        flip = np.array([-1.0, 1.0, 1.0])
        surfaces = [(p * flip + [x0 + x1, 0.0, 0.0], nrm * flip) for p, nrm in surfaces]
    return surfaces


def test_fit_sphere_recovers_centre_and_radius() -> None:
    rng = np.random.default_rng(5)
    v = rng.standard_normal((200, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    centre = np.array([0.6, -0.1, 0.8])
    c, r = fit_sphere(centre + 0.03 * v)
    np.testing.assert_allclose(c, centre, atol=1e-9)
    assert r == pytest.approx(0.03, abs=1e-9)


@pytest.mark.parametrize(
    "name, surfaces",
    [
        ("ball", [_ball(0.6, 0.0, 0.03, TABLE_Z)]),
        ("small ball", [_ball(0.6, 0.0, 0.012, TABLE_Z)]),
        ("thin cylinder", _cylinder(0.6, 0.0, 0.011, 0.08)),
        ("thick cylinder", _cylinder(0.6, 0.0, 0.04, 0.07)),
        ("cup", _cup(0.6, 0.0, 0.04, 0.09)),
        ("box", _box(0.6, 0.0, 0.06, 0.05, 0.07)),
        ("tool", _TOOL),
    ],
)
def test_a_single_object_is_not_cut(name: str, surfaces: list) -> None:
    vox, normals, _ = _seen(surfaces)
    assert split_spheres(vox, normals).max() == 0, name


def test_a_ball_against_a_cylinder_is_cut_out() -> None:
    r = 0.014
    vox, normals, who = _seen([*_cylinder(0.6, 0.0, 0.03, 0.09), _ball(0.6, -0.03 - r, r, TABLE_Z)])
    pieces = split_spheres(vox, normals)
    owner = (who == 2).astype(int)  # the cylinder is surfaces 0 and 1, the ball surface 2
    assert pieces.max() == 1
    assert _purity(pieces, owner) >= 0.95
    ball = best_sphere(vox[owner == 1], normals[owner == 1])
    assert ball is not None and ball.radius_m == pytest.approx(r, abs=0.003)


def test_a_ball_in_a_cup_is_cut_out() -> None:
    r_ball = 0.03
    surfaces = [*_cup(0.6, 0.0, 0.04, 0.07), _ball(0.6, 0.0, r_ball, TABLE_Z + 0.03)]
    vox, normals, who = _seen(surfaces)
    owner = (who == 4).astype(int)  # the cup is four surfaces, the ball the fifth
    pieces = split_spheres(vox, normals)
    assert pieces.max() == 1
    assert _purity(pieces, owner) >= 0.9


def _cut_out(surfaces: list, ball: int, cfg: SphereSplit) -> tuple[int, float]:
    """(pieces cut, purity) of the sphere split, surface ``ball`` being the ball."""
    vox, normals, who = _seen(surfaces)
    pieces = split_spheres(vox, normals, cfg)
    return int(pieces.max()), _purity(pieces, (who == ball).astype(int))


@pytest.mark.parametrize("r", [0.011, 0.012])
def test_a_small_ball_against_a_box_needs_the_lean_allowance(r: float) -> None:
    # a ball of 1.1-1.2 cm against the end of a box, seen from the ball's side: its normals' patches (1.5 cm)
    # run off it at its silhouette and its contact, and lean past normal_tolerance_deg
    surfaces = [*_box(0.6, 0.0, 0.06, 0.05, 0.10), _ball(0.6 - 0.03 - r, 0.0, r, TABLE_Z)]
    pieces, purity = _cut_out(surfaces, 5, SphereSplit())
    assert pieces == 1 and purity >= 0.95
    assert _cut_out(surfaces, 5, SphereSplit(normal_patch_m=0.0))[0] == 0


@pytest.mark.parametrize("side", ["y", "x"])
def test_a_small_ball_beside_a_large_cup_gets_a_place_of_its_own(side: str) -> None:
    # the cup's wall (r 4.8 cm) fills the best vote bins along its axis; the ball's bins come after them
    r = 0.012
    x, y = (0.6, -0.048 - r) if side == "y" else (0.6 - 0.048 - r, 0.0)
    surfaces = [*_cup(0.6, 0.0, 0.048, 0.13), _ball(x, y, r, TABLE_Z)]
    pieces, purity = _cut_out(surfaces, 4, SphereSplit())
    assert pieces == 1 and purity >= 0.95
    assert _cut_out(surfaces, 4, SphereSplit(places=0))[0] == 0


@pytest.mark.parametrize("r, toward_camera", [(0.013, False), (0.011, True), (0.013, True)])
def test_a_rod_lying_on_the_table_keeps_its_rounded_end(r: float, toward_camera: bool) -> None:
    # the lean allowance lets the rounded end pass as a ball's cap; its side running on as a tube of its
    # radius tells it apart
    vox, normals, _ = _seen(_rod(0.55, 0.64, r, toward_camera))
    assert split_spheres(vox, normals).max() == 0
    assert split_spheres(vox, normals, SphereSplit(rod_axis_step_deg=0.0)).max() == 1


def test_the_cut_is_deterministic_and_order_free() -> None:
    vox, normals, _ = _seen([*_cylinder(0.6, 0.0, 0.03, 0.09), _ball(0.6, -0.044, 0.014, TABLE_Z)])
    first = split_spheres(vox, normals)
    np.testing.assert_array_equal(first, split_spheres(vox, normals))
    perm = np.random.default_rng(3).permutation(len(vox))
    np.testing.assert_array_equal(split_spheres(vox[perm], normals[perm]), first[perm])


def test_bad_parameters_and_inputs_are_named() -> None:
    with pytest.raises(InputError, match="min_radius_m"):
        SphereSplit(min_radius_m=0.0)
    with pytest.raises(InputError, match="normal_tolerance_deg"):
        SphereSplit(normal_tolerance_deg=95.0)
    with pytest.raises(InputError, match="normal_patch_m"):
        SphereSplit(normal_patch_m=-0.01)
    with pytest.raises(InputError, match="rod_max_tilt_deg"):
        SphereSplit(rod_max_tilt_deg=90.0)
    with pytest.raises(InputError, match="rod_reach"):
        SphereSplit(rod_reach=0.0)
    with pytest.raises(InputError, match="places"):
        SphereSplit(places=-1)
    with pytest.raises(InputError, match=r"\(N, 3\)"):
        split_spheres(np.zeros((10, 2)), np.zeros((10, 2)))
    with pytest.raises(InputError, match="N >= 4"):
        fit_sphere(np.zeros((3, 3)))
