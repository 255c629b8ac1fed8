"""Cutting an upright cylinder out of a segment: a cylinder or a cup against a neighbour, under or on a stack.

Where an upright cylinder (a can, a cup) touches a box, a tool or another cylinder, or carries something on
its top, DBSCAN joins them, and where the crease between them is hidden or smoothed away the concave split
finds nothing to cut along. What tells the cylinder apart is its wall: points whose normals are horizontal
and point away from one vertical axis, at one distance from it. The cut (the circle model of RANSAC shape
detection on the wall's horizontal cross-section, by votes instead of random draws):

1. **Vote.** Every wall voxel (normal within ``max_wall_tilt_deg`` of horizontal) votes, for each radius r of
   a grid from ``min_radius_m`` to ``max_radius_m`` (step ``radius_step_m``), for the axis at x − r h (h its
   normal's horizontal direction), binned in cells of ``vote_cell_m``.
2. **Fit.** The ``candidates`` best-voted (radius, cell) pairs are refined: the inliers are the wall voxels
   within ``distance_tolerance_m`` of the circle (horizontally) whose normals lie within
   ``normal_tolerance_deg`` of the radial direction, or within half the arc a normal patch of
   ``normal_patch_m`` spans on the circle where that is more (on a thin wall a normal whose patch runs off the
   wall at its silhouette or contact leans by that much); the circle is refitted (algebraic least squares)
   three times.
3. **Accept.** A wall is a cylinder's when, together:

   - it has at least ``min_wall_points`` inliers in one band up the axis (the longest run of ``band_bin_m``
     height bins each holding ``min_bin_share`` of the fullest bin's inliers: a box resting on the cylinder
     touches the circle in sparse strips above it), reaching ``min_height_m`` up;
   - they turn at least ``min_azimuth_span_deg`` around it (5th to 95th percentile) without a gap over
     ``max_azimuth_gap_deg`` (a box's corner gives two strips a quarter turn apart, where a circle touches
     its two faces);
   - at least ``min_wall_share`` of the wall voxels within ``wall_reach_m`` outside the circle, over the
     inliers' heights, are inliers (a flat face runs on past the circle's tangent); with
     ``skip_facing_walls`` the voxels outside the circle whose normals face the axis are left out (a face
     running on past the tangent faces away from the axis; one turned towards it is a neighbour's side set
     against the wall);
   - at least ``min_ridge_share`` of them bend one way only (the smaller principal curvature of a local
     quadric fit under 1/(4r); a ball's equator bends both ways), and at least ``min_bend_share`` of them
     bend by the circle's curvature (the larger principal curvature at least ``min_bend_ratio`` / r: a box's
     vertical edge, whose two flat faces a small circle touches near its corner, does not bend).
4. **Cut.** The cylinder is every voxel within ``piece_margin_m`` of the circle (horizontally) from the
   wall's bottom (less ``piece_margin_m``) to its top (plus ``top_margin_m``: the top's rim, whose normals
   the estimate tilts, and the top itself): its floor, rim and inside come with it. The rest falls into
   connected pieces (voxels closer than ``adjacency_m``); a small piece (under ``min_rest_points``) or a
   handle (reaching at most ``handle_reach_m`` out of the wall, within the wall's heights, its lowest point
   more than ``handle_lift_m`` over the segment's lowest point: a handle is held up by the wall, whereas a
   neighbour that reaches down to the table stands on it) goes back to the cylinder. The cut is made only
   when something is left; up to ``max_cylinders`` are cut out of one segment, best first.

Pure numpy/scipy; deterministic (no random draws; vote ties go to the lower radius, then the lower cell).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from .shape_fit import (
    azimuths_deg,
    connected_parts,
    dense_band,
    fit_round,
    lean_tolerance_deg,
    round_inliers,
    segment_arrays,
    spread,
    vote_peaks,
)

__all__ = ["Cylinder", "CylinderSplit", "WallTest", "accept_wall", "best_cylinder", "fit_circle", "split_cylinders"]

# an acceptance test of a fitted wall (step 3): (points, normals, wall voxel indices, inlier positions into them,
# axis xy, radius, parameters) -> whether the wall is a cylinder's; accept_wall is the default
WallTest = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, "CylinderSplit"], bool]


@dataclass(frozen=True)
class CylinderSplit:
    """Parameters of :func:`split_cylinders` (metres, degrees; point counts are voxels of the segment's cloud)."""

    # the thinnest cylinders' radius is 1 cm; a wall seen over half a turn through noisy normals fits a little
    # smaller (a cup handle's grip, 4 mm, stays far below)
    min_radius_m: float = 0.007
    max_radius_m: float = 0.05
    radius_step_m: float = 0.002
    vote_cell_m: float = 0.005
    candidates: int = 6
    max_wall_tilt_deg: float = 20.0
    distance_tolerance_m: float = 0.003
    normal_tolerance_deg: float = 25.0
    # the radius of the patch the pipeline's normals are fitted over (PerceptionConfig.normal_radius_m): on a
    # thin wall the patch turns through a wide arc and a normal near the wall's silhouette or contact, whose
    # patch runs off the wall on one side, leans by up to half of it (see shape_fit.lean_tolerance_deg); 0: no allowance
    normal_patch_m: float = 0.015
    min_wall_points: int = 40
    min_height_m: float = 0.02
    band_bin_m: float = 0.01
    min_bin_share: float = 0.2
    min_azimuth_span_deg: float = 100.0
    max_azimuth_gap_deg: float = 40.0
    wall_reach_m: float = 0.02
    min_wall_share: float = 0.7
    # the wall share leaves out the wall voxels outside the circle whose normals face the axis: no face
    # continuing past the circle's tangent turns back towards it, so such a face is a neighbour's side set
    # against the cylinder (inside the circle everything still counts); False counts them too
    skip_facing_walls: bool = True
    min_ridge_share: float = 0.4
    # the wall bends by its circle's curvature: at least min_bend_share of the inliers have a larger principal
    # curvature of min_bend_ratio / r or more (the flat faces at a box's vertical edge, near the tangent points of
    # a small circle set into the corner, do not bend at all); min_bend_share = 0 turns the test off
    min_bend_ratio: float = 0.5
    min_bend_share: float = 0.7
    piece_margin_m: float = 0.004
    top_margin_m: float = 0.012
    adjacency_m: float = 0.008
    handle_reach_m: float = 0.035
    # a handle is held up by the wall: its lowest point lies more than this over the segment's lowest point (the
    # table); a piece reaching down to the table stands beside the cylinder (another object), never a handle;
    # 0 turns the test off
    handle_lift_m: float = 0.01
    min_rest_points: int = 40
    max_cylinders: int = 3

    def __post_init__(self) -> None:
        if not 0 < self.min_radius_m <= self.max_radius_m:
            raise InputError(
                f"CylinderSplit: need 0 < min_radius_m <= max_radius_m, got {self.min_radius_m}, {self.max_radius_m}"
            )
        if min(self.radius_step_m, self.vote_cell_m, self.distance_tolerance_m, self.adjacency_m) <= 0:
            raise InputError(
                "CylinderSplit: radius_step_m, vote_cell_m, distance_tolerance_m and adjacency_m must be > 0; got "
                f"{self.radius_step_m}, {self.vote_cell_m}, {self.distance_tolerance_m}, {self.adjacency_m}"
            )
        if not 0 < self.max_wall_tilt_deg < 90 or not 0 < self.normal_tolerance_deg < 90:
            raise InputError(
                "CylinderSplit: max_wall_tilt_deg and normal_tolerance_deg must lie in (0, 90); got "
                f"{self.max_wall_tilt_deg}, {self.normal_tolerance_deg}"
            )
        if self.normal_patch_m < 0 or self.min_bend_ratio < 0 or not 0.0 <= self.min_bend_share <= 1.0:
            raise InputError(
                "CylinderSplit: normal_patch_m and min_bend_ratio must be >= 0 and min_bend_share a share in [0, 1]; "
                f"got {self.normal_patch_m}, {self.min_bend_ratio}, {self.min_bend_share}"
            )
        if self.candidates < 1 or self.max_cylinders < 1:
            raise InputError(
                f"CylinderSplit: candidates and max_cylinders must be >= 1; got {self.candidates}, {self.max_cylinders}"
            )


@dataclass(frozen=True)
class Cylinder:
    """A fitted upright cylinder: axis (x, y; robot frame, m), radius, wall bottom and top (z, m), inliers."""

    axis_xy: np.ndarray
    radius_m: float
    bottom_m: float
    top_m: float
    inliers: np.ndarray


def fit_circle(xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Algebraic least-squares circle through ``xy`` (N >= 3, 2): :func:`.shape_fit.fit_round`."""
    p = np.asarray(xy, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 2:
        raise InputError(f"fit_circle needs an (N >= 3, 2) array of points, got shape {p.shape}")
    return fit_round(p, "fit_circle")


def _inliers(xy: np.ndarray, h: np.ndarray, centre: np.ndarray, radius: float, cfg: CylinderSplit) -> np.ndarray:
    tolerance = lean_tolerance_deg(radius, cfg.normal_tolerance_deg, cfg.normal_patch_m)
    return round_inliers(xy, h, centre, radius, cfg.distance_tolerance_m, tolerance)


def _curvature_shares(
    points: np.ndarray, normals: np.ndarray, inliers: np.ndarray, radius: float, cfg: CylinderSplit
) -> tuple[float, float]:
    """(ridge share, bend share) of the inliers: those whose smaller principal curvature is under 1/(4r) (they
    bend one way only), and those whose larger one reaches ``min_bend_ratio`` / r (they bend by the circle's
    own curvature)."""
    from .shape_index import principal_curvatures

    k1, k2 = principal_curvatures(points, normals, neighbours=30, query=inliers)
    return float(np.mean(np.abs(k2) < 0.25 / radius)), float(np.mean(k1 >= cfg.min_bend_ratio / radius))


def _band(z: np.ndarray, cfg: CylinderSplit) -> npt.NDArray[np.bool_]:
    """The inliers of the wall's one band (:func:`.shape_fit.dense_band` with ``band_bin_m`` and
    ``min_bin_share``): the strips where a box's faces touch the circle above or below a cylinder are sparse."""
    return dense_band(z, cfg.band_bin_m, cfg.min_bin_share)


def accept_wall(
    p: np.ndarray, n: np.ndarray, wall: np.ndarray, idx: np.ndarray, centre: np.ndarray, radius: float,
    cfg: CylinderSplit,
) -> bool:  # fmt: skip
    """Step 3: whether the banded inliers ``wall[idx]`` of the circle (``centre``, ``radius``) are a cylinder's
    wall (height, azimuth span and gap, wall share, ridge and bend shares; see the module docstring)."""
    z = p[wall[idx], 2]
    if spread(z) < cfg.min_height_m:
        return False
    az = np.sort(azimuths_deg((p[wall[idx], :2] - centre) / radius))
    a_lo, a_hi = np.percentile(az, [5.0, 95.0])
    inner = az[(az >= a_lo) & (az <= a_hi)]
    if a_hi - a_lo < cfg.min_azimuth_span_deg or (len(inner) > 1 and np.diff(inner).max() > cfg.max_azimuth_gap_deg):
        return False
    out = p[wall, :2] - centre
    dist = np.linalg.norm(out, axis=1)
    near = (dist <= radius + cfg.wall_reach_m) & (p[wall, 2] >= z.min()) & (p[wall, 2] <= z.max())
    if cfg.skip_facing_walls:  # a face outside the circle turned towards the axis is a neighbour's
        near &= (dist <= radius + cfg.distance_tolerance_m) | (np.einsum("ij,ij->i", n[wall, :2], out) > 0)
    if len(idx) < cfg.min_wall_share * int(near.sum()):
        return False
    ridge, bend = _curvature_shares(p, n, wall[idx], radius, cfg)
    return ridge >= cfg.min_ridge_share and bend >= cfg.min_bend_share


def best_cylinder(
    points: np.ndarray, normals: np.ndarray, cfg: CylinderSplit | None = None, accept: WallTest | None = None
) -> Cylinder | None:
    """The best-supported upright cylinder wall in a voxel cloud with outward normals, or None (steps 1-3);
    ``accept`` replaces step 3's test (default :func:`accept_wall`)."""
    cfg = cfg or CylinderSplit()
    test = accept or accept_wall
    p = np.asarray(points, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    horizontal = np.linalg.norm(n[:, :2], axis=1)
    wall = np.flatnonzero(horizontal >= np.cos(np.radians(cfg.max_wall_tilt_deg)))
    if len(wall) < cfg.min_wall_points or len(p) < cfg.min_wall_points + cfg.min_rest_points:
        return None
    xy = p[wall, :2]
    h = n[wall, :2] / horizontal[wall, None]
    radii = np.arange(cfg.min_radius_m, cfg.max_radius_m + 0.5 * cfg.radius_step_m, cfg.radius_step_m)
    votes = xy[None, :, :] - radii[:, None, None] * h[None, :, :]  # (R, N, 2) axes
    best: Cylinder | None = None
    for centre, radius in vote_peaks(votes, radii, cfg.vote_cell_m, cfg.candidates, cfg.min_wall_points // 3):
        idx = _inliers(xy, h, centre, radius, cfg)
        for _ in range(3):
            if len(idx) < cfg.min_wall_points:
                break
            centre, radius = fit_circle(xy[idx])
            idx = _inliers(xy, h, centre, radius, cfg)
        if len(idx) < cfg.min_wall_points or not cfg.min_radius_m <= radius <= cfg.max_radius_m:
            continue
        idx = idx[_band(p[wall[idx], 2], cfg)]
        if len(idx) < cfg.min_wall_points or not test(p, n, wall, idx, centre, radius, cfg):
            continue
        if best is None or len(idx) > len(best.inliers):
            z = p[wall[idx], 2]
            best = Cylinder(centre, radius, float(z.min()), float(z.max()), wall[idx])
    return best


def split_cylinders(
    points: np.ndarray, normals: np.ndarray, cfg: CylinderSplit | None = None, accept: WallTest | None = None
) -> np.ndarray:
    """Piece label per voxel: 0 for what the cylinders touched, 1, 2 ... for the cylinders cut out (step 4);
    all zeros when the segment holds no upright cylinder beside something else. ``accept`` replaces step 3's
    test (:mod:`.rims` cuts a cup out from under what rests on its rim with a test of its own)."""
    cfg = cfg or CylinderSplit()
    p, n = segment_arrays(points, normals, "split_cylinders")
    pieces = np.zeros(len(p), dtype=np.intp)
    base = float(p[:, 2].min()) if len(p) else 0.0  # the segment's lowest point: the table it stands on
    for label in range(1, cfg.max_cylinders + 1):
        rest = np.flatnonzero(pieces == 0)
        cyl = best_cylinder(p[rest], n[rest], cfg, accept)
        if cyl is None:
            break
        q = p[rest]
        inside = np.linalg.norm(q[:, :2] - cyl.axis_xy, axis=1) <= cyl.radius_m + cfg.piece_margin_m
        inside &= (q[:, 2] >= cyl.bottom_m - cfg.piece_margin_m) & (q[:, 2] <= cyl.top_m + cfg.top_margin_m)
        out = np.flatnonzero(~inside)
        if len(out):
            comp = connected_parts(q[out], cfg.adjacency_m)
            for c in np.unique(comp):
                member = out[comp == c]
                reach = np.linalg.norm(q[member, :2] - cyl.axis_xy, axis=1).max() - cyl.radius_m
                low, high = float(q[member, 2].min()), float(q[member, 2].max())
                within = cyl.bottom_m - cfg.piece_margin_m <= low and high <= cyl.top_m
                lifted = cfg.handle_lift_m <= 0 or low > base + cfg.handle_lift_m
                if len(member) < cfg.min_rest_points or (reach <= cfg.handle_reach_m and within and lifted):
                    inside[member] = True  # a sliver, or a handle: part of the cylinder
        if inside.all():
            break
        pieces[rest[inside]] = label
    return pieces
