"""The one yaw (and pitch) to quaternion conversion: against scipy, against known values, its sign convention."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from semantic_map.rotations import pitch_quat_xyzw, wxyz_from_xyzw, yaw_quat_wxyz, yaw_quat_xyzw

H = math.sqrt(0.5)


@pytest.mark.parametrize(
    ("yaw", "expected"),
    [
        (0.0, (0.0, 0.0, 0.0, 1.0)),
        (math.pi / 2, (0.0, 0.0, H, H)),
        (math.pi, (0.0, 0.0, 1.0, 0.0)),
        (-math.pi / 2, (0.0, 0.0, -H, H)),
        (-math.pi, (0.0, 0.0, -1.0, 0.0)),
    ],
)
def test_known_yaws(yaw: float, expected: tuple[float, float, float, float]) -> None:
    q = yaw_quat_xyzw(yaw)
    assert all(type(c) is float for c in q)
    assert q == pytest.approx(expected, abs=1e-15)


def test_matches_scipy_and_rotates_counter_clockwise() -> None:
    yaws = np.random.default_rng(5).uniform(-3 * math.pi, 3 * math.pi, 200)
    for yaw in yaws:
        q = yaw_quat_xyzw(float(yaw))
        assert np.array_equal(q, Rotation.from_euler("z", yaw).as_quat(canonical=False))
        assert math.isclose(math.fsum(c * c for c in q), 1.0, abs_tol=1e-15)
        # +x turns to (cos yaw, sin yaw): counter-clockwise seen from above
        assert Rotation.from_quat(q).apply([1.0, 0.0, 0.0]) == pytest.approx([math.cos(yaw), math.sin(yaw), 0.0])


def test_sign_convention_w_is_cos_half_yaw() -> None:
    """Not canonicalised: an unwrapped yaw keeps w = cos(yaw / 2), so yaw + 2π gives -q (the same rotation)."""
    for yaw in (0.3, 2.5, -2.9):
        q, q2 = yaw_quat_xyzw(yaw), yaw_quat_xyzw(yaw + 2 * math.pi)
        assert q[3] == pytest.approx(math.cos(yaw / 2)) and q[3] > 0
        assert q2 == pytest.approx(tuple(-c for c in q))
        assert q2[3] < 0
    assert yaw_quat_xyzw(3.5)[3] < 0  # past π: w < 0 as the trajectories' unwrapped yaw always wrote


def test_bitwise_half_angle_formula() -> None:
    """Bag bytes depend on it: the same float bits as (0, 0, sin(yaw / 2), cos(yaw / 2)), zeros unsigned."""
    for yaw in np.random.default_rng(6).uniform(-20, 20, 500):
        y = float(yaw)
        q = np.array(yaw_quat_xyzw(y))
        assert q.tobytes() == np.array([0.0, 0.0, math.sin(y / 2), math.cos(y / 2)]).tobytes()


def test_pitch_is_about_plus_y_nose_down() -> None:
    p = math.radians(12.0)
    q = pitch_quat_xyzw(p)
    assert q == pytest.approx((0.0, math.sin(p / 2), 0.0, math.cos(p / 2)))
    forward = Rotation.from_quat(q).apply([1.0, 0.0, 0.0])
    assert forward[2] == pytest.approx(-math.sin(p))  # x forward tips below the horizon
    assert np.array_equal(q, Rotation.from_euler("y", p).as_quat(canonical=False))


def test_wxyz_order() -> None:
    assert wxyz_from_xyzw((1.0, 2.0, 3.0, 4.0)) == (4.0, 1.0, 2.0, 3.0)
    yaw = 0.7
    x, y, z, w = yaw_quat_xyzw(yaw)
    assert yaw_quat_wxyz(yaw) == (w, x, y, z)
