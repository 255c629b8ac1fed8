"""Cutting a stack at the seam where the lower object's flat walls end: a box on an open square cup, a ball in one.

The stack split (:mod:`.stacks`) cuts where an object rests on a support's flat top, and the rim cut
(:mod:`.rims`) where it rests on a round cup's rim. Neither sees an object resting on an open container with
flat walls (a square cup, a tray): its top is a thin rim, hidden under a box set on it, and no circle fits its
walls. A box wider than the cup hides the cup's rim and its own bottom; a ball in the cup hides the inside.
What still shows is where the walls change: the lower object's flat, vertical faces run from the table up to one
height and end there, and what rises above that height has faces of its own that begin there (a box, set
askew) or none (a ball). The seam cut finds the vertical faces and cuts at such a height:

1. **Faces.** The wall voxels (normal within ``max_wall_tilt_deg`` of horizontal) vote in a histogram over their
   normal's azimuth (bins of ``azimuth_step_deg``) and their offset along it from the segment's centroid (bins of
   ``offset_step_m``); the best-voted bin (summed with its neighbours) starts a face: the wall voxels whose
   normals lie within ``azimuth_tolerance_deg`` of its azimuth and within ``distance_tolerance_m`` of its plane.
   The plane is refitted (mean normal, median offset) three times, the face keeps its densest height band
   (:func:`.shape_fit.dense_band`), and its voxels leave the vote; up to ``max_faces`` faces of at least
   ``min_face_points`` voxels. A face is flat when its normals turn by at most ``max_face_turn`` in z over its
   height (the slope of n_z against z times the height): a ball's side, whose normals turn by its height over its
   radius, is no face.
2. **Seam.** A height h, the top of a face standing on the table (its foot within ``foot_m`` of the segment's
   lowest point), is a seam when, together:

   - the faces standing on the table whose tops lie together (sorted by top, each within ``top_tolerance_m`` of
     the one before; h the highest) hold at least ``min_lower_points`` voxels, and h lies at least
     ``min_lower_height_m`` over the table;
   - no flat face runs through it (foot more than ``crossing_m`` under h and top more than ``crossing_m`` over
     it): one object's walls do not stop at another's top;
   - at least ``min_load_points`` voxels lie higher than the highest of those tops plus ``clearance_m`` (the
     load), spanning at least ``min_load_rise_m`` in height (5th to 95th percentile), the lowest of them within
     ``max_rest_gap_m`` of the top (resting on it, not floating over it);
   - the load ends at the seam: fewer than ``max_through_points`` of the voxels more than ``seam_depth_m`` under
     it lie on the sphere fitted to the load (least squares; within ``through_tolerance_m``, normals within
     ``through_angle_deg`` of radial). A ball beside the lower object and taller than it shows its cap over the
     seam and its sides going on down past it; a ball in a cup hides its lower half inside the cup, and a box set
     on a cup has its bottom at the seam. (A cylinder beside the lower object is kept whole by the second rule:
     the chords of its wall pass for flat faces that run through the seam.)

   The lowest seam cuts.
3. **Cut.** Every voxel higher than the seam's top plus ``cut_margin_m`` is the load (piece 1); the rest (the
   lower object, with its rim) keeps the segment's label (piece 0).

It runs last in the robot regime, after the cylinder cut: a segment that still holds a stack then is one the
other cuts could not open. The parameters were set on the depth frames of development seeds 101-200 (robot
regime, 500 frames): merged segments 50 -> 38, fragments 31 -> 34 (12 merges freed, one changed; three new
fragments); on seeds 201-230, not looked at while setting them, merged 17 -> 15, fragments 15 -> 15. Pure numpy/scipy
(the load's sphere is :func:`.shape_fit.fit_round`); deterministic (no random draws; histogram ties go to the lower
bin).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .shape_fit import dense_band, fit_round, round_inliers, segment_arrays, spread, wrap_deg

__all__ = ["Face", "SeamSplit", "find_seam", "split_seams", "vertical_faces"]


@dataclass(frozen=True)
class SeamSplit:
    """Parameters of :func:`split_seams` (metres, degrees; point counts are voxels of the segment's cloud)."""

    max_wall_tilt_deg: float = 20.0
    azimuth_step_deg: float = 3.0
    offset_step_m: float = 0.004
    azimuth_tolerance_deg: float = 15.0
    distance_tolerance_m: float = 0.003
    min_face_points: int = 30
    max_faces: int = 10
    band_bin_m: float = 0.01
    min_bin_share: float = 0.2
    # a flat face's normals turn by at most this in z over its height (a ball's side of height h and radius r: h / r)
    max_face_turn: float = 0.35
    foot_m: float = 0.01
    top_tolerance_m: float = 0.015
    crossing_m: float = 0.015
    min_lower_points: int = 60
    min_lower_height_m: float = 0.03
    clearance_m: float = 0.008
    min_load_points: int = 40
    min_load_rise_m: float = 0.02
    max_rest_gap_m: float = 0.02
    seam_depth_m: float = 0.01
    # the load ends at the seam: fewer than max_through_points voxels under it lie on the sphere fitted to the load
    # (within through_tolerance_m, normals within through_angle_deg of radial); a ball beside the lower object does
    max_through_points: int = 20
    through_tolerance_m: float = 0.004
    through_angle_deg: float = 30.0
    cut_margin_m: float = 0.005

    def __post_init__(self) -> None:
        steps = (self.azimuth_step_deg, self.offset_step_m, self.distance_tolerance_m, self.band_bin_m)
        if min(steps) <= 0 or not 0 < self.max_wall_tilt_deg < 90 or not 0 < self.azimuth_tolerance_deg < 90:
            raise InputError(
                "SeamSplit: azimuth_step_deg, offset_step_m, distance_tolerance_m and band_bin_m must be > 0 and "
                f"max_wall_tilt_deg, azimuth_tolerance_deg in (0, 90); got {steps}, {self.max_wall_tilt_deg}, "
                f"{self.azimuth_tolerance_deg}"
            )
        lengths = (self.foot_m, self.top_tolerance_m, self.crossing_m, self.min_lower_height_m, self.clearance_m,
                   self.min_load_rise_m, self.max_rest_gap_m, self.seam_depth_m, self.cut_margin_m)  # fmt: skip
        if min(lengths) < 0 or self.max_face_turn < 0:
            raise InputError(
                f"SeamSplit: the lengths and max_face_turn must be >= 0; got {lengths}, {self.max_face_turn}"
            )
        counts = (self.min_face_points, self.max_faces, self.min_lower_points, self.min_load_points,
                  self.max_through_points)  # fmt: skip
        if min(counts) < 1 or not 0.0 < self.min_bin_share <= 1.0:
            raise InputError(
                "SeamSplit: min_face_points, max_faces, min_lower_points, min_load_points and max_through_points must "
                f"be >= 1 and min_bin_share in (0, 1]; got {counts}, {self.min_bin_share}"
            )
        if self.through_tolerance_m <= 0 or not 0 < self.through_angle_deg < 90:
            raise InputError(
                "SeamSplit: through_tolerance_m must be > 0 and through_angle_deg in (0, 90); got "
                f"{self.through_tolerance_m}, {self.through_angle_deg}"
            )


@dataclass(frozen=True)
class Face:
    """A flat vertical face: its outward normal's azimuth (degrees, robot frame), its voxels (indices into the
    segment), their lowest and highest z (m) and how far its normals turn in z over its height."""

    azimuth_deg: float
    inliers: np.ndarray
    bottom_m: float
    top_m: float
    turn: float


def _face_start(a_bin: np.ndarray, d: np.ndarray, cfg: SeamSplit) -> tuple[float, float, int]:
    """(azimuth, offset, votes) of the best-voted bin of the remaining wall voxels (their azimuth bins ``a_bin`` and
    offsets ``d`` along their own normals), each bin summed with its eight neighbours (azimuth wrapping round)."""
    n_az = round(360.0 / cfg.azimuth_step_deg)
    d_lo = float(d.min())
    d_bin = np.floor((d - d_lo) / cfg.offset_step_m).astype(np.int64)
    grid = np.zeros((n_az, int(d_bin.max()) + 3))
    np.add.at(grid, (a_bin, d_bin + 1), 1.0)
    summed = np.roll(grid, -1, axis=0) + grid + np.roll(grid, 1, axis=0)
    summed = summed[:, :-2] + summed[:, 1:-1] + summed[:, 2:]
    k = int(np.argmax(summed))
    ka, kd = divmod(k, summed.shape[1])
    return -180.0 + (ka + 0.5) * cfg.azimuth_step_deg, d_lo + (kd + 0.5) * cfg.offset_step_m, int(summed[ka, kd])


def vertical_faces(points: np.ndarray, normals: np.ndarray, config: SeamSplit | None = None) -> list[Face]:
    """The flat vertical faces of a segment (step 1 of the module docstring), most voxels first among those found
    in one pass; faces whose normals turn more than ``max_face_turn`` are left out."""
    cfg = config or SeamSplit()
    p, n = segment_arrays(points, normals, "vertical_faces")
    horizontal = np.linalg.norm(n[:, :2], axis=1)
    wall = np.flatnonzero(horizontal >= np.cos(np.radians(cfg.max_wall_tilt_deg)))
    if len(wall) < cfg.min_face_points:
        return []
    h = n[wall, :2] / horizontal[wall, None]
    phi = np.degrees(np.arctan2(h[:, 1], h[:, 0]))
    xy = p[wall, :2] - p[wall, :2].mean(axis=0)
    # each wall voxel's vote, the same for every face: its azimuth bin and its offset along its own normal
    own = np.column_stack([np.cos(np.radians(phi)), np.sin(np.radians(phi))])
    d_own = np.einsum("ij,ij->i", xy, own)
    a_bin = np.floor((phi + 180.0) / cfg.azimuth_step_deg).astype(np.int64) % round(360.0 / cfg.azimuth_step_deg)
    left = np.ones(len(wall), dtype=bool)
    faces: list[Face] = []
    for _ in range(cfg.max_faces):
        if left.sum() < cfg.min_face_points:
            break
        rest = np.flatnonzero(left)
        a0, d0, votes = _face_start(a_bin[rest], d_own[rest], cfg)
        if votes < cfg.min_face_points:
            break
        member = np.zeros(len(wall), dtype=bool)
        for _ in range(3):
            u = np.array([np.cos(np.radians(a0)), np.sin(np.radians(a0))])
            member = left & (np.abs(wrap_deg(phi - a0)) <= cfg.azimuth_tolerance_deg)
            member &= np.abs(xy @ u - d0) <= cfg.distance_tolerance_m
            if member.sum() < cfg.min_face_points:
                break
            mean = h[member].mean(axis=0)
            a0 = float(np.degrees(np.arctan2(mean[1], mean[0])))
            u = np.array([np.cos(np.radians(a0)), np.sin(np.radians(a0))])
            d0 = float(np.median(xy[member] @ u))
        if not member.any():  # the vote's own bin holds no inlier of its refitted plane: retire what voted for it
            member = left & (np.abs(wrap_deg(phi - a0)) <= cfg.azimuth_step_deg)
        left &= ~member
        idx = wall[np.flatnonzero(member)]
        if len(idx) < cfg.min_face_points:
            continue
        idx = idx[dense_band(p[idx, 2], cfg.band_bin_m, cfg.min_bin_share)]
        if len(idx) < cfg.min_face_points:
            continue
        z = p[idx, 2]
        height = float(z.max() - z.min())
        turn = abs(float(np.polyfit(z, n[idx, 2], 1)[0])) * height if height > 0 else 0.0
        if turn <= cfg.max_face_turn:
            faces.append(Face(a0, idx, float(z.min()), float(z.max()), turn))
    return faces


def _by_top(faces: list[Face], gap_m: float) -> list[list[Face]]:
    """The faces grouped by their tops, lowest group first: sorted by top, a gap over ``gap_m`` starts a group."""
    groups: list[list[Face]] = []
    for f in sorted(faces, key=lambda f: f.top_m):
        if groups and f.top_m - groups[-1][-1].top_m <= gap_m:
            groups[-1].append(f)
        else:
            groups.append([f])
    return groups


def _goes_on_down(p: np.ndarray, n: np.ndarray, load: np.ndarray, under: np.ndarray, cfg: SeamSplit) -> bool:
    """Whether the load's surface goes on down past the seam: at least ``max_through_points`` of the voxels
    ``under`` it lie on the sphere fitted to it (a ball beside the lower object, its cap over the seam)."""
    if not under.any():
        return False
    centre, radius = fit_round(p[load], "the seam cut's load")
    below = np.flatnonzero(under)
    on = round_inliers(p[below], n[below], centre, radius, cfg.through_tolerance_m, cfg.through_angle_deg)
    return len(on) >= cfg.max_through_points


def find_seam(points: np.ndarray, normals: np.ndarray, config: SeamSplit | None = None) -> float | None:
    """The height (z, m) of the lowest seam's top (step 2 of the module docstring), or None."""
    cfg = config or SeamSplit()
    p, n = segment_arrays(points, normals, "find_seam")
    if len(p) < cfg.min_lower_points + cfg.min_load_points:
        return None
    faces = vertical_faces(p, n, cfg)
    base = float(p[:, 2].min())
    standing = [f for f in faces if f.bottom_m <= base + cfg.foot_m]
    for lower in _by_top(standing, cfg.top_tolerance_m):
        top = lower[-1].top_m
        if top - base < cfg.min_lower_height_m or sum(len(f.inliers) for f in lower) < cfg.min_lower_points:
            continue
        if any(f.bottom_m < top - cfg.crossing_m and f.top_m > top + cfg.crossing_m for f in faces):
            continue
        load = p[:, 2] > top + cfg.clearance_m
        if load.sum() < cfg.min_load_points or p[load, 2].min() > top + cfg.max_rest_gap_m:
            continue
        if spread(p[load, 2]) < cfg.min_load_rise_m:
            continue
        if _goes_on_down(p, n, load, p[:, 2] < top - cfg.seam_depth_m, cfg):
            continue
        return top
    return None


def split_seams(points: np.ndarray, normals: np.ndarray, config: SeamSplit | None = None) -> np.ndarray:
    """Piece label per voxel: 1 for the load over the lowest seam, 0 for the flat-walled object under it; all
    zeros when the segment has no seam. ``points`` and ``normals`` (N, 3) are the segment's voxels and their
    camera-oriented normals (robot frame, z up)."""
    cfg = config or SeamSplit()
    p, n = segment_arrays(points, normals, "split_seams")
    top = find_seam(p, n, cfg)
    if top is None:
        return np.zeros(len(p), dtype=np.intp)
    return np.asarray(p[:, 2] > top + cfg.cut_margin_m, dtype=np.intp)
