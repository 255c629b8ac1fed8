"""Splitting one DBSCAN segment at concave boundaries: objects that touch, a ball in a cup, stacks.

DBSCAN joins whatever touches. Where two objects meet, the surface seen by the camera folds *inwards*: the
normals on either side of the contact lean towards each other (a concave crease), whereas on one convex
object they lean apart. The split (after the locally convex connected patches of LCCP segmentation, here
on the voxel cloud instead of supervoxels) has two steps:

1. **Cut.** Voxel centres closer than ``adjacency_m`` are neighbours. An edge between points i and j with
   unit normals nᵢ, nⱼ is *concave* when ``(nᵢ − nⱼ) · (xᵢ − xⱼ) / |xᵢ − xⱼ| < −concave_tolerance``; both
   ends of a concave edge are crease points. The pieces are the connected components of the other points
   over the other edges; pieces of fewer than ``min_piece_points`` voxels are dropped, and every point goes
   to the piece of its nearest kept point.
2. **Merge.** The cut also breaks the objects that are concave by design: a plate's floor from its rim, a
   cup's floor and handle from its wall, a tool's handle from its head. Smallest first, a piece joins the
   neighbour it shares most edges with (at least ``min_shared_edges``) when

   - it has fewer than ``min_object_points`` voxels (a sliver); otherwise never when one of the two *stands in*
     the other: at least ``min_inside_share`` of its footprint (x, y) within the other's footprint hull grown
     by ``hull_margin_m`` and its top more than ``top_clearance_m`` over the other's. That is content and
     container (a ball in a cup, a cup on a dish's floor), and it holds whatever the crease between them looks
     like: where an object stands on a dish the contact often folds too little to count as concave, so this
     test comes before the noise-cut one. Else it joins when
   - fewer than ``max_concave_share`` of their shared edges are concave (a noise cut, not a crease) and they
     share at least ``min_seam_edges`` edges (a noise cut runs across one surface and leaves a seam; an object
     standing at a plate whose rim it hides touches the plate's floor at a few voxels) — unless
     the higher of the two *towers beside* the lower: neither's footprint mostly within the other's hull, the
     higher's top more than ``max_rise_over_low`` times the lower's height (over the segment's lowest point,
     the table) over the lower's top, and at least ``min_piece_points`` of its points outside the lower's hull
     and below ``foot_share`` of the lower's height (it stands on the table beside it). That is a box, a
     standing tool or a cup set against a low dish or tray, whose contact with the rim often hardly folds;
     the parts of one object that a noise cut separates come up to like heights (a box's faces, a dish's
     rim and floor), and a tool lying on a dish has no foot beside it. Or it joins when
   - its footprint is thin: its area (cells of ``footprint_cell_m``) over its length is below ``thin_m`` (a
     rim arc, a wall arc, a handle) — unless it is the higher of the two and towers beside the other (as
     above: a tool on its side, a post, set against a dish's rim arc), or
   - it lies in the neighbour: at least ``min_inside_share`` of its footprint within the neighbour's hull
     (grown as above) and its top no higher than ``top_clearance_m`` over the neighbour's (a floor inside its
     walls);

   until no piece joins. A segment whose pieces all merge stays as it was.

Pure numpy/scipy; deterministic (no random draws, ties broken by piece label).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ..errors import InputError
from .hulls import inside_hull_xy

__all__ = ["ConvexSplit", "split_concave"]


@dataclass(frozen=True)
class ConvexSplit:
    """Parameters of :func:`split_concave` (metres; point counts are voxels of the segment's cloud)."""

    adjacency_m: float = 0.012
    concave_tolerance: float = 0.3
    min_piece_points: int = 30
    min_shared_edges: int = 3
    max_concave_share: float = 0.3
    min_object_points: int = 60
    thin_m: float = 0.03
    footprint_cell_m: float = 0.005
    min_inside_share: float = 0.6
    hull_margin_m: float = 0.005
    top_clearance_m: float = 0.01
    # a piece beside another that rises over its top by more than this many times the other's height (over the
    # segment's base) stands *at* a low object (a dish, a tray), it is not part of it; 0 turns the rule off
    max_rise_over_low: float = 1.0
    # the higher piece's foot: its points below this share of the lower piece's height (over the base)
    foot_share: float = 0.5
    # a noise cut runs across one surface and leaves a seam: the rule needs at least this many shared edges (a
    # centimetre of seam); a neighbour touching at a few voxels is no noise cut; 0 turns the test off
    min_seam_edges: int = 20

    def __post_init__(self) -> None:
        if self.adjacency_m <= 0 or self.footprint_cell_m <= 0 or self.thin_m < 0 or self.hull_margin_m < 0:
            raise InputError(
                f"ConvexSplit: adjacency_m and footprint_cell_m must be > 0, thin_m and hull_margin_m >= 0; got "
                f"{self.adjacency_m}, {self.footprint_cell_m}, {self.thin_m}, {self.hull_margin_m}"
            )
        if self.min_seam_edges < 0:
            raise InputError(f"ConvexSplit: min_seam_edges must be >= 0; got {self.min_seam_edges}")
        if self.max_rise_over_low < 0 or not 0.0 <= self.foot_share <= 1.0:
            raise InputError(
                f"ConvexSplit: max_rise_over_low must be >= 0 and foot_share a share in [0, 1]; got "
                f"{self.max_rise_over_low}, {self.foot_share}"
            )
        if not 0.0 <= self.max_concave_share <= 1.0 or not 0.0 <= self.min_inside_share <= 1.0:
            raise InputError(
                f"ConvexSplit: max_concave_share and min_inside_share are shares in [0, 1]; got "
                f"{self.max_concave_share}, {self.min_inside_share}"
            )


def _mean_width_m(xy: np.ndarray, cell_m: float) -> float:
    """Mean width of a footprint: its area (occupied ``cell_m`` cells) over its length along its long axis."""
    if len(xy) < 3:
        return 0.0
    c = xy - xy.mean(axis=0)
    _, v = np.linalg.eigh(c.T @ c)
    along = c @ v[:, 1]
    length = float(np.percentile(along, 98) - np.percentile(along, 2)) + cell_m
    cells = len(np.unique(np.floor(xy / cell_m).astype(np.int64), axis=0))
    return cells * cell_m**2 / length


def _cut(points: np.ndarray, normals: np.ndarray, cfg: ConvexSplit) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(piece label per point, edges (E, 2), concave flag per edge)."""
    n_pts = len(points)
    edges = cKDTree(points).query_pairs(cfg.adjacency_m, output_type="ndarray")
    if len(edges) == 0:
        return np.zeros(n_pts, dtype=np.int64), edges.reshape(0, 2), np.zeros(0, dtype=bool)
    i, j = edges[:, 0], edges[:, 1]
    d = points[i] - points[j]
    d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-12)
    concave = np.einsum("ij,ij->i", normals[i] - normals[j], d) < -cfg.concave_tolerance
    crease = np.zeros(n_pts, dtype=bool)
    crease[i[concave]] = True
    crease[j[concave]] = True
    keep = ~concave & ~crease[i] & ~crease[j]
    graph = coo_matrix((np.ones(int(keep.sum())), (i[keep], j[keep])), shape=(n_pts, n_pts))
    n_comp, comp = connected_components(graph, directed=False)
    big = np.bincount(comp, minlength=n_comp) >= cfg.min_piece_points
    good = np.flatnonzero(big[comp] & ~crease)
    if len(np.unique(comp[good])) <= 1:
        return np.zeros(n_pts, dtype=np.int64), edges, concave
    _, nearest = cKDTree(points[good]).query(points, k=1)
    _, label = np.unique(comp[good[np.asarray(nearest)]], return_inverse=True)
    return label.astype(np.int64), edges, concave


def _stands_in(inner: np.ndarray, outer: np.ndarray, cfg: ConvexSplit) -> bool:
    """Whether ``inner`` stands within ``outer``'s footprint and rises over its top (a ball in a cup)."""
    if inner[:, 2].max() <= outer[:, 2].max() + cfg.top_clearance_m:
        return False
    return bool(inside_hull_xy(inner[:, :2], outer[:, :2], cfg.hull_margin_m).mean() >= cfg.min_inside_share)


def _towers_beside(u: np.ndarray, v: np.ndarray, base: float, cfg: ConvexSplit) -> bool:
    """Whether the higher of ``u`` and ``v`` stands beside the lower one on the segment's ``base`` and towers
    over it (step 2's *set against a low object* rule): neither's footprint mostly within the other's hull,
    the higher's top more than ``max_rise_over_low`` times the lower's height (over ``base``) over the lower's
    top, and at least ``min_piece_points`` of the higher's points outside the lower's hull and below
    ``foot_share`` of the lower's height — its foot, on the table beside the dish or tray."""
    if cfg.max_rise_over_low <= 0:  # the rule is off
        return False
    lo, hi = (u, v) if u[:, 2].max() <= v[:, 2].max() else (v, u)
    low_h = float(lo[:, 2].max()) - base
    if float(hi[:, 2].max()) - float(lo[:, 2].max()) <= max(cfg.top_clearance_m, cfg.max_rise_over_low * low_h):
        return False
    for a, b in ((u, v), (v, u)):
        if inside_hull_xy(a[:, :2], b[:, :2], cfg.hull_margin_m).mean() >= cfg.min_inside_share:
            return False
    foot = hi[hi[:, 2] < base + cfg.foot_share * low_h]
    if len(foot) < cfg.min_piece_points:
        return False
    return bool((~inside_hull_xy(foot[:, :2], lo[:, :2], cfg.hull_margin_m)).sum() >= cfg.min_piece_points)


def _joins(
    u: np.ndarray, v: np.ndarray, concave_share: float, cfg: ConvexSplit, base: float = -np.inf, shared: int = 1 << 30
) -> bool:
    """Whether piece ``u`` (points) joins its neighbour ``v``; ``base`` is the segment's lowest height, ``shared``
    the number of edges between them."""
    if len(u) < cfg.min_object_points:
        return True
    if _stands_in(u, v, cfg) or _stands_in(v, u, cfg):
        return False
    towers: bool | None = None  # _towers_beside(u, v), read once and only when a rule below needs it
    if concave_share < cfg.max_concave_share and shared >= cfg.min_seam_edges:
        towers = _towers_beside(u, v, base, cfg)
        if not towers:
            return True
    if _mean_width_m(u[:, :2], cfg.footprint_cell_m) < cfg.thin_m:
        if towers is None:
            towers = _towers_beside(u, v, base, cfg)
        if not (u[:, 2].max() > v[:, 2].max() and towers):
            return True  # thin, and not itself the piece towering beside a lower one
    if u[:, 2].max() > v[:, 2].max() + cfg.top_clearance_m:
        return False
    return bool(inside_hull_xy(u[:, :2], v[:, :2], cfg.hull_margin_m).mean() >= cfg.min_inside_share)


def _merge(
    points: np.ndarray, label: np.ndarray, edges: np.ndarray, concave: np.ndarray, cfg: ConvexSplit
) -> np.ndarray:
    label = label.copy()
    base = float(points[:, 2].min())
    while True:
        pieces = np.unique(label)
        if len(pieces) <= 1:
            return np.zeros(len(points), dtype=np.int64)
        a, b = label[edges[:, 0]], label[edges[:, 1]]
        cross = a != b
        shared: Counter[tuple[int, int]] = Counter()
        folded: Counter[tuple[int, int]] = Counter()
        for x, y, c in zip(a[cross].tolist(), b[cross].tolist(), concave[cross].tolist(), strict=True):
            key = (min(x, y), max(x, y))
            shared[key] += 1
            folded[key] += int(c)
        size = Counter(label.tolist())
        joined = False
        for u in sorted(pieces.tolist(), key=lambda q: (size[q], q)):
            nbrs = sorted(
                ((n, k[1] if k[0] == u else k[0]) for k, n in shared.items() if u in k and n >= cfg.min_shared_edges),
                key=lambda t: (-t[0], t[1]),
            )
            pu = points[label == u]
            for n, v in nbrs:
                if _joins(pu, points[label == v], folded[(min(u, v), max(u, v))] / n, cfg, base, n):
                    label[label == u] = v
                    joined = True
                    break
            if joined:
                break
        if not joined:
            _, out = np.unique(label, return_inverse=True)
            return out.astype(np.int64)


def split_concave(points: np.ndarray, normals: np.ndarray, config: ConvexSplit | None = None) -> np.ndarray:
    """A piece label (0, 1, ...) per point of one segment; all 0 when it is one object. ``points`` and
    ``normals`` (N, 3) are the segment's voxel cloud in the robot frame (z up) and its unit normals oriented
    towards the camera."""
    cfg = config or ConvexSplit()
    pts = np.asarray(points, dtype=np.float64)
    nrm = np.asarray(normals, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or nrm.shape != pts.shape:
        raise InputError(f"points and normals must both be (N, 3); got {pts.shape} and {nrm.shape}")
    if len(pts) < 2 * cfg.min_piece_points:
        return np.zeros(len(pts), dtype=np.int64)
    label, edges, concave = _cut(pts, nrm, cfg)
    if label.max() == 0:
        return label
    return _merge(pts, label, edges, concave, cfg)
