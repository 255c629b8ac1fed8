"""Depth image -> point cloud -> table plane removal -> object segments -> normals (open3d).

Frames: the optical frame is OpenCV's (x right, y down, z forward); ``T_robot_from_optical`` (4x4) maps
points into the robot frame (REP-103: x forward, y left, z up), where the table plane is horizontal.

open3d does the DBSCAN clustering and the normal estimation; numpy does the back-projection, the seeded plane
RANSAC (open3d's was not repeatable) and the bookkeeping.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError

__all__ = [
    "CameraIntrinsics",
    "PerceptionConfig",
    "Segment",
    "depth_to_points",
    "estimate_normals",
    "height_above_plane",
    "remove_plane",
    "segment_cloud",
    "voxel_downsample",
]


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels (principal point at the image centre for the simulated Kinect)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_msg(cls, msg: Any) -> CameraIntrinsics:
        """From a ``sensor_msgs/CameraInfo`` of either layout (``k`` in ROS 2, ``K`` in ROS 1)."""
        k = getattr(msg, "k", None)
        if k is None:
            k = msg.K
        k = [float(v) for v in k]
        return cls(int(msg.width), int(msg.height), k[0], k[4], k[2], k[5])

    @property
    def valid(self) -> bool:
        vals = (self.fx, self.fy, self.cx, self.cy)
        return self.width > 0 and self.height > 0 and all(np.isfinite(vals)) and self.fx > 0 and self.fy > 0

    @property
    def horizontal_fov_rad(self) -> float:
        return float(2 * np.arctan(self.width / (2 * self.fx)))


@dataclass(frozen=True)
class PerceptionConfig:
    """Parameters of the point-cloud pipeline (metres)."""

    plane_distance_m: float = 0.006  # points within this of the table plane belong to the table
    plane_stride_px: int = 4  # the plane is fitted on every n-th pixel in both directions
    plane_ransac_iterations: int = 64
    plane_score_points: int = 2000  # hypotheses are scored on about this many of the fit points
    plane_seed: int = 0
    dbscan_eps_m: float = 0.012
    dbscan_min_points: int = 4
    dbscan_voxel_m: float = 0.005  # DBSCAN runs on a cloud downsampled to this voxel size
    voxel_m: float = 0.004  # each segment is downsampled to this voxel size before normals and curvature
    max_segment_points: int = 1500  # larger segments get proportionally coarser voxels
    min_segment_points: int = 40
    normal_radius_m: float = 0.015
    normal_max_nn: int = 30
    quadric_neighbours: int = 40  # neighbours of a local quadric fit
    max_shape_points: int = 500  # shape index is evaluated at most at this many points per segment
    flat_curvedness_per_m: float = 6.0  # below this curvedness a point counts as planar (shape index 0)
    histogram_bins: int = 20


@dataclass(frozen=True)
class Segment:
    """One object's points (robot frame) and unit normals oriented towards the camera."""

    label: int
    points: np.ndarray  # (N, 3)
    normals: np.ndarray  # (N, 3)


def _rays(intrinsics: CameraIntrinsics) -> tuple[np.ndarray, np.ndarray]:
    """Per-column x and per-row y of the optical ray (x, y, 1) through each pixel centre."""
    rx = (np.arange(intrinsics.width) + 0.5 - intrinsics.cx) / intrinsics.fx
    ry = (np.arange(intrinsics.height) + 0.5 - intrinsics.cy) / intrinsics.fy
    return rx, ry


def depth_to_points(
    depth_m: np.ndarray,
    intrinsics: CameraIntrinsics,
    T_robot_from_optical: np.ndarray,
    mask: np.ndarray | None = None,
    stride: int = 1,
) -> tuple[np.ndarray, np.ndarray]:
    """Back-project valid pixels (depth > 0, optionally ``mask``) -> (points in the robot frame, pixel index).

    ``stride`` keeps every n-th row and column. The pixel index is the flat index into the image.
    """
    depth = np.asarray(depth_m)
    if depth.shape != (intrinsics.height, intrinsics.width):
        raise InputError(
            f"depth image has shape {depth.shape}, the intrinsics say {(intrinsics.height, intrinsics.width)}"
        )
    ok = depth > 0
    if mask is not None:
        ok &= np.asarray(mask, dtype=bool)
    if stride > 1:
        keep = np.zeros_like(ok)
        keep[::stride, ::stride] = True
        ok &= keep
    flat = np.flatnonzero(ok)
    rows, cols = np.divmod(flat, intrinsics.width)
    z = depth.ravel()[flat].astype(np.float64)
    rx, ry = _rays(intrinsics)
    p_opt = np.stack([rx[cols] * z, ry[rows] * z, z], axis=1)
    T = np.asarray(T_robot_from_optical, dtype=np.float64)
    pts = p_opt @ T[:3, :3].T + T[:3, 3]
    return pts, flat


def height_above_plane(
    depth_m: np.ndarray, intrinsics: CameraIntrinsics, T_robot_from_optical: np.ndarray, plane: np.ndarray
) -> np.ndarray:
    """Signed height (m) of every pixel's point above ``plane`` (a, b, c, d); NaN where there is no return."""
    T = np.asarray(T_robot_from_optical, dtype=np.float64)
    n = np.asarray(plane[:3], dtype=np.float64)
    n_opt = T[:3, :3].T @ n
    const = float(n @ T[:3, 3] + plane[3])
    rx, ry = _rays(intrinsics)
    factor = n_opt[0] * rx[None, :] + n_opt[1] * ry[:, None] + n_opt[2]
    depth = np.asarray(depth_m, dtype=np.float32)
    return np.where(depth > 0, depth * factor.astype(np.float32) + np.float32(const), np.float32(np.nan))


