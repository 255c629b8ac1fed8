"""The footprint test (semantic_map.perception.hulls.inside_hull_xy)."""

from __future__ import annotations

import numpy as np

from semantic_map.perception.hulls import inside_hull_xy

SQUARE = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1], [0.05, 0.05]])


def test_inside_outside_and_the_margin() -> None:
    xy = np.array([[0.05, 0.02], [0.1, 0.1], [0.104, 0.05], [0.11, 0.05], [-0.02, -0.02]])
    np.testing.assert_array_equal(inside_hull_xy(xy, SQUARE, 0.0), [True, True, False, False, False])
    np.testing.assert_array_equal(inside_hull_xy(xy, SQUARE, 0.005), [True, True, True, False, False])


def test_a_footprint_without_area_holds_nothing() -> None:
    xy = np.array([[0.05, 0.0], [0.0, 0.0]])
    line = np.array([[0.0, 0.0], [0.05, 0.0], [0.1, 0.0]])
    assert not inside_hull_xy(xy, line, 0.01).any()
    assert not inside_hull_xy(xy, line[:2], 0.01).any()
