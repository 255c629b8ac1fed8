"""Splitting a stack out of one DBSCAN segment: an object resting on another's flat top.

DBSCAN joins what touches, so an object standing on a box is one segment with the box. The split looks for
a support's top among the segment's upward-facing points (normal within ``max_tilt_rad`` of +z): a height
band ``band_m`` thick holding at least ``min_top_points`` of them is a candidate top at height h. The points
higher than ``h + clearance_m`` are the object on it when

- there are at least ``min_part_points`` of them and of the rest, and
- at least ``min_inside_share`` of them stand (in x, y) over the candidate top's footprint, the convex hull of
  its points grown by ``hull_margin_m``: a stacked object sits on its support's top, whereas the walls of a
  cup or the rim of a plate rise *around* their flat bottom and the head of a tool lies beside its handle.

The lowest such top splits; the upper part is split again (a stack of three). Pure numpy/scipy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull, QhullError

__all__ = ["StackSplit", "split_stack"]


@dataclass(frozen=True)
class StackSplit:
    """Parameters of :func:`split_stack` (metres, radians)."""

    max_tilt_rad: float = 0.35
    band_m: float = 0.006
    min_top_points: int = 25
    clearance_m: float = 0.008
    min_part_points: int = 25
    min_inside_share: float = 0.6
    hull_margin_m: float = 0.005


def _inside_hull(xy: np.ndarray, hull_pts: np.ndarray, margin: float) -> np.ndarray:
    """Whether each point of ``xy`` lies within ``margin`` of the convex hull of ``hull_pts`` (2-D)."""
    try:
        hull = ConvexHull(hull_pts)
    except (QhullError, ValueError):
        return np.zeros(len(xy), dtype=bool)
    eq = hull.equations  # a x + b y + c <= 0 inside, (a, b) unit
    return np.asarray(np.all(xy @ eq[:, :2].T + eq[:, 2] <= margin, axis=1))


def _split_height(points: np.ndarray, normals: np.ndarray, cfg: StackSplit) -> float | None:
    up = normals[:, 2] >= np.cos(cfg.max_tilt_rad)
    if up.sum() < cfg.min_top_points:
        return None
    z_up = np.sort(points[up, 2])
    # candidate tops: every band start at an upward point's height, from the lowest
    lo = 0
    tried: list[float] = []
    for hi in range(len(z_up)):
        while z_up[hi] - z_up[lo] > cfg.band_m:
            lo += 1
        if hi - lo + 1 < cfg.min_top_points:
            continue
        h = float(z_up[hi])
        if tried and h - tried[-1] < cfg.band_m:
            continue
        tried.append(h)
        top = up & (np.abs(points[:, 2] - (h - cfg.band_m / 2)) <= cfg.band_m / 2 + 1e-9)
        above = points[:, 2] > h + cfg.clearance_m
        if above.sum() < cfg.min_part_points or (~above).sum() < cfg.min_part_points:
            continue
        inside = _inside_hull(points[above, :2], points[top, :2], cfg.hull_margin_m)
        if inside.mean() >= cfg.min_inside_share:
            return h + cfg.clearance_m
    return None


def split_stack(points: np.ndarray, normals: np.ndarray, config: StackSplit | None = None) -> list[float]:
    """The heights (m, robot frame z) at which a segment splits into stacked objects, lowest first; empty when
    it is one object. ``points`` and ``normals`` (N, 3) are the segment's (normals oriented to the camera)."""
    cfg = config or StackSplit()
    cuts: list[float] = []
    keep = np.ones(len(points), dtype=bool)
    for _ in range(3):
        h = _split_height(points[keep], normals[keep], cfg)
        if h is None:
            break
        cuts.append(h)
        keep &= points[:, 2] > h
    return cuts