def voxel_downsample(points: np.ndarray, voxel_m: float) -> np.ndarray:
    """Mean point per occupied voxel (numpy; deterministic order: voxels sorted by their integer key)."""
    if voxel_m <= 0 or len(points) == 0:
        return np.asarray(points, dtype=np.float64)
    keys = np.floor(points / voxel_m).astype(np.int64)
    keys -= keys.min(axis=0)
    span = keys.max(axis=0) + 1
    linear = (keys[:, 2] * span[1] + keys[:, 1]) * span[0] + keys[:, 0]
    _, inverse, counts = np.unique(linear, return_inverse=True, return_counts=True)
    out = np.zeros((len(counts), 3))
    for k in range(3):
        out[:, k] = np.bincount(inverse, weights=points[:, k], minlength=len(counts))
    return out / counts[:, None]


def _o3d():  # type: ignore[no-untyped-def]
    import open3d as o3d

    return o3d


def _cloud(points: np.ndarray):  # type: ignore[no-untyped-def]
    o3d = _o3d()
    pc = o3d.geometry.PointCloud()
    pc.points = o3d.utility.Vector3dVector(np.ascontiguousarray(points, dtype=np.float64))
    return pc


def remove_plane(points_for_fit: np.ndarray, config: PerceptionConfig | None = None) -> np.ndarray:
    """Fit the dominant (table) plane by RANSAC; returns (a, b, c, d) with the normal up (c > 0).

    Keep a point p as an object point when ``a·x + b·y + c·z + d > plane_distance_m``. The RANSAC is numpy
    with a seeded Generator (``plane_seed``): open3d's multithreaded ``segment_plane`` gave different planes
    on repeated calls with the same seed, which broke "same seed, same files". All hypotheses are scored at
    once; the best (first on ties) is refined by least squares on its inliers.
    """
    cfg = config or PerceptionConfig()
    pts = np.asarray(points_for_fit, dtype=np.float64)
    if len(pts) < 3:
        raise InputError("cannot fit the table plane: fewer than 3 points; is the table in view?")
    rng = np.random.default_rng(cfg.plane_seed)
    score_pts = pts[:: max(1, len(pts) // cfg.plane_score_points)]
    idx = rng.integers(0, len(pts), size=(cfg.plane_ransac_iterations, 3))
    p0, p1, p2 = pts[idx[:, 0]], pts[idx[:, 1]], pts[idx[:, 2]]
    normals = np.cross(p1 - p0, p2 - p0)
    length = np.linalg.norm(normals, axis=1)
    ok = length > 1e-12
    normals = normals[ok] / length[ok, None]
    offsets = -np.einsum("ij,ij->i", normals, p0[ok])
    if len(normals) == 0:
        raise InputError("cannot fit the table plane: the points are collinear")
    threshold = cfg.plane_distance_m / 2
    counts = (np.abs(score_pts @ normals.T + offsets) < threshold).sum(axis=0)
    best = int(np.argmax(counts))
    inl = pts[np.abs(pts @ normals[best] + offsets[best]) < threshold]
    c = inl.mean(axis=0)
    _, _, vt = np.linalg.svd(inl - c, full_matrices=False)
    n = vt[2]
    if n[2] < 0:
        n = -n
    if abs(float(n[2])) < 0.5:
        raise InputError(f"the dominant plane (normal {np.round(n, 3).tolist()}) is not horizontal; no table in view")
    return np.array([n[0], n[1], n[2], -float(n @ c)])


def segment_cloud(
    points: np.ndarray, labels: np.ndarray | None = None, config: PerceptionConfig | None = None
) -> dict[int, np.ndarray]:
    """Split object points into segments -> {label: point indices}.

    With ``labels`` (an instance label per point, -1 = none; the simulated instance segmentation) points are
    grouped by label; without, open3d DBSCAN clusters them. Segments smaller than ``min_segment_points``
    are dropped.
    """
    cfg = config or PerceptionConfig()
    out: dict[int, np.ndarray] = {}
    if len(points) == 0:
        return out
    if labels is None:
        # DBSCAN on a voxel-downsampled copy, labels carried back to every point by its nearest voxel
        from scipy.spatial import cKDTree

        coarse = voxel_downsample(points, cfg.dbscan_voxel_m)
        coarse_lab = np.asarray(
            _cloud(coarse).cluster_dbscan(eps=cfg.dbscan_eps_m, min_points=cfg.dbscan_min_points, print_progress=False)
        )
        _, nearest = cKDTree(coarse).query(points, k=1)
        lab = coarse_lab[np.asarray(nearest)]
    else:
        lab = np.asarray(labels)
    for k in np.unique(lab):
        if k < 0:
            continue
        idx = np.flatnonzero(lab == k)
        if len(idx) >= cfg.min_segment_points:
            out[int(k)] = idx
    return out


def estimate_normals(
    points: np.ndarray, camera_position: np.ndarray, config: PerceptionConfig | None = None
) -> np.ndarray:
    """Unit normals (open3d hybrid KNN/radius PCA), oriented towards the camera."""
    cfg = config or PerceptionConfig()
    o3d = _o3d()
    pc = _cloud(points)
    pc.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=cfg.normal_radius_m, max_nn=cfg.normal_max_nn))
    pc.orient_normals_towards_camera_location(np.asarray(camera_position, dtype=np.float64))
    n = np.asarray(pc.normals)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
