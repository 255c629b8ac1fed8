"""Box geometry of instance fusion: the overlap score that associates a boxed detection with a fused
object, and the fused box (running mean of size, mean orientation) — pure Python floats, like the rest
of the fusion hot path.

**Overlap score.** For a detection box d (centre c_d, half sizes h_d, rotation R_d) and a fused box T
(c_T, h_T, R_T), in T's frame: δ = R_Tᵀ (c_d − c_T), A = R_Tᵀ R_d, and d's half extent along T's axis k is
e_k = Σ_j |A_kj| h_d,j (the bounding box of d in T's frame). The per-axis overlap is
o_k = max(0, min(δ_k + e_k, h_T,k) − max(δ_k − e_k, −h_T,k)), the intersection I = min(o_x o_y o_z, V_d, V_T)
and the score I / (V_d + V_T − I): the 3-D IoU of the two boxes when their axes agree up to 90° turns, an
upper bound of it otherwise. Touching boxes score 0 (their intersection has no volume); so do boxes that
any separating axis of the separating-axis theorem (the 3 + 3 box axes and their 9 cross products) keeps
apart, whatever their orientations.

**Near centre.** The fallback when no box overlaps well enough (:func:`near_centre`): in T's frame, along
every axis k, |δ_k| <= m + NEAR_FRACTION·(h_T,k + e_k), m the position tolerance — the centres are within
the position noise plus half of the distance at which the boxes would touch. For boxes that do not
overlap this can hold only along axes on which both are thin (h_T,k + e_k <= 2m).

**Fused box.** Centred at the object's fused position; half sizes are a running weighted mean of the
sightings' half sizes; the orientation is the weighted chordal L2 mean of the sightings' rotations — the
mean scipy's ``Rotation.mean`` computes: the principal eigenvector of M = Σ w q qᵀ — kept incrementally
(M, 10 numbers) and found by power iteration warm-started at the previous mean. A box looks the same
after a half turn about any of its own axes, so each sighting's quaternion is first replaced by the one of
its four equivalents (q, q⊗x̂, q⊗ŷ, q⊗ẑ) nearest the current mean.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["BoxState", "align_quat", "box_score", "near_centre", "quat_matrix", "top_eigenvector"]

Quat = tuple[float, float, float, float]


def quat_matrix(q: Quat | list[float]) -> list[float]:
    """The rotation matrix (row-major, 9 numbers) of a unit quaternion ``q`` (xyzw)."""
    x, y, z, w = q
    return [
        1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
    ]  # fmt: skip


def align_quat(q: Quat, ref: Quat | list[float]) -> Quat:
    """Of the box-equivalent quaternions q, q⊗(1,0,0,0), q⊗(0,1,0,0), q⊗(0,0,1,0) (half turns about the box's
    own axes), the one nearest ``ref`` (largest |q·ref|), signed so that q·ref >= 0."""
    x, y, z, w = q
    rx, ry, rz, rw = ref
    # the dot products with ref of (x, y, z, w), (w, z, -y, -x), (-z, w, x, -y), (y, -x, w, -z)
    best_dot = x * rx + y * ry + z * rz + w * rw
    k = 0
    d = w * rx + z * ry - y * rz - x * rw
    if abs(d) > abs(best_dot):
        k, best_dot = 1, d
    d = w * ry - z * rx + x * rz - y * rw
    if abs(d) > abs(best_dot):
        k, best_dot = 2, d
    d = y * rx - x * ry + w * rz - z * rw
    if abs(d) > abs(best_dot):
        k, best_dot = 3, d
    if best_dot < 0.0:
        x, y, z, w = -x, -y, -z, -w
    if k == 0:
        return (x, y, z, w)
    if k == 1:
        return (w, z, -y, -x)
    if k == 2:
        return (-z, w, x, -y)
    return (y, -x, w, -z)


def top_eigenvector(m: list[float], start: Quat | list[float], iterations: int = 4) -> Quat:
    """The principal eigenvector of the symmetric PSD 4x4 matrix ``m`` (10 numbers, upper triangle row by row)
    by power iteration from ``start``; the result is signed with w >= 0. An iterate that maps to itself
    ends the iteration (the remaining steps would repeat it)."""
    a, b, c, d, e, f, g, h, i, j = m
    x, y, z, w = start
    for _ in range(iterations):
        nx = a * x + b * y + c * z + d * w
        ny = b * x + e * y + f * z + g * w
        nz = c * x + f * y + h * z + i * w
        nw = d * x + g * y + i * z + j * w
        n = math.sqrt(nx * nx + ny * ny + nz * nz + nw * nw)
        if not n > 0.0:
            break
        nx, ny, nz, nw = nx / n, ny / n, nz / n, nw / n
        if nx == x and ny == y and nz == z and nw == w:
            break
        x, y, z, w = nx, ny, nz, nw
    if w < 0.0:
        return (-x, -y, -z, -w)
    return (x, y, z, w)


@dataclass(slots=True)
class BoxState:
    """The fused box of a track (its centre is the track's position): half sizes (m), mean orientation
    ``quat_xyzw`` and its rotation matrix ``rot`` (row-major), the accumulator ``acc`` = Σ w q qᵀ (upper
    triangle, 10 numbers) and the summed weight of the boxed sightings."""

    half: list[float]
    quat_xyzw: Quat
    rot: list[float]
    acc: list[float]
    weight: float

    @classmethod
    def first(cls, half: tuple[float, float, float], q: Quat, w: float) -> BoxState:
        return cls(list(half), q, quat_matrix(q), _outer(q, w), w)

    def add(self, half: tuple[float, float, float], q: Quat, w: float) -> None:
        """Fuse one sighting's box (half sizes, orientation) with weight ``w``."""
        self.weight += w
        k = w / self.weight
        hs = self.half
        hs[0] += k * (half[0] - hs[0])
        hs[1] += k * (half[1] - hs[1])
        hs[2] += k * (half[2] - hs[2])
        qa = align_quat(q, self.quat_xyzw)
        x, y, z, s = qa
        acc = self.acc  # += the upper triangle of w qa qaᵀ (as _outer)
        acc[0] += w * x * x
        acc[1] += w * x * y
        acc[2] += w * x * z
        acc[3] += w * x * s
        acc[4] += w * y * y
        acc[5] += w * y * z
        acc[6] += w * y * s
        acc[7] += w * z * z
        acc[8] += w * z * s
        acc[9] += w * s * s
        if qa != self.quat_xyzw:
            self.quat_xyzw = top_eigenvector(acc, self.quat_xyzw)
            self.rot = quat_matrix(self.quat_xyzw)


def _outer(q: Quat, w: float) -> list[float]:
    x, y, z, s = q
    return [w * x * x, w * x * y, w * x * z, w * x * s, w * y * y, w * y * z, w * y * s, w * z * z, w * z * s,
            w * s * s]  # fmt: skip


def box_score(
    dx: float, dy: float, dz: float, hd: tuple[float, float, float], rd: list[float],
    ht: list[float], rt: list[float], floor: float = 0.0,
) -> float:  # fmt: skip
    """The overlap score (module docstring) of a detection box (centre offset (dx, dy, dz) = c_d − c_T in the
    map frame, half sizes ``hd``, rotation ``rd``) against a fused box (half sizes ``ht``, rotation ``rt``).
    A score below ``floor`` may be returned without the separating-axis test (it cannot matter then)."""
    h0, h1, h2 = hd
    g0, g1, g2 = ht
    d2 = dx * dx + dy * dy + dz * dz
    # Centres farther apart than the sum of the circumradii: the circumscribed balls are apart, so are the
    # boxes (what the separating-axis test would find after the 3x3 products).
    rc = math.sqrt(h0 * h0 + h1 * h1 + h2 * h2) + math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
    if d2 > rc * rc:
        return 0.0
    # T's axes are the columns of rt: δ_k = Σ_i rt[i][k] d_i; A_kj = Σ_i rt[i][k] rd[i][j]
    t0, t1, t2, t3, t4, t5, t6, t7, t8 = rt
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = rd
    s0, s1, s2 = t0 * r0 + t3 * r3 + t6 * r6, t0 * r1 + t3 * r4 + t6 * r7, t0 * r2 + t3 * r5 + t6 * r8
    s3, s4, s5 = t1 * r0 + t4 * r3 + t7 * r6, t1 * r1 + t4 * r4 + t7 * r7, t1 * r2 + t4 * r5 + t7 * r8
    s6, s7, s8 = t2 * r0 + t5 * r3 + t8 * r6, t2 * r1 + t5 * r4 + t8 * r7, t2 * r2 + t5 * r5 + t8 * r8
    a0, a1, a2, a3, a4, a5 = abs(s0), abs(s1), abs(s2), abs(s3), abs(s4), abs(s5)
    a6, a7, a8 = abs(s6), abs(s7), abs(s8)
    u = t0 * dx + t3 * dy + t6 * dz
    e = a0 * h0 + a1 * h1 + a2 * h2
    o0 = (u + e if u + e < g0 else g0) - (u - e if u - e > -g0 else -g0)
    if o0 <= 0.0:
        return 0.0
    v = t1 * dx + t4 * dy + t7 * dz
    e = a3 * h0 + a4 * h1 + a5 * h2
    o1 = (v + e if v + e < g1 else g1) - (v - e if v - e > -g1 else -g1)
    if o1 <= 0.0:
        return 0.0
    w = t2 * dx + t5 * dy + t8 * dz
    e = a6 * h0 + a7 * h1 + a8 * h2
    o2 = (w + e if w + e < g2 else g2) - (w - e if w - e > -g2 else -g2)
    if o2 <= 0.0:
        return 0.0
    inter = 1.0 * o0 * o1 * o2
    vd = 8.0 * h0 * h1 * h2
    vt = 8.0 * g0 * g1 * g2
    if vd < inter:
        inter = vd
    if vt < inter:
        inter = vt
    score = inter / (vd + vt - inter)
    if score < floor:
        return score
    # Centres nearer than the sum of the inradii: the inscribed balls overlap, so the boxes share volume and
    # no axis separates them (a sighting of its own object, the common case: no test needed).
    ri = min(h0, h1, h2) + min(g0, g1, g2)
    if d2 < ri * ri:
        return score
    aligned = max(a0, a1, a2) > 1.0 - 1e-9 and max(a3, a4, a5) > 1.0 - 1e-9 and max(a6, a7, a8) > 1.0 - 1e-9
    if not aligned and _separated(
        [u, v, w], [s0, s1, s2, s3, s4, s5, s6, s7, s8], [a0, a1, a2, a3, a4, a5, a6, a7, a8], hd, ht
    ):
        return 0.0
    return score


NEAR_FRACTION = 0.5


def near_centre(
    dx: float, dy: float, dz: float, hd: tuple[float, float, float], rd: list[float], ht: list[float],
    rt: list[float], tol_m: float,
) -> bool:  # fmt: skip
    """Whether a detection box lies near a fused box's centre (module docstring, "Near centre")."""
    t0, t1, t2, t3, t4, t5, t6, t7, t8 = rt
    d = (t0 * dx + t3 * dy + t6 * dz, t1 * dx + t4 * dy + t7 * dz, t2 * dx + t5 * dy + t8 * dz)
    for k in range(3):
        tk0, tk1, tk2 = rt[k], rt[3 + k], rt[6 + k]  # T's axis k in the map frame
        e = (abs(tk0 * rd[0] + tk1 * rd[3] + tk2 * rd[6]) * hd[0] + abs(tk0 * rd[1] + tk1 * rd[4] + tk2 * rd[7]) * hd[1]
             + abs(tk0 * rd[2] + tk1 * rd[5] + tk2 * rd[8]) * hd[2])  # fmt: skip
        if abs(d[k]) > tol_m + NEAR_FRACTION * (ht[k] + e):
            return False
    return True


def _separated(
    off: list[float], a: list[float], aa: list[float], hd: tuple[float, float, float], ht: list[float]
) -> bool:
    """Whether one of d's axes or of the 9 cross products separates the boxes (T's own axes were tested by
    the caller; touching counts as separated). ``off`` and ``a`` are in T's frame."""
    eps = 1e-12
    for j in range(3):  # d's axis j, in T's frame: column j of A
        dist = abs(off[0] * a[j] + off[1] * a[3 + j] + off[2] * a[6 + j])
        rt_ = ht[0] * aa[j] + ht[1] * aa[3 + j] + ht[2] * aa[6 + j]
        if dist >= rt_ + hd[j]:
            return True
    for i in range(3):  # T's axis i x d's axis j
        i1, i2 = (i + 1) % 3, (i + 2) % 3
        for j in range(3):
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            dist = abs(off[i2] * a[3 * i1 + j] - off[i1] * a[3 * i2 + j])
            r_t = ht[i1] * aa[3 * i2 + j] + ht[i2] * aa[3 * i1 + j]
            r_d = hd[j1] * aa[3 * i + j2] + hd[j2] * aa[3 * i + j1]
            norm = math.sqrt(max(1.0 - a[3 * i + j] ** 2, 0.0))
            if norm > eps and dist >= r_t + r_d:
                return True
    return False
