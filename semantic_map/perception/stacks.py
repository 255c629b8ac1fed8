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

__all__ = ["StackSplit", "split_stack", "stack_levels"]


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
    rim_m: float = 0.02
    rim_adjacency_m: float = 0.008
    max_rim_contact_share: float = 0.1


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


def stack_levels(points: np.ndarray, normals: np.ndarray, config: StackSplit | None = None) -> np.ndarray:
    """Level per point (0: the support below the first cut of :func:`split_stack`, 1, 2 ... above), by height,
    except a support's rim: above each cut, a connected piece (points within ``rim_adjacency_m``) of the points
    outside the footprint of the top that was cut (its upward points in the band under the cut, hull grown by
    ``hull_margin_m``) that rises at most ``rim_m`` over the cut and touches the part over the footprint with at
    most ``max_rim_contact_share`` of its points stays with the support — a plate's rim around what lies on it;
    the overhang of an object on its support touches the rest of that object all along and stays with it."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    cfg = config or StackSplit()
    cuts = split_stack(points, normals, cfg)
    level = np.searchsorted(np.asarray(cuts), points[:, 2])
    up = normals[:, 2] >= np.cos(cfg.max_tilt_rad)
    for k, cut in enumerate(cuts, start=1):
        h = cut - cfg.clearance_m
        top = up & (level == k - 1) & (points[:, 2] >= h - cfg.band_m - 1e-9) & (points[:, 2] <= h + 1e-9)
        upper = np.flatnonzero(level == k)
        if top.sum() < 3 or not len(upper):
            continue
        inside = _inside_hull(points[upper, :2], points[top, :2], cfg.hull_margin_m)
        out, over = upper[~inside], upper[inside]
        if not len(out) or not len(over):
            continue
        pairs = cKDTree(points[out]).query_pairs(cfg.rim_adjacency_m, output_type="ndarray")
        graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(out), len(out)))
        comp = connected_components(graph, directed=False)[1]
        d, _ = cKDTree(points[over]).query(points[out], k=1)
        touching = d <= cfg.rim_adjacency_m
        for c in np.unique(comp):
            member = comp == c
            low = points[out[member], 2].max() <= cut + cfg.rim_m
            if low and touching[member].mean() <= cfg.max_rim_contact_share:
                level[out[member]] = k - 1
    return level
