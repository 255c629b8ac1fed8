"""Cutting a ball out of a segment: a ball against a cylinder or in a cup comes apart, single objects stay whole.

The clouds are those of the concave-split tests (a Kinect at the robot's head, depth noise, the pipeline's
voxels and normals): :func:`test_perception_convexity._seen`.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_perception_convexity import _TOOL, TABLE_Z, _ball, _box, _cup, _disc, _purity, _seen, _tube

from semantic_map.errors import InputError
from semantic_map.perception.spheres import SphereSplit, best_sphere, fit_sphere, split_spheres


def _cylinder(cx: float, cy: float, r: float, h: float) -> list:
    return [_tube(cx, cy, r, TABLE_Z, TABLE_Z + h), _disc(cx, cy, r, TABLE_Z + h)]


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
    with pytest.raises(InputError, match=r"\(N, 3\)"):
        split_spheres(np.zeros((10, 2)), np.zeros((10, 2)))
    with pytest.raises(InputError, match="N >= 4"):
        fit_sphere(np.zeros((3, 3)))
