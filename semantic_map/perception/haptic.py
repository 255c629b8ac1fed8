"""The six statistics of a haptic or proprioceptive trace (Table I): change, min, max, mean, variance, std."""

from __future__ import annotations

import numpy as np

from ..errors import InputError

__all__ = ["STAT_NAMES", "trace_stats"]

STAT_NAMES = ("change", "min", "max", "mean", "variance", "std")


def trace_stats(trace: np.ndarray) -> np.ndarray:
    """[last − first, min, max, mean, population variance, population std] of a 1-D trace."""
    x = np.asarray(trace, dtype=np.float64).ravel()
    if x.size == 0:
        raise InputError("an empty trace has no statistics; record at least one sample")
    if not np.all(np.isfinite(x)):
        raise InputError("the trace holds non-finite samples")
    var = float(np.var(x))
    return np.array([x[-1] - x[0], x.min(), x.max(), x.mean(), var, np.sqrt(var)])
