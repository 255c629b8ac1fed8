"""Where a percept's centre lies against its object's: the line-of-sight bias of a seen surface.

A depth camera sees the side of an object that faces it. The centre of a segment's bounding box
(``position_xyz`` of the entity vector) is therefore pulled towards the camera along the line of sight, the
more so the less of the back the camera sees: a ball shows its near cap only, a cup its inside as well
(the robot-regime calibration percepts of the previous release's file, the committed dataset's training objects:
median pull 6.3 mm for a ball, 1.2-1.4 mm for a box, a cylinder or a cup, 0.5-0.7 mm for a tool or a plate; the
committed file, of the default model's 225 training objects: 4.7 mm for a ball, the others alike). The
relation truth reads the offset between the objects' true centres against a 4 cm margin, and most robot-regime
relation errors lie within a few millimetres of it, so a ball just in front of a box by the truth reads as beside
it.

The pull grows with the part of the object the camera cannot see, so with its size: of the calibration
percepts, balls under 4 cm high read a median 2.7 mm near, balls over 8 cm 9.3 mm (all balls: 2.4-10.1 mm,
10th to 90th percentile). :class:`SightBias` holds, per noun, a pull that is linear in the
percept's measured dimensions (``dimensions_whd`` of the entity vector), ``bias_m + per_dimension . dims``,
clipped to ``bounds_m`` (the range of pulls the calibration saw for that noun, so that an odd segment -- a merged
one twice the size of any object -- is not moved further than any percept ever was). :func:`fit_sight_bias`
fits it per noun on calibration percepts with scikit-learn's ``HuberRegressor`` (robust to a badly segmented
few, as the median of the first version was): on the committed calibration percepts the size term shrinks the
median absolute deviation of a ball's residual pull from 2.0 to 0.7 mm and leaves the other nouns' (0.4-0.8 mm)
nearly as they are. A noun with under ``min_percepts`` percepts gets the median pull alone (no size term); one
without percepts gets none. With ``per_dimension`` left empty the pull is one constant per noun.

A scene's pair offsets are corrected under each percept's noun reading: percept i's expected pull
``b_i = sum_n P_i(n) pull_n(dims_i)`` moves its centre by ``-b_i u_i`` (``u_i`` its unit horizontal sight
direction, from the robot frame's origin, where the camera stands, to the percept; positive pull = away from
the camera), and the relative xyz of every pair (i first) by ``-(b_i u_i - b_j u_j)``. Only the horizontal
plane is corrected: the horizontal relations are the ones defined on centres; "on" is defined by contact.
The core is numpy; the fit uses scikit-learn.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from .factor_graph import FloatArray

__all__ = ["SightBias", "fit_sight_bias", "sight_directions"]

#: below this horizontal distance from the camera (m) a percept has no defined sight direction
_MIN_RANGE_M = 1e-6


def sight_directions(centres_xyz: npt.ArrayLike) -> FloatArray:
    """Unit horizontal direction (x, y) from the robot frame's origin to each centre, (n, 2)."""
    xy = np.asarray(centres_xyz, dtype=np.float64)[:, :2]
    norm = np.linalg.norm(xy, axis=1, keepdims=True)
    if np.any(norm < _MIN_RANGE_M):
        raise InputError(
            f"a percept centre lies at the camera's foot {xy[norm[:, 0] < _MIN_RANGE_M][0]}; expected x, y "
            "of a point on the table in front of the robot"
        )
    return np.asarray(xy / norm)


#: fewer percepts of a noun than this: the noun's pull is their median, with no size term
MIN_PERCEPTS = 20
#: the percentiles of a noun's calibration pulls its predicted pull is clipped to
BOUND_PERCENTILES = (1.0, 99.0)


