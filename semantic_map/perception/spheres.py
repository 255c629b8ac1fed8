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
2. **Fit.** The ``candidates`` best-voted (radius, cell) pairs are refined, and then up to ``places`` more,
   each the best bin whose centre lies outside every sphere taken (and ``place_separation_m`` off its
   centre): a cup's or a box's many bins fill the first candidates, and a small ball beside it gets its own.
   The inliers are the voxels within ``distance_tolerance_m`` of the sphere whose normals lie within
   ``normal_tolerance_deg`` of the sphere's, or within half the arc a normal patch of ``normal_patch_m``
   spans on it where that is more (on a small ball the patch turns through a wide arc, and a normal near the
   ball's silhouette or contact, whose patch runs off the ball on one side, leans by that much; without the
   allowance the inliers shrink to the cap's middle and the refit radius with them); the sphere is refitted
   to them (algebraic least squares) three times.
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
   - no tube of its radius continues it (``wall_points`` voxels off the sphere, at its radius from an axis
     through the centre, with normals pointing away from the axis, around ``wall_azimuth_span_deg`` of it):
     straight down (3 radii) that is the top of a cylinder; across, every ``rod_axis_step_deg`` of azimuth
     within ``rod_max_tilt_deg`` of the horizontal (``rod_reach`` radii, filling ``rod_min_fill`` of the side
     it spans), the rounded end of a tool's handle or another rod lying on the table. A ball's own surface
     turns back in past its equator.
4. **Cut.** The ball is every voxel within ``piece_margin_m`` of the sphere or inside it; the rest is what
   it touched. The cut is made only when at least ``min_rest_points`` voxels lie more than
   ``rest_clearance_m`` off the sphere (a segment that *is* one ball, with a few stray voxels around its
   foot, stays whole); up to ``max_balls`` balls are cut out of one segment, best first.

The parameters were set on the depth frames of development seeds 101-110 (robot regime, 50 scenes): a
segment holding a ball and another object 22 -> 17, no object split; the lean allowance, the extra places
and the rod test on seeds 101-130 (130 frames): merged segments 23 -> 17, fragments 7 -> 7, no frame worse.
Balls of about 1 cm showing under ~40 voxels (their voxel cloud fits a radius under ``min_radius_m``) and a
ball sitting in a cup of its own radius (the cup's wall reads as the ball's cylinder) still stay merged.

Pure numpy/scipy; deterministic (no random draws; vote ties go to the lower radius, then the lower cell).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import InputError
from .shape_fit import (
    azimuths_deg,
    fit_round,
    lean_tolerance_deg,
    round_inliers,
    segment_arrays,
    spread,
    vote_peaks,
)

__all__ = ["Sphere", "SphereSplit", "fit_sphere", "split_spheres"]


@dataclass(frozen=True)
class SphereSplit:
    """Parameters of :func:`split_spheres` (metres, degrees; point counts are voxels of the segment's cloud)."""

    min_radius_m: float = 0.01
    max_radius_m: float = 0.07
    radius_step_m: float = 0.002
    vote_cell_m: float = 0.006
    candidates: int = 6
    # after the best candidates, up to `places` more bins, each the best whose centre lies outside every
    # candidate's sphere taken and at least place_separation_m from its centre: a large neighbour's many bins
    # fill the first ones, and a small ball beside it still gets tried (0: none)
    places: int = 3
    place_separation_m: float = 0.02
    distance_tolerance_m: float = 0.003
    normal_tolerance_deg: float = 25.0
    # the span of the patch a normal is estimated from (PerceptionConfig.normal_radius_m): on a small ball the
    # patch turns through a wide arc and a normal near the ball's silhouette or contact, whose patch runs off the
    # ball on one side, leans by up to half of it (see shape_fit.lean_tolerance_deg); 0: no allowance
    normal_patch_m: float = 0.015
    min_ball_points: int = 30
    min_coverage: float = 0.25
    min_inlier_share: float = 0.7
    min_curved_share: float = 0.3
    wall_points: int = 8
    wall_azimuth_span_deg: float = 60.0
    # a lying rod's axes tried by _on_a_tube besides straight down: every rod_axis_step_deg of azimuth, at
    # elevations within rod_max_tilt_deg of the horizontal (0: no rod test, only an upright cylinder's top);
    # the rod's side is looked for within rod_reach radii of the centre along the axis, and its points must fill
    # rod_min_fill of the side they span (a rod's side is one surface: ~0.4 on a tool's handle; a cup's rim or a
    # wall crossing the tube grazes it, ~0.1)
    rod_axis_step_deg: float = 15.0
    rod_max_tilt_deg: float = 15.0
    rod_reach: float = 2.0
    rod_min_fill: float = 0.25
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
        if self.normal_patch_m < 0 or self.rod_axis_step_deg < 0 or not 0 <= self.rod_max_tilt_deg < 90:
            raise InputError(
                "SphereSplit: need normal_patch_m >= 0, rod_axis_step_deg >= 0 and rod_max_tilt_deg in [0, 90); got "
                f"{self.normal_patch_m}, {self.rod_axis_step_deg}, {self.rod_max_tilt_deg}"
            )
        if self.rod_reach <= 0 or self.rod_min_fill < 0:
            raise InputError(
                f"SphereSplit: need rod_reach > 0 and rod_min_fill >= 0, got {self.rod_reach}, {self.rod_min_fill}"
            )
        if self.places < 0 or self.place_separation_m < 0:
            raise InputError(
                f"SphereSplit: places and place_separation_m must be >= 0; got {self.places}, {self.place_separation_m}"
            )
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
    tolerance = lean_tolerance_deg(radius, cfg.normal_tolerance_deg, cfg.normal_patch_m)
    return round_inliers(points, normals, centre, radius, cfg.distance_tolerance_m, tolerance)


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


@lru_cache(maxsize=8)
def _tube_axes(cfg: SphereSplit) -> tuple[tuple[np.ndarray, float], ...]:
    """(axis, reach in radii) for :func:`_on_a_tube`: straight down, 3 radii (an upright cylinder), then the
    axes of a rod lying on the table, every ``rod_axis_step_deg`` of azimuth at elevations up to
    ``rod_max_tilt_deg`` either way, ``rod_reach`` radii (none when ``rod_axis_step_deg`` is 0). Built once per
    parameter set (every candidate sphere of every segment reads the same axes)."""
    axes = [(np.array([0.0, 0.0, -1.0]), 3.0)]
    step = cfg.rod_axis_step_deg
    if step > 0:
        n_tilts = int(np.floor(cfg.rod_max_tilt_deg / step + 1e-9))
        for el in np.radians(step * np.arange(-n_tilts, n_tilts + 1)):
            for az in np.radians(np.arange(0.0, 360.0 - 0.5 * step, step)):
                axes.append((np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)]), cfg.rod_reach))
    return tuple(axes)


