"""Joining segments that are pieces of one object: seen on both sides of an occluder, or a piece behind its body.

Segmentation in 3D (DBSCAN, the stack and concave splits) cuts one object into pieces in two ways a robot
meets all the time:

1. **Occlusion.** A nearer object hides the middle of a farther one: the far object's two visible sides are
   separate clusters. In the image they are separated only by the occluder's pixels. Two segments A and B are
   joined when the straight image line between their closest pixels crosses (besides invalid-depth pixels)
   only the pixels of one other segment C, and

   - C is nearer than both ends of the line by at least ``occluder_margin_m`` (it hides what lies between),
   - the depths at the two ends differ by at most ``max_depth_step_m`` (one surface continues behind C),
   - A's and B's top heights and bottom heights differ by at most ``max_height_step_m`` each (one object's
     profile on both sides), and
   - their nearest points are at most ``max_gap_m`` apart (the hidden stretch is object-sized).

   Two objects beside each other with a gap between them stay apart: the table (or nothing) shows in the gap.
2. **A piece behind its body.** A cup's handle or inner wall, seen just past the cup's rim, is farther from the
   camera than the wall in front of it and its link to the body is hidden: a small separate segment. A segment
   of at most ``max_piece_px`` pixels joins a neighbour whose pixels touch its own (within ``adjacent_px``) when
   it lies behind the neighbour where they meet, its top is below the neighbour's top, and their nearest points
   are at most ``max_piece_gap_m`` apart. A ball in a cup sticks out over the rim and stays apart; an object
   beside another is set at least a DBSCAN radius away and stays apart unless it is small, behind, lower and
   touching.
3. **A handle beside its body.** A cup's handle is a finger-thick bar held out from the cup's wall by two
   stubs. Where the stubs are hidden (behind the wall) or too thin for the DBSCAN radius, and the view through
   the handle's loop shows the table between bar and wall, the bar is a segment of its own — too large for
   rule 2 when the cup is near, not touching the wall in the image when it is seen beside it. With
   ``join_handles``, a segment joins its nearest segment (3-D nearest points, at most ``max_piece_gap_m``
   apart) when

   - its horizontal footprint is a bar's: at most ``max_handle_width_m`` across its narrow principal axis and
     ``max_handle_length_m`` along its long one (a tool lying about is longer, a box's or a ball's visible top
     wider);
   - it floats: its lowest point lies more than ``handle_lift_m`` over the neighbour's lowest point (the table
     the neighbour stands on), and its top lies under the neighbour's top (it is held out from the
     neighbour's side, not set on it); an object on the table reaches down to it;
   - it is held out from the neighbour's side: its footprint's centre lies outside the neighbour's footprint
     (the convex hull of its points on the table; a ball lying in a cup, seen through the cup's mouth, is
     inside it);
   - it has fewer pixels than the neighbour.

   The nearest segment of a bar lying on a box is the box, whose top it is over: it stays apart.

Joins are transitive (union-find); a joined segment keeps the smallest label. Pure numpy/scipy;
deterministic (pairs in label order, no random draws).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..errors import InputError
from .hulls import inside_hull_xy

__all__ = ["AmodalJoin", "join_pieces"]


@dataclass(frozen=True)
class AmodalJoin:
    """Parameters of :func:`join_pieces` (metres; pixels of the depth image)."""

    occluder_margin_m: float = 0.015
    max_depth_step_m: float = 0.05
    max_height_step_m: float = 0.01
    max_gap_m: float = 0.08
    max_image_gap_px: int = 60
    max_piece_px: int = 250
    adjacent_px: float = 1.5
    max_piece_gap_m: float = 0.025
    # rule 3, a handle beside its body: a bar's footprint (a cup's handle is an 8 mm bar sticking out 2-3 cm;
    # its footprint seen through depth noise stays under 2 cm across) floating over the table next to a taller
    # neighbour joins it; False turns the rule off
    join_handles: bool = True
    max_handle_width_m: float = 0.02
    max_handle_length_m: float = 0.05
    handle_lift_m: float = 0.01

    def __post_init__(self) -> None:
        values = [self.occluder_margin_m, self.max_depth_step_m, self.max_height_step_m, self.max_gap_m]
        values += [self.max_piece_gap_m, self.max_handle_width_m, self.max_handle_length_m, self.handle_lift_m]
        if min(values) < 0 or self.adjacent_px < 1 or self.max_image_gap_px < 1:
            raise InputError(f"AmodalJoin: distances must be >= 0 and adjacent_px, max_image_gap_px >= 1; got {self}")


def _find(parent: dict[int, int], x: int) -> int:
    while parent[x] != x:
        parent[x] = parent[parent[x]]
        x = parent[x]
    return x


def join_pieces(
    parts: dict[int, np.ndarray],
    points: np.ndarray,
    pixels: np.ndarray,
    depth_m: np.ndarray,
    config: AmodalJoin | None = None,
) -> dict[int, np.ndarray]:
    """Segments after joining. ``parts`` maps a label to indices into ``points`` (N, 3: robot frame, z up)
    and ``pixels`` (N: flat indices into ``depth_m``, the (H, W) depth image the points came from)."""
    cfg = config or AmodalJoin()
    depth = np.asarray(depth_m)
    if depth.ndim != 2 or len(points) != len(pixels):
        raise InputError(
            f"depth must be (H, W) and points, pixels of one length; got {depth.shape}, "
            f"{len(points)} points, {len(pixels)} pixels"
        )
    width = depth.shape[1]
    flat_depth = depth.ravel()
    labels = sorted(k for k in parts if len(parts[k]))
    owner = np.full(depth.size, -1, dtype=np.int64)
    rc: dict[int, np.ndarray] = {}
    trees: dict[int, cKDTree] = {}
    for label in labels:
        px = pixels[parts[label]]
        owner[px] = label
        rc[label] = np.stack(np.divmod(px, width), axis=1).astype(np.float64)
    parent = {label: label for label in labels}
    lo = {k: rc[k].min(axis=0) for k in labels}
    hi = {k: rc[k].max(axis=0) for k in labels}
    top = {k: float(points[parts[k], 2].max()) for k in labels}
    bottom = {k: float(points[parts[k], 2].min()) for k in labels}

    def tree(k: int) -> cKDTree:
        if k not in trees:
            trees[k] = cKDTree(rc[k])
        return trees[k]

    def gap_m(a: int, b: int) -> float:
        d, _ = cKDTree(points[parts[b]]).query(points[parts[a]], k=1)
        return float(np.min(d))

    for i, a in enumerate(labels):
        for b in labels[i + 1 :]:
            if np.any(lo[a] - hi[b] > cfg.max_image_gap_px) or np.any(lo[b] - hi[a] > cfg.max_image_gap_px):
                continue
            small, big = (a, b) if len(rc[a]) <= len(rc[b]) else (b, a)
            dist, nearest = tree(big).query(rc[small], k=1)
            j = int(np.argmin(dist))
            if dist[j] > cfg.max_image_gap_px:
                continue
            p_small, p_big = rc[small][j], rc[big][int(nearest[j])]
            d_small = float(flat_depth[int(p_small[0]) * width + int(p_small[1])])
            d_big = float(flat_depth[int(p_big[0]) * width + int(p_big[1])])
            if dist[j] <= cfg.adjacent_px:
                joins = (
                    len(rc[small]) <= cfg.max_piece_px
                    and d_small > d_big
                    and top[small] < top[big]
                    and gap_m(small, big) <= cfg.max_piece_gap_m
                )
            else:
                n = int(np.ceil(dist[j])) + 1
                line = np.round(np.linspace(p_small, p_big, n)).astype(np.int64)[1:-1]
                flat = line[:, 0] * width + line[:, 1]
                on = owner[flat]
                valid = flat_depth[flat] > 0
                between = set(on[valid].tolist())
                joins = False
                if len(between) == 1 and -1 not in between and not between & {a, b}:
                    near = float(np.max(flat_depth[flat][valid & (on >= 0)]))
                    joins = (
                        near < min(d_small, d_big) - cfg.occluder_margin_m
                        and abs(d_small - d_big) <= cfg.max_depth_step_m
                        and abs(top[a] - top[b]) <= cfg.max_height_step_m
                        and abs(bottom[a] - bottom[b]) <= cfg.max_height_step_m
                        and gap_m(a, b) <= cfg.max_gap_m
                    )
            if joins:
                ra, rb = _find(parent, a), _find(parent, b)
                parent[max(ra, rb)] = min(ra, rb)
    if cfg.join_handles:
        for small, big in _handles(parts, points, labels, cfg):
            ra, rb = _find(parent, small), _find(parent, big)
            parent[max(ra, rb)] = min(ra, rb)
    groups: dict[int, list[int]] = {k: [k] for k in parts if not len(parts[k])}
    for label in labels:
        groups.setdefault(_find(parent, label), []).append(label)
    return {root: np.sort(np.concatenate([parts[k] for k in members])) for root, members in groups.items()}


def _bar_footprint(xy: np.ndarray, cfg: AmodalJoin) -> bool:
    """Whether horizontal points ``xy`` (N, 2) span at most ``max_handle_width_m`` across their narrow principal
    axis and ``max_handle_length_m`` along their long one."""
    if len(xy) < 3:
        return False
    centred = xy - xy.mean(axis=0)
    _, axes = np.linalg.eigh(np.cov(centred.T))  # columns: narrow axis, long axis
    extent = np.ptp(centred @ axes, axis=0)
    return bool(extent[0] <= cfg.max_handle_width_m and extent[1] <= cfg.max_handle_length_m)


def _handles(
    parts: dict[int, np.ndarray], points: np.ndarray, labels: list[int], cfg: AmodalJoin
) -> list[tuple[int, int]]:
    """Rule 3: (handle, body) pairs — a bar-shaped segment floating beside its nearest segment, under its top."""
    if len(labels) < 2:
        return []
    lo_xyz = {k: points[parts[k]].min(axis=0) for k in labels}
    hi_xyz = {k: points[parts[k]].max(axis=0) for k in labels}
    pairs = []
    for s in labels:
        piece = points[parts[s]]
        if not _bar_footprint(piece[:, :2], cfg):
            continue
        near: list[tuple[float, int]] = []
        for b in labels:  # bounding boxes first: only the segments within the gap are measured
            apart = np.maximum(lo_xyz[b] - hi_xyz[s], lo_xyz[s] - hi_xyz[b])
            if b == s or np.any(apart > cfg.max_piece_gap_m):
                continue
            near.append((float(cKDTree(points[parts[b]]).query(piece, k=1)[0].min()), b))
        if not near:
            continue
        gap, b = min(near)
        if (
            gap <= cfg.max_piece_gap_m
            and len(parts[s]) < len(parts[b])
            and lo_xyz[s][2] > lo_xyz[b][2] + cfg.handle_lift_m
            and hi_xyz[s][2] < hi_xyz[b][2]
            and not inside_hull_xy(piece[:, :2].mean(axis=0)[None, :], points[parts[b], :2], 0.0)[0]
        ):
            pairs.append((s, b))
    return pairs