@dataclass(frozen=True)
class SightBias:
    """Per noun (``nouns`` order), the pull of a percept's centre along the line of sight (m; negative: towards
    the camera): ``bias_m`` plus ``per_dimension`` (d pull / d dimension, the entity's width, height, depth;
    empty: no size term) dotted with the percept's dimensions (m), clipped to ``bounds_m`` (empty: unclipped)."""

    nouns: tuple[str, ...]
    bias_m: tuple[float, ...]
    per_dimension: tuple[tuple[float, float, float], ...] = ()
    bounds_m: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        n = len(self.nouns)
        if len(self.bias_m) != n or not np.all(np.isfinite(self.bias_m)):
            raise InputError(f"SightBias needs one finite bias per noun; got {self.nouns} and {self.bias_m}")
        slope = np.asarray(self.per_dimension, dtype=np.float64)
        if self.per_dimension and (slope.shape != (n, 3) or not np.all(np.isfinite(slope))):
            raise InputError(
                f"SightBias.per_dimension needs 3 finite slopes (width, height, depth) per noun ({n}), or none; "
                f"got shape {slope.shape}"
            )
        lo_hi = np.asarray(self.bounds_m, dtype=np.float64)
        if self.bounds_m and (lo_hi.shape != (n, 2) or not np.all(lo_hi[:, 0] <= lo_hi[:, 1])):
            raise InputError(
                f"SightBias.bounds_m needs one (low, high) pair with low <= high per noun ({n}), or none; "
                f"got {self.bounds_m}"
            )

    @property
    def size_dependent(self) -> bool:
        return bool(self.per_dimension)

    def pulls_m(self, dimensions_whd: npt.ArrayLike | None, n: int) -> FloatArray:
        """(n, nouns): each percept's pull were it of each noun, from its ``dimensions_whd`` (n, 3; m). The
        dimensions may be None only when the pull has no size term."""
        out = np.broadcast_to(np.asarray(self.bias_m, dtype=np.float64), (n, len(self.nouns))).copy()
        if self.size_dependent:
            if dimensions_whd is None:
                raise InputError("this SightBias grows with a percept's size; pass the percepts' dimensions_whd")
            dims = np.asarray(dimensions_whd, dtype=np.float64)
            if dims.shape != (n, 3):
                raise InputError(f"dimensions_whd must be ({n}, 3) metres, got shape {dims.shape}")
            out += dims @ np.asarray(self.per_dimension, dtype=np.float64).T
        if self.bounds_m:
            lo_hi = np.asarray(self.bounds_m, dtype=np.float64)
            out = np.clip(out, lo_hi[:, 0], lo_hi[:, 1])
        return out

    def corrected_relative_xyz(
        self,
        relative_xyz: npt.ArrayLike,
        centres_xyz: npt.ArrayLike,
        noun_proba: npt.ArrayLike,
        dimensions_whd: npt.ArrayLike | None = None,
    ) -> FloatArray:
        """``relative_xyz`` (n, n, 3), entry (i, j) = centre i - centre j, with both centres moved back along their
        lines of sight by their expected pulls under ``noun_proba`` (n, nouns; rows sum to 1); ``dimensions_whd``
        (n, 3, m) are needed when the pull has a size term."""
        rel = np.array(relative_xyz, dtype=np.float64)
        p = np.asarray(noun_proba, dtype=np.float64)
        n = p.shape[0]
        if rel.shape != (n, n, 3) or p.shape[1] != len(self.nouns):
            raise InputError(
                f"corrected_relative_xyz needs relative xyz ({n}, {n}, 3) and noun probabilities ({n}, "
                f"{len(self.nouns)}); got {rel.shape} and {p.shape}"
            )
        pull = self.shifts_m(centres_xyz, p, dimensions_whd)
        rel[:, :, :2] -= pull[:, None, :] - pull[None, :, :]
        return rel

    def shifts_m(
        self, centres_xyz: npt.ArrayLike, noun_proba: npt.ArrayLike, dimensions_whd: npt.ArrayLike | None = None
    ) -> FloatArray:
        """(n, 2): each percept's expected pull under ``noun_proba`` (n, nouns) along its horizontal sight
        direction (x, y; m): the amount its measured centre lies off its object's, which the correction takes
        back."""
        p = np.asarray(noun_proba, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != len(self.nouns):
            raise InputError(f"noun probabilities must be (n, {len(self.nouns)}), got shape {p.shape}")
        expected = np.einsum("ij,ij->i", p, self.pulls_m(dimensions_whd, p.shape[0]))
        return np.asarray(expected[:, None] * sight_directions(centres_xyz))

    def as_dict(self) -> dict[str, float]:
        """The pull per noun of a percept of zero size (with no size term: the pull)."""
        return dict(zip(self.nouns, self.bias_m, strict=True))


def fit_sight_bias(
    nouns: Sequence[str],
    centres_xyz: npt.ArrayLike,
    offsets_xyz: npt.ArrayLike,
    vocabulary_nouns: Sequence[str],
    dimensions_whd: npt.ArrayLike | None = None,
    min_percepts: int = MIN_PERCEPTS,
) -> SightBias:
    """The pull per noun of percepts with these ``nouns``, perceived ``centres_xyz`` and ``offsets_xyz``
    (perceived minus true centre), projected on each percept's sight direction. Without ``dimensions_whd``: the
    median pull per noun. With them (n, 3, m): per noun a robust linear fit on the dimensions (scikit-learn's
    ``HuberRegressor``, its default epsilon 1.35 and penalty, fitted in cm and mm so that these suit the
    scale), clipped to the noun's 1st-99th percentile of pulls; a noun with under ``min_percepts`` percepts
    gets its median. A noun without percepts gets 0."""
    c = np.asarray(centres_xyz, dtype=np.float64)
    off = np.asarray(offsets_xyz, dtype=np.float64)
    if c.shape != (len(nouns), 3) or off.shape != (len(nouns), 3):
        raise InputError(
            f"fit_sight_bias needs (n, 3) centres and offsets for {len(nouns)} percepts; got {c.shape}, {off.shape}"
        )
    pull = np.einsum("ij,ij->i", off[:, :2], sight_directions(c))
    labels = np.asarray(nouns)
    if dimensions_whd is None:
        bias = (float(np.median(pull[labels == n])) if np.any(labels == n) else 0.0 for n in vocabulary_nouns)
        return SightBias(tuple(vocabulary_nouns), tuple(bias))
    dims = np.asarray(dimensions_whd, dtype=np.float64)
    if dims.shape != (len(nouns), 3):
        raise InputError(f"fit_sight_bias needs (n, 3) dimensions for {len(nouns)} percepts; got {dims.shape}")
    from sklearn.linear_model import HuberRegressor

    intercepts, slopes, bounds = [], [], []
    for noun in vocabulary_nouns:
        mine = labels == noun
        if not np.any(mine):
            intercepts.append(0.0)
            slopes.append((0.0, 0.0, 0.0))
            bounds.append((0.0, 0.0))
            continue
        lo, hi = np.percentile(pull[mine], BOUND_PERCENTILES)
        bounds.append((float(lo), float(hi)))
        if mine.sum() < min_percepts:
            intercepts.append(float(np.median(pull[mine])))
            slopes.append((0.0, 0.0, 0.0))
            continue
        fit = HuberRegressor().fit(100.0 * dims[mine], 1000.0 * pull[mine])  # cm in, mm out
        intercepts.append(float(fit.intercept_) / 1000.0)
        a, b, d = (float(v) / 10.0 for v in fit.coef_)  # mm per cm -> m per m
        slopes.append((a, b, d))
    return SightBias(tuple(vocabulary_nouns), tuple(intercepts), tuple(slopes), tuple(bounds))
