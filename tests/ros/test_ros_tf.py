"""TF buffer: slerp, interpolation in time, static transforms, chains against brute-force matrices."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.ros.tf_buffer import RigidTransform, TfBuffer, TfStatus, slerp_xyzw


def yaw_q(a: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(a / 2), math.cos(a / 2))


def matrix(t: RigidTransform) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = t.rotation_matrix
    m[:3, 3] = t.translation_m
    return m


def quat_from_axis(axis: np.ndarray, angle: float) -> tuple[float, float, float, float]:
    axis = axis / np.linalg.norm(axis)
    s = math.sin(angle / 2)
    return (float(axis[0] * s), float(axis[1] * s), float(axis[2] * s), math.cos(angle / 2))


def test_slerp_endpoints_and_midpoint_of_a_yaw():
    q0, q1 = yaw_q(0.0), yaw_q(1.2)
    assert np.allclose(slerp_xyzw(q0, q1, 0.0), q0)
    assert np.allclose(slerp_xyzw(q0, q1, 1.0), q1)
    assert np.allclose(slerp_xyzw(q0, q1, 0.25), yaw_q(0.3))


def test_slerp_takes_the_short_way_when_signs_differ():
    q0 = yaw_q(0.1)
    q1 = tuple(-c for c in yaw_q(0.5))  # the same rotation as yaw 0.5
    mid = slerp_xyzw(q0, q1, 0.5)  # type: ignore[arg-type]
    assert abs(abs(np.dot(mid, yaw_q(0.3))) - 1.0) < 1e-12


def test_dynamic_edge_interpolates_translation_and_rotation():
    tf = TfBuffer()
    tf.set_transform("map", "base", 0, (0, 0, 0), yaw_q(0.0))
    tf.set_transform("map", "base", 1_000_000_000, (2, 4, 0), yaw_q(1.0))
    res = tf.lookup("map", "base", 250_000_000)
    assert res.status is TfStatus.OK and res.transform is not None
    assert np.allclose(res.transform.translation_m, (0.5, 1.0, 0.0))
    assert np.allclose(res.transform.quat_xyzw, yaw_q(0.25))


def test_future_waits_and_past_is_never():
    tf = TfBuffer()
    tf.set_transform("map", "base", 10, (0, 0, 0), yaw_q(0))
    tf.set_transform("map", "base", 20, (1, 0, 0), yaw_q(0))
    assert tf.lookup("map", "base", 21).status is TfStatus.WAIT
    assert tf.lookup("map", "base", 9).status is TfStatus.PAST
    assert tf.lookup("map", "elsewhere", 15).status is TfStatus.WAIT  # not connected (yet)


def test_static_transform_holds_at_any_time_and_chains_with_dynamic():
    tf = TfBuffer()
    tf.set_transform("base", "cam", 0, (0, 0, 1), yaw_q(math.pi / 2), static=True)
    tf.set_transform("map", "base", 100, (1, 0, 0), yaw_q(0))
    tf.set_transform("map", "base", 200, (3, 0, 0), yaw_q(0))
    res = tf.lookup("map", "cam", 150)
    assert res.status is TfStatus.OK and res.transform is not None
    # a point 1 m ahead of the camera (its x) is +y in the map, the camera sits at (2, 0, 1)
    assert np.allclose(res.transform.apply(np.array([[1.0, 0, 0]])), [[2.0, 1.0, 1.0]])


def test_rejects_non_finite_and_zero_quaternions_and_strips_slashes():
    tf = TfBuffer()
    assert not tf.set_transform("map", "base", 0, (math.nan, 0, 0), yaw_q(0))
    assert not tf.set_transform("map", "base", 0, (0, 0, 0), (0, 0, 0, 0))
    assert not tf.set_transform("map", "map", 0, (0, 0, 0), yaw_q(0))
    assert tf.rejected == 3
    assert tf.set_transform("/map", "/base", 0, (0, 0, 0), (0, 0, 0, 2.0))  # normalised
    assert tf.parent_of("base") == "map"
    assert tf.lookup("map", "/base", 0).status is TfStatus.OK


def test_cache_keeps_a_bounded_window():
    tf = TfBuffer(cache_time_s=1.0)
    for k in range(1000):
        tf.set_transform("map", "base", k * 10_000_000, (k, 0, 0), yaw_q(0))  # 100 Hz for 10 s
    assert tf.lookup("map", "base", 9_990_000_000).status is TfStatus.OK
    assert tf.lookup("map", "base", 9_000_000_000).status is TfStatus.OK  # newest 9.99 s - 1 s cache
    assert tf.lookup("map", "base", 8_900_000_000).status is TfStatus.PAST
    assert len(tf._edges["base"].stamps_ns) <= 102


def test_out_of_order_samples_are_inserted_in_time_order():
    tf = TfBuffer()
    for t in (0, 300, 100, 200):
        tf.set_transform("map", "base", t, (t, 0, 0), yaw_q(0))
    res = tf.lookup("map", "base", 150)
    assert res.transform is not None and np.isclose(res.transform.translation_m[0], 150.0)


def test_invalid_cache_time():
    with pytest.raises(InputError, match="cache_time_s"):
        TfBuffer(cache_time_s=0)


vec = st.tuples(*[st.floats(-5, 5, allow_nan=False)] * 3)
axis = st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3).filter(lambda a: sum(c * c for c in a) > 0.01)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(
    parents=st.lists(st.integers(0, 100), min_size=1, max_size=6),
    poses=st.lists(st.tuples(vec, axis, angle), min_size=7, max_size=7),
    a=st.integers(0, 6),
    b=st.integers(0, 6),
)
def test_lookup_equals_brute_force_matrix_chain(parents, poses, a, b):
    """Random tree: frame i+1 hangs under a random earlier frame; lookup(a <- b) = M_root_a^-1 M_root_b."""
    n = len(parents) + 1
    a, b = a % n, b % n
    tf = TfBuffer()
    world = {0: np.eye(4)}
    for i, p in enumerate(parents, start=1):
        parent = p % i
        t, ax, ang = poses[i]
        T = RigidTransform(t, quat_from_axis(np.array(ax), ang))
        tf.set_transform(f"f{parent}", f"f{i}", 0, t, T.quat_xyzw, static=True)
        world[i] = world[parent] @ matrix(T)
    res = tf.lookup(f"f{a}", f"f{b}", 123)
    assert res.status is TfStatus.OK and res.transform is not None
    expect = np.linalg.inv(world[a]) @ world[b]
    assert np.allclose(matrix(res.transform), expect, atol=1e-9)
    back = tf.lookup(f"f{b}", f"f{a}", 5)
    assert back.transform is not None
    assert np.allclose(matrix(back.transform) @ matrix(res.transform), np.eye(4), atol=1e-9)


def test_rotate_quat_is_the_rotation_of_the_transform_times_the_orientation():
    """Oracle: rotation matrices — R(rotate_quat(q)) = R_transform R(q)."""
    rng = np.random.default_rng(4)
    for _ in range(20):
        a, b = rng.normal(size=4), rng.normal(size=4)
        a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
        tr = RigidTransform((0.3, -1.0, 2.0), tuple(a.tolist()))
        q = tr.rotate_quat(tuple(b.tolist()))
        expected = tr.rotation_matrix @ RigidTransform((0.0, 0.0, 0.0), tuple(b.tolist())).rotation_matrix
        np.testing.assert_allclose(RigidTransform((0.0, 0.0, 0.0), q).rotation_matrix, expected, atol=1e-12)
        assert math.isclose(float(np.linalg.norm(q)), 1.0, abs_tol=1e-12)
