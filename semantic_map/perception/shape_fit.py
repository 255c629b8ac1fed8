"""What the two shape cuts share: votes for a centre, the least-squares fit, the inliers of a round surface.

:mod:`.spheres` works in 3-D (a ball's centre, voted at x − r n), :mod:`.cylinders` in 2-D (an upright
cylinder's axis, voted at x − r h from the wall's horizontal cross-section). Both read the best-voted
(radius, cell) bins of :func:`vote_peaks` as starting points, refine them with :func:`fit_round` on the
:func:`round_inliers`, and measure how far their inliers turn around the centre with :func:`azimuths_deg` and
:func:`spread`; what is left once a shape is cut out falls into :func:`connected_parts`; a wall's height band is
:func:`dense_band` (the cylinder and seam cuts). Pure numpy/scipy;
deterministic: bins with more votes first, ties to the lower radius, then the
lower cell.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..errors import InputError

__all__ = [
    "azimuths_deg",
    "connected_parts",
    "dense_band",
    "fit_round",
    "lean_tolerance_deg",
    "round_inliers",
    "segment_arrays",
    "spread",
    "vote_peaks",
    "wrap_deg",
]


def vote_peaks(
    votes: np.ndarray,
    radii: np.ndarray,
    cell_m: float,
    count: int,
    min_votes: int,
    places: int = 0,
    min_separation_m: float = 0.0,
) -> list[tuple[np.ndarray, float]]:
    """Up to ``count`` (centre, radius) starting points: the mean vote and the radius of each of the best-voted
    bins (cells of ``cell_m`` per radius), most votes first; bins with fewer than ``min_votes`` are left out.
    Then up to ``places`` more, the best bins whose mean vote lies outside every sphere (circle) taken, and at
    least ``min_separation_m`` from its centre: a large shape's many bins fill the first ``count``, these
    leave room for a smaller shape elsewhere. ``votes`` is (R, N, D): for each radius of ``radii`` (R,), the N
    voters' centres in D dimensions."""
    n_radii, n_voters, dim = votes.shape
    flat = votes.reshape(-1, dim)
    cells = np.floor(flat / cell_m).astype(np.int64)
    cells -= cells.min(axis=0)
    span = cells.max(axis=0) + 1
    keys = np.repeat(np.arange(n_radii, dtype=np.int64), n_voters)
    for d in range(dim):
        keys = keys * span[d] + cells[:, d]
    uniq, inverse, counts = np.unique(keys, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    per_radius = int(np.prod(span))
    order = np.lexsort((uniq, -counts))
    head = order[:count][counts[order[:count]] >= min_votes]  # counts fall along order: a prefix
    out = [(flat[inverse == k].mean(axis=0), float(radii[uniq[k] // per_radius])) for k in head]
    if places <= 0 or len(out) < count:
        return out
    means = np.column_stack([np.bincount(inverse, weights=flat[:, d]) for d in range(dim)]) / counts[:, None]
    for k in order[count:]:
        if counts[k] < min_votes or len(out) == count + places:
            break
        taken = np.array([c for c, _ in out])
        reach = np.maximum([r for _, r in out], min_separation_m)
        if np.all(np.linalg.norm(taken - means[k], axis=1) >= reach):
            out.append((flat[inverse == k].mean(axis=0), float(radii[uniq[k] // per_radius])))
    return out


def segment_arrays(points: np.ndarray, normals: np.ndarray, what: str) -> tuple[np.ndarray, np.ndarray]:
    """A segment's voxels and normals as float arrays, checked at the boundary of the cut ``what``: both (N, 3)."""
    p, n = np.asarray(points, dtype=np.float64), np.asarray(normals, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or n.shape != p.shape:
        raise InputError(
            f"{what} needs (N, 3) points and normals of one segment, got {p.shape} and {n.shape}; pass the "
            "segment's voxels and their normals"
        )
    return p, n


def connected_parts(points: np.ndarray, gap_m: float) -> np.ndarray:
    """Connected-part label per point (N, D): points closer than ``gap_m`` are joined (what is left of a
    segment once a shape is cut out of it falls into these)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pairs = cKDTree(points).query_pairs(gap_m, output_type="ndarray").reshape(-1, 2)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(points), len(points)))
    return np.asarray(connected_components(graph, directed=False)[1])


def dense_band(z: np.ndarray, bin_m: float, min_share: float) -> npt.NDArray[np.bool_]:
    """Which of the heights ``z`` lie in their densest band: the longest run of ``bin_m`` height bins each holding
    at least ``min_share`` of the fullest bin's points (a wall is dense from its foot to its top; the strips where
    a neighbour's faces touch it above or below are sparse). Ties go to the lower run."""
    bins = np.floor((z - z.min()) / bin_m).astype(np.int64)
    counts = np.bincount(bins)
    dense = counts >= min_share * counts.max()
    best, start, run = (0, 0), 0, 0
    for k, ok in enumerate(dense):
        run = run + 1 if ok else 0
        if run == 1:
            start = k
        if run > best[1] - best[0]:
            best = (start, k + 1)
    return np.asarray((bins >= best[0]) & (bins < best[1]))


def fit_round(points: np.ndarray, what: str = "fit_round") -> tuple[np.ndarray, float]:
    """Algebraic least-squares sphere (3-D points) or circle (2-D) through ``points`` (N > D): solves
    |x|² = 2 c·x + (r² − |c|²) for the centre c and the radius r."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] not in (2, 3) or len(p) <= p.shape[1]:
        dim = p.shape[1] if p.ndim == 2 else 3
        raise InputError(f"{what} needs an (N >= {dim + 1}, {dim}) array of points, got shape {p.shape}")
    a = np.column_stack([2.0 * p, np.ones(len(p))])
    sol, *_ = np.linalg.lstsq(a, np.einsum("ij,ij->i", p, p), rcond=None)
    centre = sol[:-1]
    return centre, float(np.sqrt(max(float(sol[-1] + centre @ centre), 0.0)))


def round_inliers(
    points: np.ndarray, normals: np.ndarray, centre: np.ndarray, radius: float, tolerance_m: float, max_angle_deg: float
) -> np.ndarray:
    """Indices of the points within ``tolerance_m`` of the sphere (circle) whose unit normals lie within
    ``max_angle_deg`` of the outward radial direction there."""
    d = points - centre
    dist = np.linalg.norm(d, axis=1)
    radial = d / np.maximum(dist, 1e-12)[:, None]
    cos_ok = np.einsum("ij,ij->i", radial, normals) >= np.cos(np.radians(max_angle_deg))
    return np.flatnonzero((np.abs(dist - radius) <= tolerance_m) & cos_ok)


def lean_tolerance_deg(radius_m: float, tolerance_deg: float, patch_m: float) -> float:
    """How far an inlier's normal may lean off the radial direction on a round surface of ``radius_m``: the larger
    of ``tolerance_deg`` and half the arc a normal patch of ``patch_m`` spans there (``patch / (2 r)``: on a small
    ball or a thin wall a normal near the silhouette or a contact, whose patch runs off the surface on one side,
    leans by that much); ``patch_m`` 0: ``tolerance_deg``."""
    return max(tolerance_deg, float(np.degrees(patch_m / (2.0 * radius_m))))


def wrap_deg(angles_deg: np.ndarray) -> np.ndarray:
    """Angles (degrees) wrapped into [-180, 180)."""
    return np.asarray((angles_deg + 180.0) % 360.0 - 180.0)


def azimuths_deg(directions: np.ndarray) -> np.ndarray:
    """Azimuths (degrees) of directions in the (x, y) plane, relative to their mean direction, in [-180, 180)."""
    az = np.degrees(np.arctan2(directions[:, 1], directions[:, 0]))
    mean = np.degrees(np.arctan2(directions[:, 1].mean(), directions[:, 0].mean()))
    return wrap_deg(az - mean)


def spread(values: np.ndarray) -> float:
    """The 5th to 95th percentile range of ``values``."""
    lo, hi = np.percentile(values, [5.0, 95.0])
    return float(hi - lo)
