"""Shape index from signed principal curvatures of local quadric fits (numpy/scipy).

At each point p with unit normal n (oriented towards the camera, i.e. out of the surface), the k nearest
neighbours are expressed in a local frame (u, v along the tangent plane, w along n) and the quadric
``w = a u² + b uv + c v² + d u + e v + f`` is fitted by least squares. The shape operator of that graph at
the origin (first and second fundamental forms, the gradient included) gives the principal curvatures.

**Sign convention.** Curvature is positive where the surface bends *away* from its normal — a convex
surface seen from outside. With κ1 >= κ2::

    S = (2/π) · atan2(κ1 + κ2, κ1 − κ2)          curvedness C = sqrt((κ1² + κ2²) / 2)

so a sphere (cap) is +1, the inside of a bowl −1, a cylinder's side +0.5, the inside of a pipe −0.5, a
saddle 0. A plane has no defined shape index; points with C < ``flat_curvedness_per_m`` count as 0.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..errors import InputError

__all__ = ["principal_curvatures", "shape_index", "shape_index_from_curvatures"]


def _tangent_frames(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = normals
    helper = np.where(np.abs(n[:, :1]) < 0.9, np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]]))
    e1 = np.cross(n, helper)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(n, e1)
    return e1, e2


def principal_curvatures(
    points: np.ndarray,
    normals: np.ndarray,
    neighbours: int = 60,
    query: np.ndarray | None = None,
    tree: cKDTree | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Signed principal curvatures (κ1 >= κ2, 1/m; convex positive) at ``query`` indices (default: all)."""
    pts = np.asarray(points, dtype=np.float64)
    nrm = np.asarray(normals, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or nrm.shape != pts.shape:
        raise InputError(f"points and normals must both be (N, 3); got {pts.shape} and {nrm.shape}")
    if len(pts) < 6:
        raise InputError(f"a quadric fit needs at least 6 points, got {len(pts)}")
    idx = np.arange(len(pts)) if query is None else np.asarray(query, dtype=np.int64)
    k = min(neighbours, len(pts))
    t = tree if tree is not None else cKDTree(pts)
    _, nb = t.query(pts[idx], k=k)
    nb = np.asarray(nb).reshape(len(idx), k)
    p0 = pts[idx]
    n0 = nrm[idx]
    e1, e2 = _tangent_frames(n0)
    rel = pts[nb] - p0[:, None, :]  # (M, k, 3)
    u = np.einsum("mkj,mj->mk", rel, e1)
    v = np.einsum("mkj,mj->mk", rel, e2)
    w = np.einsum("mkj,mj->mk", rel, n0)
    scale = np.maximum(np.sqrt(np.mean(u * u + v * v, axis=1)), 1e-6)[:, None]  # conditioning
    us, vs = u / scale, v / scale
    A = np.stack([us * us, us * vs, vs * vs, us, vs, np.ones_like(us)], axis=2)  # (M, k, 6)
    At = A.transpose(0, 2, 1)
    AtA = At @ A + 1e-9 * np.eye(6)
    Atw = At @ w[..., None]
    coef = np.linalg.solve(AtA, Atw)[..., 0]
    s1 = scale[:, 0]
    a, b, c = coef[:, 0] / s1**2, coef[:, 1] / s1**2, coef[:, 2] / s1**2
    d, e = coef[:, 3] / s1, coef[:, 4] / s1
    g = np.sqrt(1.0 + d * d + e * e)
    E, F, G = 1.0 + d * d, d * e, 1.0 + e * e
    L, M, N = 2.0 * a / g, b / g, 2.0 * c / g
    # shape operator S = I^{-1} II; its eigenvalues bend towards the +w side (the normal) -> negate
    det_i = E * G - F * F
    s11 = (G * L - F * M) / det_i
    s12 = (G * M - F * N) / det_i
    s21 = (E * M - F * L) / det_i
    s22 = (E * N - F * M) / det_i
    tr = s11 + s22
    det = s11 * s22 - s12 * s21
    disc = np.sqrt(np.maximum(tr * tr / 4.0 - det, 0.0))
    k_hi, k_lo = tr / 2.0 + disc, tr / 2.0 - disc
    return -k_lo, -k_hi  # convex positive, κ1 >= κ2


def shape_index_from_curvatures(k1: np.ndarray, k2: np.ndarray, flat_curvedness_per_m: float = 6.0) -> np.ndarray:
    """S = (2/π) atan2(κ1 + κ2, κ1 − κ2) in [−1, 1]; 0 where curvedness < ``flat_curvedness_per_m``."""
    k1 = np.asarray(k1, dtype=np.float64)
    k2 = np.asarray(k2, dtype=np.float64)
    hi, lo = np.maximum(k1, k2), np.minimum(k1, k2)
    s = (2.0 / np.pi) * np.arctan2(hi + lo, hi - lo)
    curvedness = np.sqrt((hi * hi + lo * lo) / 2.0)
    return np.where(curvedness < flat_curvedness_per_m, 0.0, s)


def shape_index(
    points: np.ndarray,
    normals: np.ndarray,
    neighbours: int = 60,
    flat_curvedness_per_m: float = 6.0,
    query: np.ndarray | None = None,
) -> np.ndarray:
    """Shape index at ``query`` indices (default: every point) of an oriented point cloud."""
    k1, k2 = principal_curvatures(points, normals, neighbours, query)
    return shape_index_from_curvatures(k1, k2, flat_curvedness_per_m)
