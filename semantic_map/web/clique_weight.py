"""The weight of the noun-adjective cliques, fitted on how the classifiers read objects they have not seen.

The noun classifier and the adjective classifiers read the same 66 visual features of one segment: "thin" and
"plate", "round" and "ball" are partly one piece of evidence read twice. The web's noun-adjective cliques
(learned from the training objects' true labels) join the two readings as if they were independent, so a
segment read "thin" at 0.97 moves its noun by the whole clique (a cup read thin loses 3.6 in log belief),
however much of that "thin" the noun classifier has already weighed. A weight ``w`` on the cliques' log-
potentials says how much of them the readings leave to add: 1 is the paper's web, 0 drops the cliques.

For one object the noun and its five adjective pairs form a tree (the noun joined to each pair), so its noun
posterior under the cliques is exact::

    log P(n) = u_n + sum_k log sum_a exp(v_k(a) + w psi_k(n, a)) - log Z

(``u`` the noun log-probabilities, ``v_k`` pair k's, ``psi_k`` its (6, 2) clique). :func:`fit_clique_weight`
takes the ``w`` in ``[0, max_weight]`` under which these posteriors give the true nouns of out-of-fold readings
the largest likelihood: a grid of step ``grid_step``, then scipy's bounded minimiser in the grid cell either
side of the best point (the log loss need not be convex in ``w``). The robot calibration fits it on its
percepts' out-of-fold readings (:func:`semantic_map.web.robot_calibration.refit_on_percepts`).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..errors import InputError

__all__ = ["CLIQUE_WEIGHT_MAX", "clique_log_loss", "fit_clique_weight", "sub_web_noun_log_posterior"]

#: the largest weight :func:`fit_clique_weight` considers (twice the paper's cliques)
CLIQUE_WEIGHT_MAX = 2.0

FloatArray = npt.NDArray[np.float64]


def _arrays(
    noun_log_p: npt.ArrayLike, adjective_log_p: npt.ArrayLike, tables: npt.ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    u = np.asarray(noun_log_p, dtype=np.float64)
    v = np.asarray(adjective_log_p, dtype=np.float64)
    t = np.asarray(tables, dtype=np.float64)
    if u.ndim != 2 or u.shape[1] < 2:
        raise InputError(f"noun log-probabilities must be (n, nouns >= 2), got shape {u.shape}")
    n, n_nouns = u.shape
    if t.ndim != 3 or t.shape[1:] != (n_nouns, 2):
        raise InputError(f"clique tables must be (pairs, {n_nouns}, 2), got shape {t.shape}")
    if v.shape != (n, 2 * t.shape[0]):
        raise InputError(
            f"adjective log-probabilities must be (n, 2 x pairs) = ({n}, {2 * t.shape[0]}), antonyms side by side; "
            f"got shape {v.shape}"
        )
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(v)) and np.all(np.isfinite(t))):
        raise InputError("log-probabilities and clique tables must be finite")
    return u, v.reshape(n, t.shape[0], 2), t


def sub_web_noun_log_posterior(
    noun_log_p: npt.ArrayLike, adjective_log_p: npt.ArrayLike, tables: npt.ArrayLike, weight: float
) -> FloatArray:
    """(n, nouns) normalised log posterior of each object's noun under its noun readings ``noun_log_p`` (n, nouns),
    its adjective readings ``adjective_log_p`` (n, 2 x pairs; each pair's two adjectives side by side) and the
    noun-adjective cliques ``tables`` (pairs, nouns, 2) scaled by ``weight`` (the formula of the module
    docstring)."""
    u, v, t = _arrays(noun_log_p, adjective_log_p, tables)
    if not (np.isfinite(weight) and weight >= 0):
        raise InputError(f"clique weight must be a finite number >= 0, got {weight!r}")
    w = float(weight)
    # each pair's message to the noun, log sum over its two adjectives (logaddexp: 8x scipy's logsumexp here)
    messages = np.logaddexp(v[:, :, None, 0] + w * t[None, :, :, 0], v[:, :, None, 1] + w * t[None, :, :, 1])
    z = u + messages.sum(axis=1)  # (n, nouns)
    return np.asarray(z - np.logaddexp.reduce(z, axis=1, keepdims=True))


def clique_log_loss(
    noun_log_p: npt.ArrayLike,
    adjective_log_p: npt.ArrayLike,
    tables: npt.ArrayLike,
    noun_labels: npt.ArrayLike,
    weight: float,
) -> float:
    """Mean negative log posterior of the true nouns ``noun_labels`` (n,) at ``weight``."""
    post = sub_web_noun_log_posterior(noun_log_p, adjective_log_p, tables, weight)
    y = _labels(noun_labels, post.shape)
    return float(-np.mean(post[np.arange(len(y)), y]))


def _labels(noun_labels: npt.ArrayLike, shape: tuple[int, ...]) -> npt.NDArray[np.intp]:
    y = np.asarray(noun_labels)
    in_range = len(y) == 0 or (np.issubdtype(y.dtype, np.integer) and 0 <= y.min() <= y.max() < shape[1])
    if y.shape != (shape[0],) or not np.issubdtype(y.dtype, np.integer) or not in_range:
        raise InputError(f"noun labels must be {shape[0]} class indices in [0, {shape[1]}), got {y!r}")
    return y.astype(np.intp)


def fit_clique_weight(
    noun_log_p: npt.ArrayLike,
    adjective_log_p: npt.ArrayLike,
    tables: npt.ArrayLike,
    noun_labels: npt.ArrayLike,
    max_weight: float = CLIQUE_WEIGHT_MAX,
    grid_step: float = 0.05,
) -> float:
    """The clique weight in ``[0, max_weight]`` of least :func:`clique_log_loss` (see the module docstring)."""
    from scipy.optimize import minimize_scalar

    if not (np.isfinite(max_weight) and max_weight > 0):
        raise InputError(f"max_weight must be a finite number > 0, got {max_weight!r}")
    if not (np.isfinite(grid_step) and 0 < grid_step <= max_weight):
        raise InputError(f"grid_step must lie in (0, max_weight = {max_weight}], got {grid_step!r}")
    u, v, t = _arrays(noun_log_p, adjective_log_p, tables)
    if len(u) == 0:
        raise InputError("fit_clique_weight needs at least one reading")
    y = _labels(noun_labels, u.shape)
    flat_v = v.reshape(len(u), -1)

    def loss(w: float) -> float:
        return clique_log_loss(u, flat_v, t, y, w)

    grid = np.linspace(0.0, max_weight, round(max_weight / grid_step) + 1)
    losses = [loss(float(w)) for w in grid]
    best = int(np.argmin(losses))
    lo, hi = float(grid[max(best - 1, 0)]), float(grid[min(best + 1, len(grid) - 1)])
    res = minimize_scalar(loss, bounds=(lo, hi), method="bounded", options={"xatol": 1e-4})
    w = float(res.x)
    return w if loss(w) <= losses[best] else float(grid[best])
