"""Room geometry: intervals, rotated footprints, walls, occupancy with keep-out zones, surfaces."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.layout.geometry import (
    WALL_YAW,
    IntervalSet,
    RoomGeometry,
    Surface,
    box_at,
    footprint_half_extents,
    keep_out,
)


def test_interval_gaps_and_free() -> None:
    iv = IntervalSet(0.0, 10.0)
    iv.take(2.0, 3.0)
    iv.take(5.0, 7.0)
    assert iv.gaps() == [(0.0, 2.0), (3.0, 5.0), (7.0, 10.0)]
    assert iv.free(3.0, 5.0)
    assert not iv.free(2.5, 4.0)
    assert not iv.free(-0.1, 1.0)  # outside [lo, hi]


@given(st.lists(st.tuples(st.floats(0, 9), st.floats(0.05, 1.0)), max_size=6), st.floats(0.05, 3.0),
       st.integers(0, 2**16))
@settings(max_examples=60, deadline=None)
def test_interval_pick_returns_a_free_stretch(taken: list[tuple[float, float]], length: float, seed: int) -> None:
    iv = IntervalSet(0.0, 10.0)
    for a, w in taken:
        iv.take(a, a + w)
    start = iv.pick(length, np.random.default_rng(seed), margin=0.02)
    brute = any(b - a >= length + 0.04 - 1e-9 for a, b in iv.gaps())  # is there any gap wide enough?
    assert (start is not None) == brute
    if start is not None:
        assert iv.free(start, start + length)


def test_footprint_extents_of_a_turned_rectangle() -> None:
    assert footprint_half_extents(2.0, 1.0, 0.0) == pytest.approx((1.0, 0.5))
    assert footprint_half_extents(2.0, 1.0, math.pi / 2) == pytest.approx((0.5, 1.0))
    # at 45 degrees both extents are (w + d) / (2 sqrt 2)
    e = 3.0 / (2 * math.sqrt(2))
    assert footprint_half_extents(2.0, 1.0, math.pi / 4) == pytest.approx((e, e))


@given(st.floats(0.1, 3), st.floats(0.1, 3), st.floats(-math.pi, math.pi))
def test_box_contains_the_turned_corners(w: float, d: float, yaw: float) -> None:
    b = box_at(1.0, 2.0, 0.5, w, d, 0.3, yaw)
    c, s = math.cos(yaw), math.sin(yaw)
    for u, v in ((w / 2, d / 2), (-w / 2, d / 2), (w / 2, -d / 2), (-w / 2, -d / 2)):
        x, y = 1.0 + c * u - s * v, 2.0 + s * u + c * v
        assert b[0] - 1e-9 <= x <= b[3] + 1e-9 and b[1] - 1e-9 <= y <= b[4] + 1e-9
    assert b[2] == 0.5 and b[5] == pytest.approx(0.8)


def test_walls_run_counter_clockwise_with_inward_yaw() -> None:
    geo = RoomGeometry(4.0, 6.0)
    assert [geo.wall_length(k) for k in range(4)] == [4.0, 6.0, 4.0, 6.0]
    assert geo.wall_point(0, 1.0, 0.5) == (1.0, 0.5)
    assert geo.wall_point(1, 1.0, 0.5) == (3.5, 1.0)
    assert geo.wall_point(2, 1.0, 0.5) == (3.0, 5.5)
    assert geo.wall_point(3, 1.0, 0.5) == (0.5, 5.0)
    for k in range(4):
        x, y = geo.wall_point(k, 0.7, 0.3)
        assert geo.wall_u(k, x, y) == pytest.approx(0.7)
        assert geo.wall_dist(k, x, y) == pytest.approx(0.3)
        # an object against wall k faces into the room: its local +y turned by the wall yaw
        fx, fy = -math.sin(WALL_YAW[k]), math.cos(WALL_YAW[k])
        x2, y2 = geo.wall_point(k, 0.7, 1.3)
        assert (x2 - x, y2 - y) == pytest.approx((fx, fy))


def test_occupancy_solids_and_keep_out_zones() -> None:
    geo = RoomGeometry(5.0, 5.0)
    geo.occupy((1.0, 1.0, 0.0, 2.0, 2.0, 1.0))  # a solid
    geo.occupy(keep_out((3.0, 3.0, 0.0, 4.0, 4.0, 1.0)))  # free floor
    assert not geo.is_free((1.5, 1.5, 0.0, 2.5, 2.5, 1.0))  # solid vs solid
    assert geo.is_free((1.5, 1.5, 1.0, 2.5, 2.5, 2.0))  # above it
    assert not geo.is_free((3.5, 3.5, 0.0, 4.5, 4.5, 1.0))  # solid vs keep-out
    assert geo.is_free(keep_out((3.5, 3.5, 0.0, 4.5, 4.5, 1.0)))  # keep-out vs keep-out
    assert not geo.is_free(keep_out((1.5, 1.5, 0.0, 2.5, 2.5, 1.0)))  # keep-out vs solid
    assert not geo.is_free((4.5, 4.5, 0.0, 5.5, 5.0, 1.0))  # leaves the room
    assert not geo.is_free((2.05, 1.0, 0.0, 2.5, 2.0, 1.0), margin=0.1)  # within the margin
    assert geo.first_free([[(1.5, 1.5, 0.0, 2.5, 2.5, 1.0)], [(0.0, 3.0, 0.0, 1.0, 4.0, 1.0)]]) == 1


def test_surface_frame_and_lanes() -> None:
    s = Surface((1.0, 1.0), math.pi / 2, 2.0, 0.6, 0.9, lane_edges=[-0.3, 0.15, 0.3])
    assert s.to_world(1.0, 0.0) == pytest.approx((1.0, 2.0))  # u runs along the turned x axis
    assert s.to_world(0.0, 0.3) == pytest.approx((0.7, 1.0))  # +v is the front
    rng = np.random.default_rng(0)
    row = s.place_row(3, 0.2, 0.1, 0.1, rng, lanes=[1])
    assert row is not None
    us, v = row
    assert np.diff(us) == pytest.approx([0.2, 0.2]) and 0.15 <= v <= 0.3
    assert s.place(0.2, 0.4, rng, lanes=[1]) is None  # deeper than the front lane
    s.block(-1.0, 1.0)
    assert s.place(0.1, 0.1, rng) is None