def _on_a_tube(points: np.ndarray, normals: np.ndarray, sphere: Sphere, voxel_m: float, cfg: SphereSplit) -> bool:
    """The cap ends a tube of its own radius: along an axis a from the centre (:func:`_tube_axes`), points off
    the sphere, up to the axis' reach along a, at the sphere's radius from the axis (−2 to +1 tolerance),
    with normals pointing away from the axis, around at least ``wall_azimuth_span_deg`` of it. Straight down
    that is the top of an upright cylinder, whose edge the normal estimate rounds (a cup's inner wall around
    a ball faces inwards, a neighbour beside a ball touches it at one azimuth). Across, it is the rounded end
    of a rod or handle lying on the table, whose side runs on from the cap as one surface: its points must
    also fill ``rod_min_fill`` of the side they span (their azimuth spread times the reach, in voxels), where
    a cup's rim or a wall crossing the tube only grazes it."""
    d = points - sphere.centre_xyz
    r, tol = sphere.radius_m, cfg.distance_tolerance_m
    off = np.linalg.norm(d, axis=1) > r + tol  # not the ball's own surface
    for k, (axis, reach) in enumerate(_tube_axes(cfg)):
        along = d @ axis
        across = d - along[:, None] * axis
        rho = np.linalg.norm(across, axis=1)
        band = off & (along > 0.0) & (along < reach * r) & (rho >= r - 2 * tol) & (rho <= r + tol)
        radial = across / np.maximum(rho, 1e-12)[:, None]
        band &= np.einsum("ij,ij->i", normals, radial) >= np.cos(np.radians(30.0))
        if band.sum() < cfg.wall_points:
            continue
        e1 = np.cross(axis, [0.0, 1.0, 0.0] if abs(axis[1]) < 0.9 else [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1)
        around = spread(azimuths_deg(radial[band] @ np.column_stack([e1, np.cross(axis, e1)])))
        if around < cfg.wall_azimuth_span_deg:
            continue
        if k == 0 or band.sum() >= cfg.rod_min_fill * np.radians(around) * r * reach * r / voxel_m**2:
            return True
    return False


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
    for centre, radius in vote_peaks(
        votes, radii, cfg.vote_cell_m, cfg.candidates, cfg.min_ball_points // 3, cfg.places, cfg.place_separation_m
    ):
        sphere = _refine(p, n, centre, radius, cfg)
        if sphere is None or not _is_cap(p, sphere, cfg) or not _covers(sphere, voxel_m, cfg):
            continue
        inside = np.linalg.norm(p - sphere.centre_xyz, axis=1) <= sphere.radius_m + cfg.distance_tolerance_m
        if len(sphere.inliers) < cfg.min_inlier_share * int(inside.sum()) or _on_a_tube(p, n, sphere, voxel_m, cfg):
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
    p, n = segment_arrays(points, normals, "split_spheres")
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
