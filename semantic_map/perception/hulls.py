"""Footprints in the table plane: whether points lie within a convex hull (x, y), the one test the stack
split, the concave split and the join of pieces all read."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

__all__ = ["inside_hull_xy"]


def inside_hull_xy(xy: np.ndarray, hull_xy: np.ndarray, margin_m: float) -> np.ndarray:
    """Whether each point of ``xy`` (N, 2) lies within ``margin_m`` of the convex hull of ``hull_xy`` (M, 2);
    all False when the hull points span no area (fewer than three, or collinear)."""
    try:
        hull = ConvexHull(hull_xy)
    except (QhullError, ValueError):
        return np.zeros(len(xy), dtype=bool)
    eq = hull.equations  # a x + b y + c <= 0 inside, (a, b) unit
    return np.asarray(np.all(xy @ eq[:, :2].T + eq[:, 2] <= margin_m, axis=1))
