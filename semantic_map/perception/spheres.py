"""Cutting a ball out of a segment: a ball in a cup, on a plate, or set against another object.

A ball touches what it rests on or against over a small patch, often hidden from the camera, so the
surface the camera sees has no concave crease for :mod:`.convexity` to cut along, and DBSCAN joins the ball
to its neighbour. What tells it apart is its shape: the visible part of a ball is a cap of one sphere,
whose normals all point away from one centre. The split (a Hough transform on the normals, refined by a
least-squares sphere fit — the sphere model of RANSAC shape detection, without its random draws):

1. **Vote.** Every voxel x with outward unit normal n votes, for each radius r of a grid from
   ``min_radius_m`` to ``max_radius_m`` (step ``radius_step_m``), for the centre x − r n, binned in cells of
   ``vote_cell_m``. A ball's cap puts most of its votes in one cell at its radius; a plane or a cylinder
   spreads them along a line or a surface.
2. **Fit.** The ``candidates`` best-voted (radius, cell) pairs are refined: the inliers are the voxels
   within ``distance_tolerance_m`` of the sphere whose normals lie within ``normal_tolerance_deg`` of the
   sphere's; the sphere is refitted to them (algebraic least squares) three times.
3. **Accept.** A sphere is a ball when, together:

   - it has at least ``min_ball_points`` inliers, filling at least ``min_coverage`` of a hemisphere's
     voxels (2 pi r² over the cloud's spacing squared; a ball in a cup shows only its top);
   - the inliers' directions from the centre span at least ``min_elevation_span_deg`` in elevation and
     ``min_azimuth_span_deg`` in azimuth (5th to 95th percentile): a cap, not a band;
   - at least ``min_inlier_share`` of the voxels inside the sphere lie on it (a sphere inscribed in the
     end of a tool's handle holds the handle's inside);
   - at least ``min_curved_share`` of the inliers bend both ways as a ball of that radius does (the smaller
     principal curvature of a local quadric fit at least 1/(2r)): the normal estimate rounds the edges of a
     cylinder's or a box's top into something sphere-like, but their faces stay flat or bend one way;
   - no vertical wall of its radius continues it downwards (``wall_points`` voxels off the sphere, below its
     centre, at its horizontal radius, with outward normals, around ``wall_azimuth_span_deg``): the top of
     a cylinder.
4. **Cut.** The ball is every voxel within ``piece_margin_m`` of the sphere or inside it; the rest is what
   it touched. The cut is made only when at least ``min_rest_points`` voxels lie more than
   ``rest_clearance_m`` off the sphere (a segment that *is* one ball, with a few stray voxels around its
   foot, stays whole); up to ``max_balls`` balls are cut out of one segment, best first.

The parameters were set on the depth frames of development seeds 101-110 (robot regime, 50 scenes): a
segment holding a ball and another object 22 -> 17, no object split.

Pure numpy/scipy; deterministic (no random draws; vote ties go to the lower radius, then the lower cell).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .shape_fit import azimuths_deg, fit_round, round_inliers, spread, vote_peaks

__all__ = ["Sphere", "SphereSplit", "fit_sphere", "split_spheres"]


@dataclass(frozen=True)
class SphereSplit:
    """Parameters of :func:`split_spheres` (metres, degrees; point counts are voxels of the segment's cloud)."""

    min_radius_m: float = 0.01
    max_radius_m: float = 0.07
    radius_step_m: float = 0.002
    vote_cell_m: float = 0.006
    candidates: int = 6
    distance_tolerance_m: float = 0.003
    normal_tolerance_deg: float = 25.0
    min_ball_points: int = 30
    min_coverage: float = 0.25
    min_inlier_share: float = 0.7
    min_curved_share: float = 0.3
    wall_points: int = 8
    wall_azimuth_span_deg: float = 60.0
    min_elevation_span_deg: float = 45.0
    min_azimuth_span_deg: float = 60.0
    min_rest_points: int = 40
    rest_clearance_m: float = 0.01
    piece_margin_m: float = 0.004
    max_balls: int = 3

    def __post_init__(self) -> None:
        if not 0 < self.min_radius_m <= self.max_radius_m:
            raise InputError(
                f"SphereSplit: need 0 < min_radius_m <= max_radius_m, got {self.min_radius_m}, {self.max_radius_m}"
            )
        if self.radius_step_m <= 0 or self.vote_cell_m <= 0 or self.distance_tolerance_m <= 0:
            raise InputError(
                f"SphereSplit: radius_step_m, vote_cell_m and distance_tolerance_m must be > 0; got "
                f"{self.radius_step_m}, {self.vote_cell_m}, {self.distance_tolerance_m}"
            )
        if not 0 < self.normal_tolerance_deg < 90:
            raise InputError(f"SphereSplit: normal_tolerance_deg must lie in (0, 90), got {self.normal_tolerance_deg}")
        if self.candidates < 1 or self.max_balls < 1:
            raise InputError(
                f"SphereSplit: candidates and max_balls must be >= 1; got {self.candidates}, {self.max_balls}"
            )


@dataclass(frozen=True)
class Sphere:
    """A fitted sphere: centre (robot frame, m), radius (m) and the inlier voxels' indices."""

    centre_xyz: np.ndarray
    radius_m: float
    inliers: np.ndarray


def fit_sphere(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Algebraic least-squares sphere through ``points`` (N >= 4, 3): :func:`.shape_fit.fit_round`."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise InputError(f"fit_sphere needs an (N >= 4, 3) array of points, got shape {p.shape}")
    return fit_round(p, "fit_sphere")


def _inliers(
    points: np.ndarray, normals: np.ndarray, centre: np.ndarray, radius: float, cfg: SphereSplit
) -> np.ndarray:
    return round_inliers(points, normals, centre, radius, cfg.distance_tolerance_m, cfg.normal_tolerance_deg)


def _refine(
    points: np.ndarray, normals: np.ndarray, centre: np.ndarray, radius: float, cfg: SphereSplit
) -> Sphere | None:
    idx = _inliers(points, normals, centre, radius, cfg)
    for _ in range(3):
        if len(idx) < max(4, cfg.min_ball_points):
            return None
        c, r = fit_sphere(points[idx])
        if not cfg.min_radius_m <= r <= cfg.max_radius_m:
            return None
        centre, radius = c, r
        idx = _inliers(points, normals, centre, radius, cfg)
    if len(idx) < cfg.min_ball_points:
        return None
    return Sphere(centre, radius, idx)


def _is_cap(points: np.ndarray, sphere: Sphere, cfg: SphereSplit) -> bool:
    """The inliers' directions from the centre span a cap (elevation and azimuth), not a band."""
    u = (points[sphere.inliers] - sphere.centre_xyz) / sphere.radius_m
    elevation = np.degrees(np.arcsin(np.clip(u[:, 2], -1.0, 1.0)))
    if spread(elevation) < cfg.min_elevation_span_deg:
        return False
    # azimuth around the vertical through the centre, from the points off the pole (|u_z| < 0.9)
    side = np.abs(u[:, 2]) < 0.9
    if side.sum() < 4:
        return False
    return bool(spread(azimuths_deg(u[side])) >= cfg.min_azimuth_span_deg)


def _covers(sphere: Sphere, voxel_m: float, cfg: SphereSplit) -> bool:
    """The inliers fill at least ``min_coverage`` of a hemisphere's voxels (2 pi r² / voxel²): a rounded edge
    of a box or a tool gives a few inliers on a large sphere."""
    return len(sphere.inliers) >= cfg.min_coverage * 2.0 * np.pi * sphere.radius_m**2 / voxel_m**2


def _on_a_wall(points: np.ndarray, normals: np.ndarray, sphere: Sphere, cfg: SphereSplit) -> bool:
    """The cap tops a vertical wall of its own radius: points below the centre, at the sphere's horizontal
    radius (−2 to +1 tolerance), with outward horizontal normals, around at least ``wall_azimuth_span_deg`` —
    the top of a cylinder, whose edge the normal estimate rounds. A cup's inner wall around a ball faces
    inwards; a neighbour beside a ball touches it at one azimuth."""
    d = points - sphere.centre_xyz
    rxy = np.hypot(d[:, 0], d[:, 1])
    tol = cfg.distance_tolerance_m
    band = np.linalg.norm(d, axis=1) > sphere.radius_m + tol  # not the ball's own surface
    band &= (rxy >= sphere.radius_m - 2 * tol) & (rxy <= sphere.radius_m + tol)
    band &= (d[:, 2] < 0.0) & (d[:, 2] > -3.0 * sphere.radius_m)
    radial = d[:, :2] / np.maximum(rxy, 1e-12)[:, None]
    band &= np.einsum("ij,ij->i", normals[:, :2], radial) >= np.cos(np.radians(30.0))
    if band.sum() < cfg.wall_points:
        return False
    return bool(spread(azimuths_deg(radial[band])) >= cfg.wall_azimuth_span_deg)


def curved_share(points: np.ndarray, normals: np.ndarray, sphere: Sphere, neighbours: int = 30) -> float:
    """Share of the inliers curved both ways as a ball of that radius is: the smaller principal curvature of
    a local quadric fit (:func:`.shape_index.principal_curvatures`) at least half of 1/r. A cylinder's wall
    bends one way only, a box's top or a cylinder's top not at all, whatever the normals' smoothing makes
    of their edges."""
    from .shape_index import principal_curvatures

    _, k2 = principal_curvatures(points, normals, neighbours=neighbours, query=sphere.inliers)
    return float(np.mean(k2 >= 0.5 / sphere.radius_m))


def _spacing_m(points: np.ndarray) -> float:
    """The cloud's voxel spacing: the median distance to the nearest other point."""
    from scipy.spatial import cKDTree

    d, _ = cKDTree(points).query(points, k=2)
    return float(np.median(d[:, 1]))


def best_sphere(points: np.ndarray, normals: np.ndarray, cfg: SphereSplit | None = None) -> Sphere | None:
    """The best-supported ball cap in a voxel cloud with outward normals, or None (steps 1-3 of the module)."""
    cfg = cfg or SphereSplit()
    p = np.asarray(points, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    if len(p) < cfg.min_ball_points + cfg.min_rest_points:
        return None
    radii = np.arange(cfg.min_radius_m, cfg.max_radius_m + 0.5 * cfg.radius_step_m, cfg.radius_step_m)
    votes = p[None, :, :] - radii[:, None, None] * n[None, :, :]  # (R, N, 3) centres
    best: Sphere | None = None
    voxel_m = _spacing_m(p)
    for centre, radius in vote_peaks(votes, radii, cfg.vote_cell_m, cfg.candidates, cfg.min_ball_points // 3):
        sphere = _refine(p, n, centre, radius, cfg)
        if sphere is None or not _is_cap(p, sphere, cfg) or not _covers(sphere, voxel_m, cfg):
            continue
        inside = np.linalg.norm(p - sphere.centre_xyz, axis=1) <= sphere.radius_m + cfg.distance_tolerance_m
        if len(sphere.inliers) < cfg.min_inlier_share * int(inside.sum()) or _on_a_wall(p, n, sphere, cfg):
            continue  # points inside the sphere that are not on it: the sphere is inscribed in something
        if cfg.min_curved_share > 0 and curved_share(p, n, sphere) < cfg.min_curved_share:
            continue
        if best is None or len(sphere.inliers) > len(best.inliers):
            best = sphere
    return best


def split_spheres(points: np.ndarray, normals: np.ndarray, cfg: SphereSplit | None = None) -> np.ndarray:
    """Piece label per voxel: 0 for what the balls touched, 1, 2 ... for the balls cut out (step 4 of the
    module); all zeros when the segment holds no ball beside something else."""
    cfg = cfg or SphereSplit()
    p = np.asarray(points, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or n.shape != p.shape:
        raise InputError(f"split_spheres needs (N, 3) points and normals, got {p.shape} and {n.shape}")
    pieces = np.zeros(len(p), dtype=np.intp)
    for ball in range(1, cfg.max_balls + 1):
        rest = np.flatnonzero(pieces == 0)
        sphere = best_sphere(p[rest], n[rest], cfg)
        if sphere is None:
            break
        dist = np.linalg.norm(p[rest] - sphere.centre_xyz, axis=1)
        inside = dist <= sphere.radius_m + cfg.piece_margin_m
        clear = int((dist > sphere.radius_m + cfg.rest_clearance_m).sum())
        if clear < cfg.min_rest_points:
            break  # the segment (or what is left of it) is the ball itself
        pieces[rest[inside]] = ball
    return pieces
