"""Splitting a stack out of one DBSCAN segment: an object resting on another's flat top.

DBSCAN joins what touches, so an object standing on a box is one segment with the box. The split looks for
a support's top among the segment's upward-facing points (normal within ``max_tilt_rad`` of +z): a height
band ``band_m`` thick holding at least ``min_top_points`` of them is a candidate top at height h. The points
higher than ``h + clearance_m`` are the object on it when

- there are at least ``min_part_points`` of them and of the rest, and
- at least ``min_inside_share`` of them stand (in x, y) over the candidate top's footprint, the convex hull of
  its points grown by ``hull_margin_m``: a stacked object sits on its support's top, whereas the walls of a
  cup or the rim of a plate rise *around* their flat bottom and the head of a tool lies beside its handle;
- so does each *part* of them (points closer than ``part_gap_m`` joined) of ``min_part_points`` or more: a
  part beside the top is not on it but is the support's own rim or wall (a dish with a cup on its floor,
  the dish partly hidden so that its rim is an arc outside the floor's hull) or a neighbour; a cut by height
  would tear it off its object, so there is no stack at this top;
- at most ``max_walled_share`` of the points standing over the top lie (in x, y, within ``hull_margin_m``)
  over walls going on down below it (points lower than ``h - band_m`` that do not face up): an object resting
  on a top ends there, whereas a post seen between two lower tops, or a cup standing on a dish's floor with
  the dish's rim taken for the top, goes on down through it.

When no top splits, a *ledge* may: a support whose top is mostly hidden under what stands on it shows that top
only as strips beside it, a few mm wide, whose normals (estimated over neighbourhoods reaching the walls
around them) lean off the vertical. A band of ``min_top_points`` points with normals within ``ledge_tilt_rad``
of +z is a ledge at height h when

- it stands at least ``ledge_min_height_m`` over the segment's lowest point (a support of some height);
- at least ``ledge_min_exposed_share`` of its points lie outside the (x, y) hull of the points above it: a
  ledge lies beside what stands on it, whereas a cup's or a dish's floor lies within the walls around it;
- the upper part's foot (its points up to ``ledge_wall_rise_m`` over ``h + clearance_m``) is mostly walls
  (``ledge_min_wall_share`` with normals tilted ``ledge_wall_tilt_rad`` or more): an object standing on a ledge
  rises steeply from it, whereas a ball's or a lying cylinder's surface flattens going up through the band;
- at most ``ledge_max_through_share`` of those foot walls lie (x, y, within ``ledge_through_m``) over walls
  below the ledge: the walls of an object resting on the ledge begin there, whereas the head of a tool beside
  its flat handle stands on the table, its walls running on down past the handle's top;

and the points above it rest on it by the rules above, with the support's outline (its points down to
``ledge_depth_m`` below the ledge) as the footprint instead of the ledge's own points.

The lowest such top (else ledge) splits; the upper part is split again (a stack of three). Pure numpy/scipy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .hulls import inside_hull_xy
from .shape_fit import connected_parts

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
    part_gap_m: float = 0.012  # points closer than this are one part (the DBSCAN neighbour distance)
    max_walled_share: float = 0.5  # an upper part mostly over walls that go on down below the top is not on it
    # the ledge: a support's top seen only as a strip beside (or under the overhang of) what stands on it
    ledge_tilt_rad: float | None = 0.96  # a ledge point's normal within this (55 deg) of +z; None: no ledges
    ledge_depth_m: float = 0.02  # the support's outline: its points down to this far below the ledge
    ledge_min_exposed_share: float = 0.4  # of the ledge's points outside the upper part's hull (x, y): beside it
    ledge_min_height_m: float = 0.015  # the ledge stands at least this far above the segment's lowest point
    ledge_wall_tilt_rad: float = 1.22  # a wall's normal tilts at least this far from +z (70 degrees)
    ledge_wall_rise_m: float = 0.01  # the upper part's foot: its points up to this far over its lowest
    ledge_min_wall_share: float = 0.8  # of the foot's points on walls: it rises steeply from the ledge
    ledge_max_through_share: float = 0.5  # of the foot's walls over lower walls (within ledge_through_m) at most
    ledge_through_m: float = 0.003  # a foot wall this close (x, y) to a wall below the ledge runs on through it


def _rests_on(
    points: np.ndarray, up: np.ndarray, top: np.ndarray, above: np.ndarray, h: float, cfg: StackSplit
) -> bool:
    """Whether the points ``above`` the candidate top (masks over ``points``; ``top`` is its footprint) are
    objects resting on it."""
    upper, top_xy = points[above], points[top, :2]
    part = connected_parts(upper, cfg.part_gap_m)
    inside = inside_hull_xy(upper[:, :2], top_xy, cfg.hull_margin_m)
    if inside.mean() < cfg.min_inside_share:
        return False
    for k in range(int(part.max()) + 1):
        mine = part == k
        # a sizeable part beside the top is the support's own rim or wall (or a neighbour): a cut tears it
        if mine.sum() >= cfg.min_part_points and inside[mine].mean() < cfg.min_inside_share:
            return False
    # an object resting on a top ends there; one whose walls go on down below it (a post between two tops, a cup
    # on a dish's floor seen past the dish's rim) stands beside or in the "top", not on it
    wall = (points[:, 2] < h - cfg.band_m) & ~up
    if not wall.any() or not inside.any():
        return True
    gap, _ = cKDTree(points[wall, :2]).query(upper[inside, :2], k=1)
    return bool(np.mean(gap <= cfg.hull_margin_m) <= cfg.max_walled_share)


def _is_ledge(
    points: np.ndarray, normals: np.ndarray, top: np.ndarray, above: np.ndarray, h: float, cfg: StackSplit
) -> bool:
    """Whether the band ``top`` at height ``h`` is a support's ledge with a standing object's walls on it."""
    if h - points[:, 2].min() < cfg.ledge_min_height_m:
        return False
    # a ledge lies beside what stands on it, a hollow's floor within its walls
    beside = ~inside_hull_xy(points[top, :2], points[above, :2], 0.0)
    if beside.mean() < cfg.ledge_min_exposed_share:
        return False
    # the object on it rises steeply from it (a crease), a dome or a lying cylinder flattens going up
    foot = above & (points[:, 2] <= h + cfg.clearance_m + cfg.ledge_wall_rise_m)
    walls = normals[foot, 2] <= np.cos(cfg.ledge_wall_tilt_rad)
    if not foot.any() or walls.mean() < cfg.ledge_min_wall_share:
        return False
    # ... and its walls end there: walls running on down through the ledge are an object standing beside the
    # support on the table (the head of a tool beside its handle)
    below = (points[:, 2] < h - cfg.band_m) & (normals[:, 2] <= np.cos(cfg.ledge_wall_tilt_rad))
    if not below.any() or not walls.any():
        return True
    gap, _ = cKDTree(points[below, :2]).query(points[foot][walls, :2], k=1)
    return bool(np.mean(gap <= cfg.ledge_through_m) <= cfg.ledge_max_through_share)


def _split_height(points: np.ndarray, normals: np.ndarray, cfg: StackSplit, ledge: bool = False) -> float | None:
    tilt = cfg.ledge_tilt_rad if ledge and cfg.ledge_tilt_rad is not None else cfg.max_tilt_rad
    up = normals[:, 2] >= np.cos(tilt)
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
        if ledge:
            if not _is_ledge(points, normals, top, above, h, cfg):
                continue
            top = (points[:, 2] <= h) & (points[:, 2] > h - cfg.ledge_depth_m)  # the footprint: the support's outline
        if _rests_on(points, up, top, above, h, cfg):
            return h + cfg.clearance_m
    return None


def _cut_height(points: np.ndarray, normals: np.ndarray, cfg: StackSplit) -> float | None:
    h = _split_height(points, normals, cfg)
    if h is None and cfg.ledge_tilt_rad is not None:
        h = _split_height(points, normals, cfg, ledge=True)
    return h


def split_stack(points: np.ndarray, normals: np.ndarray, config: StackSplit | None = None) -> list[float]:
    """The heights (m, robot frame z) at which a segment splits into stacked objects, lowest first; empty when
    it is one object. ``points`` and ``normals`` (N, 3) are the segment's (normals oriented to the camera)."""
    cfg = config or StackSplit()
    cuts: list[float] = []
    keep = np.ones(len(points), dtype=bool)
    for _ in range(3):
        h = _cut_height(points[keep], normals[keep], cfg)
        if h is None:
            break
        cuts.append(h)
        keep &= points[:, 2] > h
    return cuts
