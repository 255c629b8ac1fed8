"""Distances to calibrated membership probabilities: a 1-D logistic fit per concept.

``P(member of c | d) = sigmoid(intercept_c + coef_c * d)``, fitted by scikit-learn's ``LogisticRegression``
(Newton-CG) on the training instances' standardised distances to prototype ``c`` (members 1, others 0) with a
small L2 penalty on the slope so that separable data still give a finite fit. The concept web's unary factors
are the logs of these probabilities (the data term ``psi_c``); a concept whose training members lie close to
its prototype gets a negative slope.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from sklearn.exceptions import ConvergenceWarning
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import KFold
from sklearn.preprocessing import StandardScaler

from ..errors import InputError, ModelError
from .factor_graph import FloatArray
from .prototypes import FeatureScaler, PrototypeSet

__all__ = ["ConceptDetector", "LogisticCalibrator", "log_sigmoid"]


def log_sigmoid(z: npt.ArrayLike) -> FloatArray:
    """``log(1 / (1 + exp(-z)))`` without overflow."""
    z = np.asarray(z, dtype=np.float64)
    return np.asarray(-np.logaddexp(0.0, -z))


class LogisticCalibrator:
    """Per-concept logistic regression of membership on one scalar (the prototype distance).

    Parameters
    ----------
    l2 : L2 penalty on the standardised slope (default 0.01); keeps separable concepts finite.
    max_iter : Newton-CG iterations (default 50).
    shared : fit one logistic law for all concepts of the family, on the pooled (distance, membership)
        pairs (default False: one per concept). A shared law keeps the order of the distances, so the
        nearest prototype stays the most probable concept.
    """

    def __init__(self, l2: float = 0.01, max_iter: int = 50, shared: bool = False) -> None:
        if l2 < 0:
            raise InputError(f"l2 must be >= 0, got {l2!r}")
        self.l2 = float(l2)
        self.max_iter = int(max_iter)
        self.shared = bool(shared)

    def fit(
        self, distances: npt.ArrayLike, membership: npt.ArrayLike, known: npt.ArrayLike | None = None
    ) -> LogisticCalibrator:
        """``distances`` (n, C), ``membership`` (n, C) booleans; ``known`` (n, C) booleans marks the instances
        whose membership of a concept is known (default: all) — the others do not enter that concept's fit."""
        d = np.asarray(distances, dtype=np.float64)
        y = np.asarray(membership, dtype=np.float64)
        if d.ndim != 2 or d.shape != y.shape or d.shape[0] < 2:
            raise InputError(f"distances and membership must be equal (n >= 2, C) matrices, got {d.shape}, {y.shape}")
        k = np.ones(d.shape, dtype=bool) if known is None else np.asarray(known, dtype=bool)
        if k.shape != d.shape:
            raise InputError(f"known must have the shape of distances {d.shape}, got {k.shape}")
        n_c = d.shape[1]
        coef, intercept = np.zeros(n_c), np.zeros(n_c)
        if self.shared:
            yk = y[k]
            if yk.min() == yk.max():
                raise ModelError("all known training instances agree on membership; cannot calibrate")
            coef[:], intercept[:] = self._fit_one(d[k], yk)
        for c in range(0 if self.shared else n_c):
            yc = y[k[:, c], c]
            if yc.size < 2 or yc.min() == yc.max():
                kind = "members" if yc.size and yc[0] else "non-members"
                raise ModelError(f"concept column {c}: all known training instances are {kind}; cannot calibrate")
            coef[c], intercept[c] = self._fit_one(d[k[:, c], c], yc)
        self.coef_: FloatArray = coef
        self.intercept_: FloatArray = intercept
        return self

    def refit_concept(self, concept: int, distances: npt.ArrayLike, membership: npt.ArrayLike) -> LogisticCalibrator:
        """Refit one concept's law (column ``concept``, per-concept laws only) on other instances: ``distances``
        (n,) to its prototype and ``membership`` (n,) booleans, members and non-members both present. In place;
        returns self."""
        if not hasattr(self, "coef_"):
            raise ModelError("LogisticCalibrator is not fitted; call fit(distances, membership) first")
        if self.shared:
            raise ModelError("a shared law is one for the whole family; refit it with fit(), not per concept")
        if not 0 <= concept < self.coef_.shape[0]:
            raise InputError(f"concept column {concept!r} is not one of the calibrator's 0..{self.coef_.shape[0] - 1}")
        d = np.asarray(distances, dtype=np.float64).ravel()
        y = np.asarray(membership, dtype=bool).ravel()
        if d.shape != y.shape or y.all() or not y.any():
            raise InputError(
                f"refit_concept needs equal (n,) distances and memberships with members and non-members; got "
                f"{d.shape}, {y.shape} with {int(y.sum())} members"
            )
        self.coef_[concept], self.intercept_[concept] = self._fit_one(d, y.astype(np.float64))
        return self

    def _fit_one(self, d: FloatArray, y: FloatArray) -> tuple[float, float]:
        scaler = StandardScaler().fit(d[:, None])
        z = scaler.transform(d[:, None])
        # sklearn minimises C * sum(log loss) + w1^2 / 2 (the intercept unpenalised): C = 1 / (l2 n) is
        # sum(log loss) + l2 n w1^2 / 2, the penalty on the standardised slope this class documents.
        C = 1.0 / (self.l2 * len(z)) if self.l2 > 0 else np.inf
        fit = LogisticRegression(C=C, solver="newton-cg", tol=1e-10, max_iter=self.max_iter)
        with warnings.catch_warnings():
            # l2 = 0 on separable data has no finite optimum: the slope grows for max_iter steps, as documented
            warnings.simplefilter("ignore", ConvergenceWarning)
            fit.fit(z, y.astype(np.int64))
        w1, w0 = float(fit.coef_[0, 0]), float(fit.intercept_[0])
        mu, sd = float(scaler.mean_[0]), float(scaler.scale_[0])
        # back to raw distance units: w0 + w1 (d - mu) / sd
        return w1 / sd, w0 - w1 * mu / sd

    def decision(self, distances: npt.ArrayLike) -> FloatArray:
        """The logit ``intercept + coef * d`` per concept, (n, C)."""
        if not hasattr(self, "coef_"):
            raise ModelError("LogisticCalibrator is not fitted; call fit(distances, membership) first")
        d = np.atleast_2d(np.asarray(distances, dtype=np.float64))
        if d.shape[1] != self.coef_.shape[0]:
            raise InputError(f"distances have {d.shape[1]} concept columns, the calibrator {self.coef_.shape[0]}")
        return np.asarray(self.intercept_ + self.coef_ * d)

    def log_proba(self, distances: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(log P(member), log P(not member))`` per instance and concept."""
        z = self.decision(distances)
        return log_sigmoid(z), log_sigmoid(-z)

    def proba(self, distances: npt.ArrayLike) -> FloatArray:
        return np.asarray(np.exp(self.log_proba(distances)[0]))


class ConceptDetector:
    """Features -> calibrated membership probabilities for one family of concepts (nouns, adjectives,
    verbs or spatial relations): :class:`FeatureScaler` -> :class:`PrototypeSet` -> :class:`LogisticCalibrator`.

    Parameters
    ----------
    normalisation : how features are normalised on the training set (default ``"minmax"``: onto [-1, 1]).
    clip : clipping of normalised features (see :class:`FeatureScaler`, default 2.0).
    mu_high, mu_low, sigma2_high, min_relevant, one_sided, blocks, sigma2_zero, standardise : prototype options (see
        :class:`PrototypeSet`).
    l2 : calibrator slope penalty.
    shared_calibration : one logistic law for the whole family (see :class:`LogisticCalibrator`).
    calibration_folds : the calibrator is fitted on out-of-fold distances (prototypes refitted without the
        fold; scikit-learn's shuffled ``KFold``), so that the probabilities are honest for unseen instances;
        ``0`` or ``1`` fits on the in-sample distances instead. Default 5.
    seed : ``random_state`` of the fold assignment (default 0).
    """

    def __init__(
        self,
        normalisation: str = "minmax",
        clip: float | None = 2.0,
        mu_high: float = 0.1,
        mu_low: float = -0.1,
        sigma2_high: float = 0.055,
        min_relevant: int = 1,
        one_sided: bool = False,
        blocks: Sequence[Sequence[int]] | None = None,
        sigma2_zero: float | None = None,
        standardise: bool = False,
        l2: float = 0.01,
        shared_calibration: bool = False,
        calibration_folds: int = 5,
        seed: int = 0,
    ) -> None:
        self.normalisation = normalisation
        self.clip = clip
        self.mu_high = mu_high
        self.mu_low = mu_low
        self.sigma2_high = sigma2_high
        self.min_relevant = min_relevant
        self.one_sided = one_sided
        self.blocks = blocks
        self.sigma2_zero = sigma2_zero
        self.standardise = bool(standardise)
        self.l2 = l2
        self.shared_calibration = bool(shared_calibration)
        self.calibration_folds = int(calibration_folds)
        self.seed = int(seed)

    def _prototypes(self) -> PrototypeSet:
        return PrototypeSet(
            self.mu_high,
            self.mu_low,
            self.sigma2_high,
            self.min_relevant,
            self.one_sided,
            self.blocks,
            self.sigma2_zero,
            self.standardise,
        )

    def fit(
        self,
        X: npt.ArrayLike,
        membership: npt.ArrayLike,
        concepts: Sequence[str],
        known: npt.ArrayLike | None = None,
        calibration_membership: npt.ArrayLike | None = None,
    ) -> ConceptDetector:
        """Prototypes from the members of each concept; the calibration on the instances whose membership is
        ``known`` ((n, C) booleans, default all), with the labels ``calibration_membership`` ((n, C) booleans,
        default ``membership``): the prototypes may be made from a concept's typical instances while every
        instance that is (or is not) a member teaches where membership ends."""
        x = np.asarray(X, dtype=np.float64)
        member = np.asarray(membership, dtype=bool)
        calib = member if calibration_membership is None else np.asarray(calibration_membership, dtype=bool)
        if calib.shape != member.shape:
            raise InputError(f"calibration_membership must have the shape {member.shape}, got {calib.shape}")
        self.scaler_ = FeatureScaler(self.normalisation, self.clip).fit(x)
        self.prototypes_ = self._prototypes().fit(self.scaler_.transform(x), member, concepts)
        self.concepts_: tuple[str, ...] = tuple(concepts)
        dist = self.prototypes_.distances(self.scaler_.transform(x))
        if self.calibration_folds >= 2:
            dist = self._out_of_fold(x, member, dist)
        self.calibrator_ = LogisticCalibrator(self.l2, shared=self.shared_calibration).fit(dist, calib, known)
        return self

    def _out_of_fold(self, x: FloatArray, member: npt.NDArray[np.bool_], full: FloatArray) -> FloatArray:
        n = x.shape[0]
        k = min(self.calibration_folds, n)
        out = full.copy()
        for train, test in KFold(n_splits=k, shuffle=True, random_state=self.seed).split(x):
            has = member[train].any(axis=0)
            scaler = FeatureScaler(self.normalisation, self.clip).fit(x[train])
            names = [c for c, h in zip(self.concepts_, has, strict=True) if h]
            protos = self._prototypes().fit(scaler.transform(x[train]), member[train][:, has], names)
            out[np.ix_(test, has)] = protos.distances(scaler.transform(x[test]))
        return out

    def distances(self, X: npt.ArrayLike) -> FloatArray:
        if not hasattr(self, "prototypes_"):
            raise ModelError("ConceptDetector is not fitted; call fit(features, membership, concepts) first")
        return self.prototypes_.distances(self.scaler_.transform(np.atleast_2d(np.asarray(X, dtype=np.float64))))

    def log_proba(self, X: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(log P(member), log P(not member))``, each (n, C)."""
        return self.calibrator_.log_proba(self.distances(X))
