"""Depth -> points with intrinsics, plane removal, segmentation, voxels, visual features."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.perception.pointcloud import (
    CameraIntrinsics,
    PerceptionConfig,
    Segment,
    depth_to_points,
    estimate_normals,
    height_above_plane,
    remove_plane,
    segment_cloud,
    voxel_downsample,
)
from semantic_map.perception.visual import histogram, perceive_frame, visual_features

K = CameraIntrinsics(64, 48, 400.0, 400.0, 32.0, 24.0)
# optical frame looking straight down from 1 m: optical z = -robot z, optical x = -robot y, optical y = -robot x
T_DOWN = np.array([[0.0, -1.0, 0.0, 0.5], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 1.0], [0.0, 0.0, 0.0, 1.0]])


def test_back_projection_inverts_the_pinhole_projection() -> None:
    rng = np.random.default_rng(1)
    depth = rng.uniform(0.5, 2.0, (K.height, K.width)).astype(np.float32)
    depth[0, 0] = 0.0  # no return
    pts, flat = depth_to_points(depth, K, np.eye(4))
    assert len(pts) == K.width * K.height - 1 and 0 not in flat
    u = pts[:, 0] / pts[:, 2] * K.fx + K.cx - 0.5
    v = pts[:, 1] / pts[:, 2] * K.fy + K.cy - 0.5
    rows, cols = np.divmod(flat, K.width)
    assert np.allclose(u, cols) and np.allclose(v, rows)
    assert np.allclose(pts[:, 2], depth.ravel()[flat])
    sub, _ = depth_to_points(depth, K, np.eye(4), stride=4)
    assert len(sub) == (K.height // 4) * (K.width // 4) - 1
    with pytest.raises(InputError, match="shape"):
        depth_to_points(depth[:10], K, np.eye(4))


def test_height_above_plane_matches_explicit_points() -> None:
    rng = np.random.default_rng(2)
    depth = rng.uniform(0.6, 1.0, (K.height, K.width))
    plane = np.array([0.0, 0.0, 1.0, -0.2])
    h = height_above_plane(depth, K, T_DOWN, plane)
    pts, flat = depth_to_points(depth, K, T_DOWN)
    assert np.allclose(h.ravel()[flat], pts @ plane[:3] + plane[3], atol=1e-6)  # float32: sub-micron


def _table_with_box() -> tuple[np.ndarray, np.ndarray]:
    """Depth of a table 1 m below the camera with a 10 cm cube; instance labels (-1 table, 7 box)."""
    depth = np.full((K.height, K.width), 1.0)
    labels = np.full((K.height, K.width), -1)
    depth[18:30, 26:38] = 0.9
    labels[18:30, 26:38] = 7
    return depth, labels


def test_remove_plane_and_segments() -> None:
    depth, _ = _table_with_box()
    pts, _ = depth_to_points(depth, K, T_DOWN)
    plane = remove_plane(pts)
    assert plane[2] == pytest.approx(1.0, abs=1e-6) and plane[3] == pytest.approx(0.0, abs=1e-6)
    with pytest.raises(InputError, match="fewer than 3"):
        remove_plane(pts[:2])
    gy, gz = np.meshgrid(np.linspace(0, 1, 20), np.linspace(0, 1, 20))
    wall = np.stack([np.zeros(gy.size), gy.ravel(), gz.ravel()], axis=1)
    with pytest.raises(InputError, match="not horizontal"):
        remove_plane(wall)
    blobs = np.concatenate(
        [np.random.default_rng(0).normal(0, 0.004, (200, 3)), np.random.default_rng(1).normal(0.2, 0.004, (150, 3))]
    )
    parts = segment_cloud(blobs, None, PerceptionConfig(min_segment_points=20))
    assert sorted(len(v) for v in parts.values()) == [150, 200]
    lab = np.r_[np.zeros(200, int), np.ones(150, int)]
    assert {k: len(v) for k, v in segment_cloud(blobs, lab).items()} == {0: 200, 1: 150}


def test_voxel_downsample_against_brute_force() -> None:
    rng = np.random.default_rng(4)
    pts = rng.uniform(0, 0.05, (500, 3))
    got = voxel_downsample(pts, 0.01)
    keys = {tuple(k) for k in np.floor(pts / 0.01).astype(int)}
    want = sorted(
        (tuple(pts[np.all(np.floor(pts / 0.01).astype(int) == k, axis=1)].mean(axis=0)) for k in keys),
    )
    assert len(got) == len(keys)
    assert np.allclose(sorted(map(tuple, got)), want)


def test_perceive_frame_measures_the_box() -> None:
    depth, labels = _table_with_box()
    for lab in (labels, None):
        seen = perceive_frame(depth, K, T_DOWN, lab, PerceptionConfig(min_segment_points=20, voxel_m=0.0))
        assert len(seen.features) == 1
        f = next(iter(seen.features.values()))
        assert f[2] == pytest.approx(0.1, abs=1e-6)  # the top face is 10 cm above the table
        # 12 pixels at 0.9 m, f = 400 px: 11 pixel pitches of 2.25 mm between the extreme points
        assert f[3] == pytest.approx(11 * 0.9 / 400, abs=1e-6) and f[5] == pytest.approx(11 * 0.9 / 400, abs=1e-6)
        for lo, hi in ((6, 26), (26, 46), (46, 66)):
            assert f[lo:hi].sum() == pytest.approx(1.0)
        assert f[6] == pytest.approx(1.0)  # every normal points up: zenith bin 0
        assert f[46 + 10] == pytest.approx(1.0)  # a flat face: shape index 0


def test_normals_face_the_camera_and_histogram_edges() -> None:
    rng = np.random.default_rng(5)
    pts = np.c_[rng.uniform(-0.05, 0.05, (300, 2)), np.zeros(300)]
    n = estimate_normals(pts, np.array([0.0, 0.0, 1.0]))
    assert np.all(n[:, 2] > 0.99)
    assert histogram(np.array([0.0, 1.0, 1.0]), 0.0, 1.0, 4).tolist() == [1 / 3, 0, 0, 2 / 3]
    assert histogram(np.array([]), 0.0, 1.0, 3).tolist() == [0, 0, 0]
    with pytest.raises(InputError, match="at least 6"):
        visual_features(Segment(0, pts[:3], n[:3]))
