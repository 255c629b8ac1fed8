"""Joining the pieces of one object: a box seen on both sides of a nearer occluder becomes one segment; two
boxes with the table between them stay two; a small piece behind a taller body joins it."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.perception.amodal import AmodalJoin, join_pieces
from semantic_map.perception.pointcloud import CameraIntrinsics, depth_to_points
from semantic_map.perception.visual import perceive_frame

K = CameraIntrinsics(width=160, height=120, fx=150.0, fy=150.0, cx=80.0, cy=60.0)
# the camera 1 m above the table looking straight down: optical z -> robot -z, optical y -> robot -y
T = np.array([[1.0, 0, 0, 0], [0, -1.0, 0, 0], [0, 0, -1.0, 1.0], [0, 0, 0, 1.0]])


def _table() -> np.ndarray:
    return np.full((K.height, K.width), 1.0)


def _put(depth: np.ndarray, rows: slice, cols: slice, height_m: float) -> None:
    depth[rows, cols] = np.minimum(depth[rows, cols], 1.0 - height_m)


def _segments(depth: np.ndarray, amodal: AmodalJoin | None) -> list[np.ndarray]:
    seen = perceive_frame(depth, K, T, amodal=amodal)
    return [np.sort(seen.pixels[k]) for k in sorted(seen.segments)]


def test_a_box_split_by_a_nearer_occluder_is_joined_into_one_segment() -> None:
    depth = _table()
    _put(depth, slice(50, 70), slice(40, 120), 0.08)  # the far box's top, 8 cm high
    _put(depth, slice(35, 85), slice(76, 84), 0.2)  # a nearer object across the box's middle, 20 cm high
    assert len(_segments(depth, None)) == 3  # DBSCAN alone: both sides of the box and the occluder
    joined = _segments(depth, AmodalJoin())
    assert len(joined) == 2
    box = next(s for s in joined if len(s) > 20 * 60)
    rows, cols = np.divmod(box, K.width)
    assert rows.min() == 50 and rows.max() == 69
    assert cols.min() == 40 and cols.max() == 119 and not np.any((cols >= 76) & (cols < 84))


def test_two_boxes_at_one_depth_with_the_table_between_them_stay_two() -> None:
    depth = _table()
    _put(depth, slice(50, 70), slice(40, 76), 0.08)
    _put(depth, slice(50, 70), slice(84, 120), 0.08)  # the same height, 8 px (5 cm) of table between them
    assert len(_segments(depth, AmodalJoin())) == 2
    # a nearer object in the gap that leaves table pixels on the line between them does not join them either
    _put(depth, slice(30, 45), slice(76, 84), 0.2)
    assert len(_segments(depth, AmodalJoin())) == 3


def test_boxes_of_different_heights_behind_an_occluder_stay_apart() -> None:
    depth = _table()
    _put(depth, slice(50, 70), slice(40, 76), 0.08)
    _put(depth, slice(50, 70), slice(84, 120), 0.11)  # 3 cm taller than the left one
    _put(depth, slice(35, 85), slice(76, 84), 0.2)
    assert len(_segments(depth, AmodalJoin())) == 3


def test_a_small_piece_behind_a_taller_body_joins_it_and_a_taller_piece_does_not() -> None:
    depth = _table()
    # a wall 10 cm high; a 4 x 6 px patch 8.5 cm high touching it behind (farther from the camera)
    _put(depth, slice(50, 70), slice(40, 50), 0.10)
    _put(depth, slice(50, 56), slice(50, 54), 0.085)
    pts, flat = depth_to_points(depth, K, T, mask=depth < 0.995)
    wall = np.flatnonzero(depth.ravel()[flat] < 0.915)
    piece = np.flatnonzero(depth.ravel()[flat] >= 0.915)
    out = join_pieces({0: wall, 1: piece}, pts, flat, depth)
    assert list(out) == [0] and len(out[0]) == len(flat)
    # the same patch standing above the wall's top (a ball over a cup's rim) stays apart
    depth2 = _table()
    _put(depth2, slice(50, 70), slice(40, 50), 0.10)
    _put(depth2, slice(50, 56), slice(50, 54), 0.12)
    pts2, flat2 = depth_to_points(depth2, K, T, mask=depth2 < 0.995)
    tall = depth2.ravel()[flat2] < 0.89
    out2 = join_pieces({0: np.flatnonzero(~tall), 1: np.flatnonzero(tall)}, pts2, flat2, depth2)
    assert sorted(out2) == [0, 1]


def test_bad_parameters_are_refused_with_the_values() -> None:
    with pytest.raises(InputError, match="adjacent_px"):
        AmodalJoin(adjacent_px=0.5)
    with pytest.raises(InputError, match="one length"):
        join_pieces({}, np.zeros((3, 3)), np.zeros(2, dtype=np.int64), _table())
