"""The 66 visual features of Table I from one object's segment, and the whole depth-frame pipeline.

Layout (the vocabulary's ``entity_features.blocks``):

- position xyz [0, 3): centre of the segment's axis-aligned bounding box, robot frame (m);
- dimensions w h d [3, 6): bounding-box extents along y (width), z (height) and x (depth), m;
- normal zenith histogram [6, 26): angle between normal and +z, 20 bins over [0, π];
- normal azimuth histogram [26, 46): atan2(n_y, n_x), 20 bins over [−π, π];
- shape index histogram [46, 66): 20 bins over [−1, 1] (see :mod:`semantic_map.perception.shape_index`).

Each histogram is normalised to sum 1.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .amodal import AmodalJoin, join_pieces
from .convexity import ConvexSplit, split_concave
from .cylinders import CylinderSplit, split_cylinders
from .plates import PlateSplit, find_plate, plate_pieces
from .pointcloud import (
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
from .rims import RimSplit, split_rims
from .seams import SeamSplit, split_seams
from .shape_index import shape_index
from .spheres import SphereSplit, split_spheres
from .stacks import StackSplit, split_stack

__all__ = ["VISUAL_LENGTH", "FramePerception", "histogram", "perceive_frame", "visual_features"]

VISUAL_LENGTH = 66


def histogram(values: np.ndarray, lo: float, hi: float, bins: int) -> np.ndarray:
    """Normalised histogram (sums to 1; all zeros for no values). Values at ``hi`` fall in the last bin."""
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0:
        return np.zeros(bins)
    k = np.clip(((v - lo) / (hi - lo) * bins).astype(np.int64), 0, bins - 1)
    h = np.bincount(k, minlength=bins).astype(np.float64)
    return h / h.sum()


def visual_features(segment: Segment, config: PerceptionConfig | None = None) -> np.ndarray:
    """The 66-vector of one segment (points and camera-oriented normals in the robot frame)."""
    cfg = config or PerceptionConfig()
    pts, nrm = segment.points, segment.normals
    if len(pts) < 6:
        raise InputError(f"segment {segment.label} has {len(pts)} points; at least 6 are needed for features")
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = 0.5 * (lo + hi)
    ext = hi - lo
    dims_whd = np.array([ext[1], ext[2], ext[0]])
    zen = np.arccos(np.clip(nrm[:, 2], -1.0, 1.0))
    azi = np.arctan2(nrm[:, 1], nrm[:, 0])
    stride = max(1, int(np.ceil(len(pts) / cfg.max_shape_points)))
    query = np.arange(0, len(pts), stride)
    si = shape_index(pts, nrm, cfg.quadric_neighbours, cfg.flat_curvedness_per_m, query=query)
    b = cfg.histogram_bins
    return np.concatenate(
        [
            centre,
            dims_whd,
            histogram(zen, 0.0, np.pi, b),
            histogram(azi, -np.pi, np.pi, b),
            histogram(si, -1.0, 1.0, b),
        ]
    )


def _capped_voxels(points: np.ndarray, cfg: PerceptionConfig) -> np.ndarray:
    """Voxel-downsample at ``voxel_m``, coarsening (deterministically) until at most ``max_segment_points``."""
    voxel = cfg.voxel_m
    p = voxel_downsample(points, voxel)
    for _ in range(4):
        if len(p) <= cfg.max_segment_points or voxel <= 0:
            break
        voxel *= 1.05 * float(np.sqrt(len(p) / cfg.max_segment_points))
        p = voxel_downsample(points, voxel)
    return p


class _SegmentClouds:
    """Each segment's capped voxel cloud and its normals, computed once: a step that leaves a segment whole keeps
    its index array (the same object), so the later steps and the features reuse both."""

    def __init__(self, points: np.ndarray, camera_xyz: np.ndarray, cfg: PerceptionConfig) -> None:
        self.points, self.camera_xyz, self.cfg = points, camera_xyz, cfg
        self._cache: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray | None]] = {}  # id(idx) -> idx, voxels, normals

    def _entry(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        hit = self._cache.get(id(idx))
        if hit is None or hit[0] is not idx:
            hit = (idx, _capped_voxels(self.points[idx], self.cfg), None)
            self._cache[id(idx)] = hit
        return hit

    def voxels(self, idx: np.ndarray) -> np.ndarray:
        return self._entry(idx)[1]

    def normals(self, idx: np.ndarray) -> np.ndarray:
        held, p, n = self._entry(idx)
        if n is None:
            n = estimate_normals(p, self.camera_xyz, self.cfg)
            self._cache[id(idx)] = (held, p, n)
        return n


def _split_stacks(parts: dict[int, np.ndarray], clouds: _SegmentClouds, stacks: StackSplit) -> dict[int, np.ndarray]:
    out: dict[int, np.ndarray] = {}
    extra = max(parts, default=-1) + 1
    for label, idx in parts.items():
        p = clouds.voxels(idx)
        cuts = split_stack(p, clouds.normals(idx), stacks) if len(p) >= 6 else []
        if not cuts:
            out[label] = idx
            continue
        level = np.searchsorted(np.asarray(cuts), clouds.points[idx, 2])  # 0: below the first cut (the support), 1 ...
        extra = _relabel_pieces(out, label, idx, level, len(cuts) + 1, extra, clouds.cfg)
    return out


def _relabel_pieces(out: dict[int, np.ndarray], label: int, idx: np.ndarray, level: np.ndarray, n_levels: int,
                    extra: int, cfg: PerceptionConfig) -> int:  # fmt: skip
    """Put the pieces ``idx[level == k]`` of segment ``label`` into ``out``: piece 0 keeps the label, the others
    take new labels from ``extra`` on; pieces under ``cfg.min_segment_points`` are dropped. Returns the next
    free label."""
    for k in range(n_levels):
        part = idx[level == k]
        if len(part) < cfg.min_segment_points:
            continue
        if k == 0:
            out[label] = part
        else:
            out[extra] = part
            extra += 1
    return extra


def _split_parts(
    parts: dict[int, np.ndarray], clouds: _SegmentClouds, split: Callable[[np.ndarray, np.ndarray], np.ndarray]
) -> dict[int, np.ndarray]:
    """Each segment's voxel cloud and normals through ``split`` (piece label per voxel, 0 keeps the segment's
    label); every point takes its nearest voxel's piece."""
    from scipy.spatial import cKDTree

    out: dict[int, np.ndarray] = {}
    extra = max(parts, default=-1) + 1
    for label, idx in parts.items():
        p = clouds.voxels(idx)
        pieces = split(p, clouds.normals(idx)) if len(p) >= 6 else np.zeros(len(p), dtype=np.intp)
        if pieces.max(initial=0) == 0:
            out[label] = idx
            continue
        _, nearest = cKDTree(p).query(clouds.points[idx], k=1)
        level = pieces[np.asarray(nearest)]
        extra = _relabel_pieces(out, label, idx, level, int(pieces.max()) + 1, extra, clouds.cfg)
    return out


