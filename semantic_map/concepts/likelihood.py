"""The likelihood function of seed 001: f(x) = 1 − exp(−λx) on a smoothed occurrence ratio.

x = (n + δ) / (N + 2δ) where n counts the occurrences of an object type in the exemplars (multiple
occurrences count, so x can pass 1 and f saturates) and N is the number of exemplars. λ = ln 4 makes
f(0.5) = 0.5; δ = 0.001 keeps an unseen type "unknown", not "impossible".
"""

from __future__ import annotations

import math
from enum import StrEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["DEFAULT_DELTA", "DEFAULT_LAMBDA", "OccurrenceMode", "likelihood", "smoothed_ratio"]

DEFAULT_LAMBDA = math.log(4.0)
DEFAULT_DELTA = 0.001


def smoothed_ratio(n: ArrayLike, N: ArrayLike, delta: float = DEFAULT_DELTA) -> NDArray[np.float64]:
    """x = (n + δ) / (N + 2δ), elementwise (broadcasting ``N`` against ``n``)."""
    n_arr = np.asarray(n, dtype=np.float64)
    N_arr = np.asarray(N, dtype=np.float64)
    return (n_arr + delta) / (N_arr + 2.0 * delta)


def likelihood(x: ArrayLike, lam: float = DEFAULT_LAMBDA) -> NDArray[np.float64]:
    """f(x) = 1 − exp(−λx): P(o_i = 1 | c) for the smoothed ratio ``x``."""
    return -np.expm1(-lam * np.asarray(x, dtype=np.float64))


class OccurrenceMode(StrEnum):
    """How k occurrences of one type enter the likelihood at inference (the paper leaves it open).

    - ``presence``: only presence counts: P(o_i=1|c) if k ≥ 1, else P(o_i=0|c).
    - ``repeat``: each occurrence is one more sighting of the type: P(o_i=1|c)^k, P(o_i=0|c) for k = 0;
      so two tables say more than one.
    - ``poisson``: k ~ Poisson(λx), the count model whose P(k ≥ 1) is f(x); P(k=0) is P(o_i=0|c).
    """

    PRESENCE = "presence"
    REPEAT = "repeat"
    POISSON = "poisson"
