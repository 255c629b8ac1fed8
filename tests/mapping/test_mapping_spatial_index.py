import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.mapping import SpatialHash

coord = st.floats(min_value=-20.0, max_value=20.0, allow_nan=False)
point = st.tuples(coord, coord, coord)


def brute_within(points, q, r):
    out = []
    for i, p in points.items():
        dx, dy, dz = p[0] - q[0], p[1] - q[1], p[2] - q[2]
        d2 = dx * dx + dy * dy + dz * dz
        if d2 <= r * r:
            out.append((d2, i))
    return sorted(out)


@settings(max_examples=150, deadline=None)
@given(
    st.lists(point, min_size=0, max_size=60),
    st.lists(point, min_size=1, max_size=10),
    st.floats(min_value=0.05, max_value=5.0),
    st.lists(st.tuples(st.integers(0, 59), point), max_size=20),
    st.lists(st.integers(0, 59), max_size=10),
)
def test_within_and_nearest_agree_with_brute_force(pts, queries, radius, moves, removals):
    index = SpatialHash(radius)
    points = {}
    for i, p in enumerate(pts):
        index.insert(i, *p)
        points[i] = p
    for i, p in moves:
        if i in points:
            index.move(i, *p)
            points[i] = p
    for i in removals:
        if i in points:
            index.remove(i)
            del points[i]
    assert len(index) == len(points)
    # queries near existing points too, so that neighbours exist
    queries = queries + [(p[0] + radius * 0.7, p[1], p[2] - radius * 0.5) for p in list(points.values())[:5]]
    for q in queries:
        expect = brute_within(points, q, radius)
        assert index.within(*q) == expect
        assert index.nearest(*q) == (expect[0][1] if expect else None)
        assert set(index.candidates(*q)) >= {i for _, i in expect}


def test_points_exactly_at_the_radius_are_found():
    index = SpatialHash(0.5)
    for i, x in enumerate([0.5, -0.5, 1.0, 0.4999999]):
        index.insert(i, x, 0.0, 0.0)
    assert [i for _, i in index.within(0.0, 0.0, 0.0)] == [3, 0, 1]
    assert index.nearest(1.5, 0.0, 0.0) == 2


def test_in_box_matches_scan():
    index = SpatialHash(0.3)
    pts = {i: (math.cos(i) * 5, math.sin(i * 1.7) * 5, 0.0) for i in range(200)}
    for i, p in pts.items():
        index.insert(i, *p)
    lo, hi = (-1.0, -2.0, 0.0), (2.5, 1.0, 0.0)
    expect = sorted(i for i, p in pts.items() if lo[0] <= p[0] <= hi[0] and lo[1] <= p[1] <= hi[1])
    assert index.in_box(lo, hi) == expect
    assert index.in_box((-100.0, -100.0, 0.0), (100.0, 100.0, 0.0)) == sorted(pts)  # more cells than items


def test_bad_radius_and_double_insert():
    with pytest.raises(InputError, match="radius_m"):
        SpatialHash(0.0)
    index = SpatialHash(1.0)
    index.insert(1, 0.0, 0.0, 0.0)
    with pytest.raises(InputError, match="already indexed"):
        index.insert(1, 1.0, 0.0, 0.0)
