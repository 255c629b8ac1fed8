"""A discriminative detector for one family of mutually exclusive concepts (the nouns): multinomial logistic
regression on the normalised features.

The prototype detector (:class:`~semantic_map.web.calibration.ConceptDetector`) measures an instance's distance
to each concept's mean over the dimensions the concept's training members agree on, and calibrates that one
number per concept. A robot sees objects in clutter, partly hidden, near and far, through its own
segmentation: the training members' means are then the wrong reference for a different view (a cylinder seen
from above at the far edge of the table lies nearer the box prototype), while which *combinations* of
features set the nouns apart (a box's flat normals *and* its edges against a cylinder's curved side) carry
over. :class:`LogisticDetector` learns those directly: features normalised as for the prototypes
(:class:`~semantic_map.web.prototypes.FeatureScaler`, default z-scores winsorised at 4 sd), then scikit-learn's
``LogisticRegression`` (multinomial, L2 penalty ``1 / C``). Its outputs are calibrated class probabilities
that sum to one over the family, so the web's unary of a noun variable is ``log P(noun)`` itself
(:attr:`exclusive`).

Calibrated on its own training rows, though, a logistic regression need not be calibrated for the views a
robot has: in robot-regime scenes its adjectives were sure and wrong (a tool read "tall" at 1.00) while its
nouns were less sure than they were right, and the web's noun-adjective cliques then let the wrong adjective
rename the object. :meth:`LogisticDetector.set_temperatures` takes one temperature per group (Guo et al.
2017, "On calibration of modern neural networks": the logits divided by T, a single parameter per group, so
the decision never changes); :func:`fit_temperature` finds the T that minimises the negative log-likelihood
of held-out log-probabilities (:mod:`semantic_map.web.robot_calibration` fits them on percepts of objects the
classifier was fitted without).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from sklearn.exceptions import ConvergenceWarning
from sklearn.linear_model import LogisticRegression

from ..errors import InputError, ModelError
from .factor_graph import FloatArray
from .prototypes import FeatureScaler

__all__ = ["LogisticDetector", "fit_temperature"]

#: the range :func:`fit_temperature` searches (sharpen up to 20x, soften up to 20x)
TEMPERATURE_BOUNDS = (0.05, 20.0)


def _tempered(log_p: FloatArray, temperature: float) -> FloatArray:
    """``log softmax(log_p / T)`` along axis 1 (``log_p`` a group's log-probabilities: the logits up to a
    per-row constant, so this is the softmax of the logits over T)."""
    z = log_p / temperature
    return np.asarray(z - np.logaddexp.reduce(z, axis=1, keepdims=True))


def fit_temperature(log_p: npt.ArrayLike, labels: npt.ArrayLike) -> float:
    """The temperature T in :data:`TEMPERATURE_BOUNDS` minimising the mean negative log-likelihood of
    ``labels`` ((n,) class indices) under ``softmax(log_p / T)`` (``log_p`` (n, k) held-out log-probabilities of
    one exclusive group; scipy's bounded scalar minimiser)."""
    from scipy.optimize import minimize_scalar

    lp = np.asarray(log_p, dtype=np.float64)
    y = np.asarray(labels, dtype=np.intp)
    if lp.ndim != 2 or y.shape != (lp.shape[0],) or lp.shape[0] < 1 or lp.shape[1] < 2:
        raise InputError(
            f"fit_temperature needs (n >= 1, k >= 2) log-probabilities and n labels, got {lp.shape}, {y.shape}"
        )
    if y.min() < 0 or y.max() >= lp.shape[1]:
        raise InputError(f"labels must be class indices in [0, {lp.shape[1]}), got {y.min()}..{y.max()}")
    if not np.all(np.isfinite(lp)):
        raise InputError("fit_temperature needs finite log-probabilities")
    rows = np.arange(len(y))

    def nll(t: float) -> float:
        return float(-np.mean(_tempered(lp, t)[rows, y]))

    res = minimize_scalar(nll, bounds=TEMPERATURE_BOUNDS, method="bounded", options={"xatol": 1e-4})
    return float(res.x)


class LogisticDetector:
    """Features -> ``P(concept)`` over groups of mutually exclusive concepts (every training instance a member
    of exactly one concept of each group), by one multinomial logistic regression per group.

    Parameters
    ----------
    groups : the groups as column indices of the membership matrix (the nouns: one group of six; the adjectives:
        the five antonym pairs); default None, one group of all concepts.
    C : inverse L2 penalty of scikit-learn's ``LogisticRegression`` (default 1.0).
    normalisation, clip : the feature normalisation (:class:`FeatureScaler`; default z-scores clipped at 4).
    max_iter : solver iterations (default 2000).
    seed : ``random_state`` of the solver (default 0).
    """

    #: the probabilities of each group sum to one: a noun variable's unary is log P(noun), an adjective pair's
    #: log P(adjective)
    exclusive = True

    def __init__(
        self,
        groups: Sequence[Sequence[int]] | None = None,
        C: float = 1.0,
        normalisation: str = "zscore",
        clip: float | None = 4.0,
        max_iter: int = 2000,
        seed: int = 0,
    ) -> None:
        if not C > 0:
            raise InputError(f"C must be positive (the inverse L2 penalty), got {C!r}")
        self.groups = None if groups is None else [list(map(int, g)) for g in groups]
        self.C = float(C)
        self.normalisation = normalisation
        self.clip = clip
        self.max_iter = int(max_iter)
        self.seed = int(seed)

    def fit(self, X: npt.ArrayLike, membership: npt.ArrayLike, concepts: Sequence[str]) -> LogisticDetector:
        """``X`` (n, d) features, ``membership`` (n, C) booleans with exactly one member per row and group."""
        x = np.asarray(X, dtype=np.float64)
        member = np.asarray(membership, dtype=bool)
        if member.ndim != 2 or member.shape != (x.shape[0], len(concepts)):
            raise InputError(
                f"membership must have shape {(x.shape[0], len(concepts))} (instances x concepts), got {member.shape}"
            )
        groups = [list(range(len(concepts)))] if self.groups is None else self.groups
        if sorted(c for g in groups for c in g) != list(range(len(concepts))):
            raise InputError(f"groups must partition the {len(concepts)} concept columns, got {groups}")
        self.concepts_: tuple[str, ...] = tuple(concepts)
        self.scaler_ = FeatureScaler(self.normalisation, self.clip).fit(x)
        z = self.scaler_.transform(x)
        models = []
        for g in groups:
            per_row = member[:, g].sum(axis=1)
            if not np.all(per_row == 1):
                bad = int(np.flatnonzero(per_row != 1)[0])
                names = [concepts[c] for c in g]
                raise InputError(
                    f"training instance {bad} is a member of {int(per_row[bad])} of the exclusive concepts {names}; "
                    "a LogisticDetector needs exactly one per group: use the prototype detector for this family"
                )
            missing = [concepts[c] for c in g if not member[:, c].any()]
            if missing:
                raise ModelError(f"concepts {missing} have no training instance; cannot fit their classifier")
            fit = LogisticRegression(C=self.C, max_iter=self.max_iter, random_state=self.seed)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ConvergenceWarning)
                fit.fit(z, member[:, g].argmax(axis=1))
            models.append(fit)
        self.groups_: list[list[int]] = groups
        self.models_: list[LogisticRegression] = models
        self.temperatures_: FloatArray = np.ones(len(groups))
        return self

    def set_temperatures(self, temperatures: npt.ArrayLike) -> LogisticDetector:
        """One temperature per group (fitted state, e.g. from :func:`fit_temperature`); 1 leaves the
        regression's probabilities as they are. Returns self."""
        self._check()
        t = np.asarray(temperatures, dtype=np.float64).reshape(-1)
        if t.shape != (len(self.groups_),) or not np.all(np.isfinite(t)) or not np.all(t > 0):
            raise InputError(
                f"temperatures must be {len(self.groups_)} positive numbers (one per group), got {t.tolist()}"
            )
        self.temperatures_ = t
        return self

    def _check(self) -> None:
        if not hasattr(self, "models_"):
            raise ModelError("LogisticDetector is not fitted; call fit(features, membership, concepts) first")

    def temper(self, log_p: npt.ArrayLike) -> FloatArray:
        """This detector's temperatures applied to untempered (n, C) log-probabilities of its concepts (e.g. the
        readings of a refitted copy), per group."""
        self._check()
        lp = np.array(log_p, dtype=np.float64)
        if lp.ndim != 2 or lp.shape[1] != len(self.concepts_):
            raise InputError(f"log-probabilities must be (n, {len(self.concepts_)}), got shape {lp.shape}")
        for g, t in zip(self.groups_, self.temperatures_, strict=True):
            if t != 1.0:
                lp[:, g] = _tempered(lp[:, g], float(t))
        return lp

    def log_proba(self, X: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(log P(member), log P(not member))``, each (n, C); the first sums to one (in probability) per row
        and group."""
        self._check()
        x = self.scaler_.transform(np.atleast_2d(np.asarray(X, dtype=np.float64)))
        lp = np.empty((x.shape[0], len(self.concepts_)))
        for g, fit in zip(self.groups_, self.models_, strict=True):
            lp[:, g] = fit.predict_log_proba(x)
        lp = self.temper(lp)
        lq = np.log1p(-np.minimum(np.exp(lp), 1.0 - 1e-12))
        return lp, np.asarray(lq)

    def proba(self, X: npt.ArrayLike) -> FloatArray:
        return np.asarray(np.exp(self.log_proba(X)[0]))
