"""Hough accumulation for the shape cuts: votes for a centre (or an axis) at each radius of a grid, binned.

:mod:`.spheres` votes in 3-D (a ball's centre, x − r n), :mod:`.cylinders` in 2-D (an upright cylinder's axis,
x − r h); both read the best-voted (radius, cell) bins as starting points of a least-squares fit. Pure numpy;
deterministic: bins with more votes first, ties to the lower radius, then the lower cell.
"""

from __future__ import annotations

import numpy as np

__all__ = ["vote_peaks"]


def vote_peaks(
    votes: np.ndarray, radii: np.ndarray, cell_m: float, count: int, min_votes: int
) -> list[tuple[np.ndarray, float]]:
    """Up to ``count`` (centre, radius) starting points: the mean vote and the radius of each of the best-voted
    bins (cells of ``cell_m`` per radius), most votes first; bins with fewer than ``min_votes`` are left out.
    ``votes`` is (R, N, D): for each radius of ``radii`` (R,), the N voters' centres in D dimensions."""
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
    out: list[tuple[np.ndarray, float]] = []
    for k in np.lexsort((uniq, -counts))[:count]:
        if counts[k] < min_votes:
            break
        out.append((flat[inverse == k].mean(axis=0), float(radii[uniq[k] // per_radius])))
    return out
