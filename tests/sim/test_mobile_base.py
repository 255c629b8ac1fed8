"""The one Trajectory both simulated walks drive, its interpolation invariants, and the base's frames."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.ros.tf_buffer import RigidTransform
from semantic_map.rotations import yaw_quat_xyzw
from semantic_map.sim.mobile_base import OPTICAL_FROM_LINK_XYZW, Trajectory, camera_mount, planar_transform
from semantic_map.sim.walk import Scene, SceneRoom, WalkParams, walk_trajectory

KEYS = [(0.0, 0.0, 0.0, 0.0, 0.0), (2.0, 0.0, 0.0, math.pi / 2, 0.0), (4.0, 0.0, 2.0, math.pi / 2, 2.0),
        (4.0, 0.0, 2.0, math.pi / 2, 2.0), (7.0, 0.0, 2.0, math.pi / 2 + 2 * math.pi, 2.0)]  # fmt: skip


def test_keys_are_hit_exactly_and_ends_hold() -> None:
    tr = Trajectory.from_keys(KEYS)
    for t, x, y, yaw, s in KEYS:
        if t == 4.0:
            continue  # a zero-length step: either key's pose (they are equal here)
        assert tr.at(t) == (x, y, yaw)
        assert tr.travelled_m(t) == s
    assert tr.at(-5.0) == tr.at(0.0)
    assert tr.at(100.0) == tr.at(7.0)
    assert tr.duration_s == 7.0 and tr.length_m == 2.0


@settings(max_examples=60, deadline=None)
@given(a=st.floats(0, 7), frac=st.floats(0, 1))
def test_linear_between_keys_and_unwrapped_yaw(a: float, frac: float) -> None:
    """Within a key interval every coordinate is the linear blend of its ends; a full turn in place passes
    through every heading instead of jumping back."""
    tr = Trajectory.from_keys(KEYS)
    k = int(np.searchsorted(tr.t, a, side="right")) - 1
    k = min(max(k, 0), len(KEYS) - 2)
    t0, t1 = tr.t[k], tr.t[k + 1]
    if t1 == t0:
        return
    t = t0 + frac * (t1 - t0)
    x, y, yaw = tr.at(t)
    for got, arr in ((x, tr.x), (y, tr.y), (yaw, tr.yaw)):
        assert got == pytest.approx(arr[k] + frac * (arr[k + 1] - arr[k]), abs=1e-9)
    assert min(tr.yaw[k], tr.yaw[k + 1]) - 1e-12 <= yaw <= max(tr.yaw[k], tr.yaw[k + 1]) + 1e-12


def test_bad_keys_are_refused_with_a_message() -> None:
    with pytest.raises(InputError, match="must not decrease"):
        Trajectory.from_keys([(1.0, 0, 0, 0, 0), (0.5, 1, 0, 0, 1)])
    with pytest.raises(InputError, match="at least one key"):
        Trajectory(np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(3))
    with pytest.raises(InputError, match="at least one key"):
        Trajectory.from_keys([])


def _square_scene() -> Scene:
    room = SceneRoom("office", "office", ((0, 0), (6, 0), (6, 6), (0, 6)))
    return Scene((room,), (), (), ((1.0, 1.0), (5.0, 1.0), (5.0, 5.0), (1.0, 5.0), (1.0, 1.0)), spin_at=(2,))


def test_walk_trajectory_respects_speed_turn_rate_and_path_length() -> None:
    p = WalkParams(speed_mps=0.5, yaw_rate_rps=0.8)
    tr = walk_trajectory(_square_scene(), p)
    assert isinstance(tr, Trajectory)
    assert tr.length_m == pytest.approx(16.0)
    assert tr.at(0.0) == (1.0, 1.0, 0.0)
    for k, k1 in itertools.pairwise(range(len(tr.t))):
        dt = tr.t[k1] - tr.t[k]
        dxy = math.hypot(tr.x[k1] - tr.x[k], tr.y[k1] - tr.y[k])
        dyaw = abs(tr.yaw[k1] - tr.yaw[k])
        assert tr.s[k1] - tr.s[k] == pytest.approx(dxy)
        # a step either drives straight (yaw fixed) or turns in place, at the rates asked
        assert dxy < 1e-12 or dyaw < 1e-12
        assert dxy <= p.speed_mps * dt + 1e-9 and dyaw <= p.yaw_rate_rps * dt + 1e-9
    # a full circle at the third waypoint: yaw grows by 2π while the base stands at (5, 5)
    at_corner = (np.abs(tr.x - 5.0) < 1e-12) & (np.abs(tr.y - 5.0) < 1e-12)
    assert np.ptp(tr.yaw[at_corner]) >= 2 * math.pi


def test_planar_transform_and_camera_mount() -> None:
    T = planar_transform(1.0, 2.0, math.pi / 2)
    assert T == RigidTransform((1.0, 2.0, 0.0), yaw_quat_xyzw(math.pi / 2))
    assert T.apply(np.array([[1.0, 0.0, 0.0]]))[0] == pytest.approx([1.0, 3.0, 0.0])
    pitch = math.radians(20.0)
    link, opt = camera_mount((0.1, 0.0, 1.2), pitch)
    assert opt.quat_xyzw == OPTICAL_FROM_LINK_XYZW
    T_base_opt = link.compose(opt)
    origin, ahead = T_base_opt.apply(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]]))
    assert origin == pytest.approx([0.1, 0.0, 1.2])
    # the optical z axis (into the image) is base_link's x forward, pitched nose down
    assert ahead - origin == pytest.approx([math.cos(pitch), 0.0, -math.sin(pitch)])
    # optical x right = base_link -y; optical y down
    right = T_base_opt.apply(np.array([[1.0, 0.0, 0.0]]))[0] - origin
    assert right == pytest.approx([0.0, -1.0, 0.0])
