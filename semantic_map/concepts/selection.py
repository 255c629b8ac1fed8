"""Which entries of a concept model are used: distinctiveness pruning and the constraint (seed 001, IV.C-D).

Both work on the tables p_pos[c, i] = P(o_i=1 | c=1) and p_neg[c, i] = P(o_i=1 | c=0) and return a boolean
mask of kept entries.
"""

from __future__ import annotations

from enum import StrEnum

import numpy as np
from numpy.typing import NDArray

__all__ = ["ConstraintPositives", "constrain", "constraint_candidates", "distinctive"]


class ConstraintPositives(StrEnum):
    """Which positively contributing entries the constrained model starts from (the paper leaves it open).

    - ``all``: every entry with P(o_i=1|c=1) > P(o_i=1|c=0), whatever its distinctiveness — the paper's "the
      model now only comprised of those elements that contribute positively to the occurrence of the concept
      and the most distinctive of those which contribute negatively" (IV.D); κ selects the negative ones.
    - ``distinctive``: only the positive entries that pass the distinctiveness threshold κ.
    """

    ALL = "all"
    DISTINCTIVE = "distinctive"


def distinctive(p_pos: NDArray[np.float64], p_neg: NDArray[np.float64], kappa: float) -> NDArray[np.bool_]:
    """Keep entry i of concept c only if |P(o_i=1|c=1) − P(o_i=1|c=0)| ≥ κ."""
    return np.abs(p_pos - p_neg) >= kappa


def constraint_candidates(
    p_pos: NDArray[np.float64],
    p_neg: NDArray[np.float64],
    distinctive_mask: NDArray[np.bool_],
    positives: ConstraintPositives | str = ConstraintPositives.ALL,
) -> NDArray[np.bool_]:
    """The entries the constraint chooses from: the distinctive ones, plus every positive one under ``all``."""
    if ConstraintPositives(positives) is ConstraintPositives.ALL:
        return distinctive_mask | (p_pos > p_neg)
    return distinctive_mask


def constrain(
    p_pos: NDArray[np.float64], p_neg: NDArray[np.float64], candidates: NDArray[np.bool_]
) -> NDArray[np.bool_]:
    """The constraint of the constrained model, per concept (row).

    Among the ``candidates`` (usually the distinctive entries): keep every positively contributing entry
    (p_pos > p_neg), then add negatively contributing ones in decreasing distinctiveness only while
    Σ p_pos ≥ Σ p_neg over the kept entries still holds; stop at the first that would break it.
    Entries with p_pos == p_neg carry no information and are dropped.
    """
    keep = np.zeros_like(candidates, dtype=bool)
    for c in range(p_pos.shape[0]):
        cand = candidates[c]
        pos = cand & (p_pos[c] > p_neg[c])
        keep[c] = pos
        margin = float(p_pos[c, pos].sum() - p_neg[c, pos].sum())
        neg = np.flatnonzero(cand & (p_pos[c] < p_neg[c]))
        dist = p_neg[c, neg] - p_pos[c, neg]
        order = neg[np.argsort(-dist, kind="stable")]
        for i in order:
            step = float(p_pos[c, i] - p_neg[c, i])
            if margin + step < 0.0:
                break
            margin += step
            keep[c, i] = True
    return keep
