"""Shape index from signed principal curvatures of local quadric fits: sign convention and oracles."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.perception.shape_index import principal_curvatures, shape_index, shape_index_from_curvatures


def _grid(n: int = 41, half: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    u = np.linspace(-half, half, n)
    return np.meshgrid(u, u)


def _sphere_cap(r: float, inside: bool) -> tuple[np.ndarray, np.ndarray]:
    """Upper cap of a sphere seen from +z (outward normals), or the inside of a bowl (lower cap, normals up)."""
    x, y = _grid(41, 0.6 * r)
    keep = x * x + y * y < (0.6 * r) ** 2
    x, y = x[keep], y[keep]
    z = np.sqrt(r * r - x * x - y * y)
    pts = np.stack([x, y, -z if inside else z], axis=1)
    normals = -pts / r if inside else pts / r
    return pts, normals


def test_sphere_is_plus_one_and_curvature_is_one_over_r() -> None:
    r = 0.04
    pts, n = _sphere_cap(r, inside=False)
    k1, k2 = principal_curvatures(pts, n, neighbours=30)
    assert np.median(k1) == pytest.approx(1 / r, rel=0.05)
    assert np.median(k2) == pytest.approx(1 / r, rel=0.05)
    s = shape_index(pts, n, neighbours=30)
    assert np.median(s) > 0.95


def test_inside_of_a_bowl_is_minus_one() -> None:
    pts, n = _sphere_cap(0.06, inside=True)
    s = shape_index(pts, n, neighbours=30)
    assert np.median(s) < -0.95


def test_cylinder_side_is_half_and_plane_is_zero() -> None:
    r = 0.03
    a = np.linspace(-1.0, 1.0, 40)
    h = np.linspace(-0.03, 0.03, 30)
    A, H = np.meshgrid(a, h)
    pts = np.stack([r * np.sin(A.ravel()), r * np.cos(A.ravel()), H.ravel()], axis=1)
    n = pts * np.array([1, 1, 0]) / r
    assert np.median(shape_index(pts, n, 30)) == pytest.approx(0.5, abs=0.05)
    x, y = _grid(30, 0.05)
    plane = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    up = np.tile([0.0, 0.0, 1.0], (len(plane), 1))
    assert np.all(shape_index(plane, up, 30) == 0.0)


def test_saddle_is_zero() -> None:
    x, y = _grid(41, 0.02)
    a = 0.05
    z = (x * x - y * y) / (2 * a)
    pts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    n = np.stack([-x.ravel() / a, y.ravel() / a, np.ones(x.size)], axis=1)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    centre = np.linalg.norm(pts[:, :2], axis=1) < 0.01
    assert abs(np.median(shape_index(pts, n, 30)[centre])) < 0.05


@settings(max_examples=60, deadline=None)
@given(st.floats(-200, 200), st.floats(-200, 200))
def test_shape_index_range_and_antisymmetry(k1: float, k2: float) -> None:
    s = shape_index_from_curvatures(np.array([k1]), np.array([k2]), 0.0)[0]
    assert -1.0 <= s <= 1.0
    flipped = shape_index_from_curvatures(np.array([-k2]), np.array([-k1]), 0.0)[0]
    assert flipped == pytest.approx(-s, abs=1e-12)
    assert shape_index_from_curvatures(np.array([k2]), np.array([k1]), 0.0)[0] == pytest.approx(s)


def test_flat_threshold_and_bad_input() -> None:
    assert shape_index_from_curvatures(np.array([1.0]), np.array([1.0]), 6.0)[0] == 0.0
    assert shape_index_from_curvatures(np.array([10.0]), np.array([10.0]), 6.0)[0] == pytest.approx(1.0)
    with pytest.raises(InputError, match=r"\(N, 3\)"):
        principal_curvatures(np.zeros((10, 2)), np.zeros((10, 2)))
    with pytest.raises(InputError, match="at least 6"):
        principal_curvatures(np.zeros((4, 3)), np.zeros((4, 3)))