class _PlateReads:
    """:func:`~.plates.find_plate` of each segment's voxel cloud, read once: the plate stage reads every segment, and
    the concave stage asks again of the segments the plate stage left as they were, whose voxel array is the same
    object (:class:`_SegmentClouds`); only the pieces the plate cut made are read anew."""

    def __init__(self, cfg: PlateSplit) -> None:
        self.cfg = cfg
        self._read: dict[int, tuple[np.ndarray, np.ndarray | None]] = {}  # id(voxels) -> voxels, plate mask

    def plate(self, points: np.ndarray, normals: np.ndarray) -> np.ndarray | None:
        hit = self._read.get(id(points))
        if hit is None or hit[0] is not points:
            hit = (points, find_plate(points, normals, self.cfg))
            self._read[id(points)] = hit
        return hit[1]

    def pieces(self, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """The plate stage: :func:`~.plates.split_plates`' pieces."""
        return plate_pieces(self.plate(points, normals), len(points))


def _split_concave_but_plates(
    points: np.ndarray, normals: np.ndarray, convexity: ConvexSplit, plates: _PlateReads | None
) -> np.ndarray:
    """The concave split of a segment (:func:`~.convexity.split_concave`), but none of one the plate cut reads as a
    whole plate (``plates``; None: every segment is split): the crease where a plate's floor meets its rim is
    concave, and the split would cut a plate seen alone in two there."""
    if plates is not None:
        plate = plates.plate(points, normals)
        if plate is not None and plate.all():
            return np.zeros(len(points), dtype=np.intp)
    return split_concave(points, normals, convexity)


@dataclass(frozen=True)
class FramePerception:
    """What one depth frame yields: the table plane, segments and their visual features; ``pixels[label]``
    are the flat image indices of a segment's points (before its voxel downsampling)."""

    plane: np.ndarray  # (a, b, c, d), normal up
    segments: dict[int, Segment]
    features: dict[int, np.ndarray]
    pixels: dict[int, np.ndarray] = field(default_factory=dict)


def perceive_frame(
    depth_m: np.ndarray,
    intrinsics: CameraIntrinsics,
    T_robot_from_optical: np.ndarray,
    instance_labels: np.ndarray | None = None,
    config: PerceptionConfig | None = None,
    only: set[int] | None = None,
    stacks: StackSplit | None = None,
    convexity: ConvexSplit | None = None,
    amodal: AmodalJoin | None = None,
    spheres: SphereSplit | None = None,
    cylinders: CylinderSplit | None = None,
    rims: RimSplit | None = None,
    plates: PlateSplit | None = None,
    seams: SeamSplit | None = None,
) -> FramePerception:
    """Depth frame -> table plane removal -> segments -> normals -> 66 visual features per segment.

    ``instance_labels`` (H, W) gives an instance id per pixel (-1: none): the simulated instance segmentation
    used where objects touch (stacks). Without it, segments are DBSCAN clusters (labels 0, 1, ...).
    ``only`` restricts feature extraction to these labels. ``stacks`` (DBSCAN segments only) splits a
    segment holding an object that rests on another's flat top (:func:`~.stacks.split_stack`); the upper parts
    get new labels after the DBSCAN ones. ``rims`` (DBSCAN segments only, after ``stacks``) cuts an open cup out
    from under what rests on its rim (:func:`~.rims.split_rims`); its pieces get new labels too. ``plates``
    (DBSCAN segments only, next) cuts a plate out of what touches or rests on it (:func:`~.plates.split_plates`);
    its pieces get new labels too. ``convexity`` (DBSCAN segments only, after ``plates``) splits a
    segment at its concave boundaries (:func:`~.convexity.split_concave`: touching objects, a ball in a cup), but
    not one that ``plates`` reads as a whole plate (:func:`~.plates.find_plate`: its rim-floor crease is concave);
    its pieces, too, get new labels. ``amodal`` (DBSCAN segments only, next) joins the segments that are pieces
    of one object (:func:`~.amodal.join_pieces`: seen on both sides of a nearer occluder, a handle behind or
    beside its cup); a joined segment keeps its smallest label. ``spheres`` then cuts the balls out of the segments
    (:func:`~.spheres.split_spheres`), and ``cylinders`` the upright cylinders and cups
    (:func:`~.cylinders.split_cylinders`); their pieces get new labels too. ``seams`` (DBSCAN segments only,
    last) cuts what rests on a flat-walled object at the seam where its walls end (:func:`~.seams.split_seams`: a
    box on a square cup, a ball in one); the load gets a new label.
    """
    cfg = config or PerceptionConfig()
    fit_pts, _ = depth_to_points(depth_m, intrinsics, T_robot_from_optical, stride=cfg.plane_stride_px)
    plane = remove_plane(fit_pts, cfg)
    mask = height_above_plane(depth_m, intrinsics, T_robot_from_optical, plane) > cfg.plane_distance_m
    if instance_labels is not None:
        lab_img = np.asarray(instance_labels)
        mask &= np.isin(lab_img, list(only)) if only is not None else lab_img >= 0
    pts, flat = depth_to_points(depth_m, intrinsics, T_robot_from_optical, mask=mask)
    labels = None if instance_labels is None else np.asarray(instance_labels).ravel()[flat]
    parts = segment_cloud(pts, labels, cfg)
    cam = T_robot_from_optical[:3, 3]
    clouds = _SegmentClouds(pts, cam, cfg)
    if stacks is not None and instance_labels is None:
        parts = _split_stacks(parts, clouds, stacks)
    if rims is not None and instance_labels is None:
        parts = _split_parts(parts, clouds, lambda p, n: split_rims(p, n, rims))
    plate_reads = _PlateReads(plates) if plates is not None and instance_labels is None else None
    if plate_reads is not None:
        parts = _split_parts(parts, clouds, plate_reads.pieces)
    if convexity is not None and instance_labels is None:
        parts = _split_parts(parts, clouds, lambda p, n: _split_concave_but_plates(p, n, convexity, plate_reads))
    if amodal is not None and instance_labels is None:
        parts = join_pieces(parts, pts, flat, depth_m, amodal)
    if spheres is not None and instance_labels is None:
        parts = _split_parts(parts, clouds, lambda p, n: split_spheres(p, n, spheres))
    if cylinders is not None and instance_labels is None:
        parts = _split_parts(parts, clouds, lambda p, n: split_cylinders(p, n, cylinders))
    if seams is not None and instance_labels is None:
        parts = _split_parts(parts, clouds, lambda p, n: split_seams(p, n, seams))
    segments: dict[int, Segment] = {}
    features: dict[int, np.ndarray] = {}
    pixels: dict[int, np.ndarray] = {}
    for label, idx in parts.items():
        if only is not None and label not in only:
            continue
        p = clouds.voxels(idx)
        if len(p) < 6:
            continue
        seg = Segment(label, p, clouds.normals(idx))
        segments[label] = seg
        features[label] = visual_features(seg, cfg)
        pixels[label] = flat[idx]
    return FramePerception(plane, segments, features, pixels)
