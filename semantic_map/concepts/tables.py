"""A fitted concept model's tables and inference in plain numpy: what a loaded model file is.

:class:`ConceptTables` holds the hyperparameters, the sufficient statistics and every table derived from
them, and answers log-posteriors and decisions. The scikit-learn estimator
:class:`~semantic_map.concepts.model.ConceptModel` is a ``ConceptTables`` that can also ``fit``; loading
a model file builds plain ``ConceptTables``, so mapping with a saved model (e.g. a bag replay) never
imports scikit-learn.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum, StrEnum
from typing import Any, ClassVar, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError, ModelError, UnknownLabelError
from ..records import Outcome
from ..vocabulary import nearest
from .likelihood import DEFAULT_DELTA, DEFAULT_LAMBDA, OccurrenceMode, likelihood, smoothed_ratio
from .selection import ConstraintPositives, constrain, constraint_candidates, distinctive

__all__ = ["HYPERPARAMETERS", "ConceptTables", "Decision"]

# The constructor's parameters a model file stores (the vocabularies ``classes`` and ``feature_names`` are
# stored beside them as the fitted ``classes_`` and ``feature_names_``).
HYPERPARAMETERS = ("acceptance", "constrained", "constraint_positives", "delta", "kappa", "lam",
                   "occurrence_mode", "prior")  # fmt: skip


def _check_choice(name: str, value: str, choices: type[StrEnum]) -> None:
    """Raise InputError naming ``value`` and the valid choices unless it is one of ``choices``."""
    try:
        choices(value)
    except ValueError as exc:
        valid = ", ".join(m.value for m in choices)
        raise InputError(f"{name} {value!r} unknown; use one of {valid}") from exc


@dataclass(frozen=True)
class Decision:
    """The outcome of one classification: the classes accepted and every posterior P(c=1 | x)."""

    outcome: Outcome
    accepted: tuple[str, ...]
    label: str | None
    posterior: dict[str, float]


class ConceptTables:
    """One-vs-rest naive-Bayes concept models with the 1 − exp(−λx) likelihood: tables and inference.

    The parameters are :class:`~semantic_map.concepts.model.ConceptModel`'s (see there); the tables come
    from :meth:`from_dict` (a model file's layer) or from ``ConceptModel.fit``.
    """

    # raised by inference before the tables exist (ConceptModel raises scikit-learn's NotFittedError kind)
    _not_fitted_error: ClassVar[type[Exception]] = ModelError

    def __init__(
        self,
        *,
        lam: float = DEFAULT_LAMBDA,
        delta: float = DEFAULT_DELTA,
        kappa: float = 0.1,
        constrained: bool = True,
        constraint_positives: ConstraintPositives | str = ConstraintPositives.ALL.value,
        occurrence_mode: OccurrenceMode | str = OccurrenceMode.POISSON.value,
        prior: float | None = None,
        acceptance: float = 0.5,
        classes: Sequence[str] | None = None,
        feature_names: Sequence[str] | None = None,
    ) -> None:
        self.lam = lam
        self.delta = delta
        self.kappa = kappa
        self.constrained = constrained
        self.constraint_positives = constraint_positives
        self.occurrence_mode = occurrence_mode
        self.prior = prior
        self.acceptance = acceptance
        self.classes = classes
        self.feature_names = feature_names

    # -- hyperparameters ---------------------------------------------------------------------------
    def hyperparameters(self) -> dict[str, Any]:
        """The hyperparameters a model file stores (:data:`HYPERPARAMETERS`), choices as plain strings."""
        values = {k: getattr(self, k) for k in HYPERPARAMETERS}
        return {k: v.value if isinstance(v, Enum) else v for k, v in values.items()}

    def _check_params(self) -> None:
        if not (self.lam > 0 and math.isfinite(self.lam)):
            raise InputError(f"lam must be a positive finite number, got {self.lam!r}")
        if not (self.delta > 0):
            raise InputError(f"delta must be > 0, got {self.delta!r}")
        if not (0.0 <= self.kappa < 1.0):
            raise InputError(f"kappa must lie in [0, 1), got {self.kappa!r}")
        if self.prior is not None and not (0.0 < self.prior < 1.0):
            raise InputError(f"prior must lie in (0, 1) or be None, got {self.prior!r}")
        if not (0.0 < self.acceptance < 1.0):
            raise InputError(f"acceptance must lie in (0, 1), got {self.acceptance!r}")
        _check_choice("constraint_positives", self.constraint_positives, ConstraintPositives)
        _check_choice("occurrence_mode", self.occurrence_mode, OccurrenceMode)

    def _set_statistics(
        self,
        classes: tuple[str, ...],
        feature_names: tuple[str, ...],
        *,
        count_pos: NDArray[np.float64],
        count_neg: NDArray[np.float64],
        n_pos: NDArray[np.float64],
        n_neg: NDArray[np.float64],
    ) -> None:
        """Derive every learned table from the sufficient statistics (by fit and when loading a file)."""
        self._check_params()
        self.classes_ = classes
        self.feature_names_ = feature_names
        self.feature_index_ = {f: i for i, f in enumerate(feature_names)}
        self.n_features_in_ = len(feature_names)
        self.count_pos_ = count_pos
        self.count_neg_ = count_neg
        self.n_pos_ = n_pos
        self.n_neg_ = n_neg
        self.x_pos_ = smoothed_ratio(count_pos, n_pos[:, None], self.delta)
        self.x_neg_ = smoothed_ratio(count_neg, n_neg[:, None], self.delta)
        self.p_pos_ = likelihood(self.x_pos_, self.lam)  # P(o_i=1 | c=1)
        self.p_neg_ = likelihood(self.x_neg_, self.lam)  # P(o_i=1 | c=0)
        kept = distinctive(self.p_pos_, self.p_neg_, self.kappa)
        if self.constrained:
            candidates = constraint_candidates(self.p_pos_, self.p_neg_, kept, self.constraint_positives)
            kept = constrain(self.p_pos_, self.p_neg_, candidates)
        self.kept_ = kept
        if self.prior is None:
            prior = smoothed_ratio(n_pos, n_pos + n_neg, self.delta)
        else:
            prior = np.full(len(classes), float(self.prior))
        self.prior_ = prior
        self.log_prior_pos_ = np.log(prior)
        self.log_prior_neg_ = np.log1p(-prior)
        self._precompute()

    def _precompute(self) -> None:
        mode = OccurrenceMode(self.occurrence_mode)
        k = self.kept_.astype(np.float64)
        # Log-likelihood of k = 0 (absence) and the per-occurrence slope, zero where the entry is pruned.
        self._absent_pos_ = np.where(self.kept_, np.log1p(-self.p_pos_), 0.0)
        self._absent_neg_ = np.where(self.kept_, np.log1p(-self.p_neg_), 0.0)
        if mode is OccurrenceMode.POISSON:
            self._slope_pos_ = k * np.log(self.lam * self.x_pos_)
            self._slope_neg_ = k * np.log(self.lam * self.x_neg_)
        else:
            self._slope_pos_ = k * np.log(self.p_pos_)
            self._slope_neg_ = k * np.log(self.p_neg_)
        self._mode_ = mode
        base_pos = self.log_prior_pos_ + self._absent_pos_.sum(axis=1)
        base_neg = self.log_prior_neg_ + self._absent_neg_.sum(axis=1)
        self._base_pos_ = base_pos
        self._base_neg_ = base_neg
        self.log_posterior_empty_ = base_pos - np.logaddexp(base_pos, base_neg)

    # -- inference ---------------------------------------------------------------------------------
    def _check_fitted(self) -> None:
        if not hasattr(self, "kept_"):
            raise self._not_fitted_error(
                f"this {type(self).__name__} is not fitted; call fit() or load a model file first"
            )

    def counts(self, labels: Iterable[str]) -> NDArray[np.float64]:
        """The count vector over ``feature_names_`` of a bag of labels."""
        self._check_fitted()
        x = np.zeros(len(self.feature_names_))
        for label in labels:
            i = self.feature_index_.get(label)
            if i is None:
                raise UnknownLabelError(label, "feature", nearest(label, self.feature_names_))
            x[i] += 1.0
        return x

    def log_joint(self, X: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """log P(c=1, x) and log P(c=0, x) per class: arrays shaped (..., n_classes)."""
        self._check_fitted()
        k = np.asarray(X, dtype=np.float64)
        if k.shape[-1] != len(self.feature_names_):
            raise InputError(f"count vectors must have {len(self.feature_names_)} entries, got {k.shape}")
        if self._mode_ is OccurrenceMode.PRESENCE:
            k = (k > 0).astype(np.float64)
        present = (k > 0).astype(np.float64)
        # For k ≥ 1 the absence term is replaced by the occurrence term.
        pos = self._base_pos_ + k @ self._slope_pos_.T - present @ self._absent_pos_.T
        neg = self._base_neg_ + k @ self._slope_neg_.T - present @ self._absent_neg_.T
        if self._mode_ is OccurrenceMode.POISSON:
            # Poisson: log P(k) = k log(λx) − λx − log k!; log(1 − f(x)) = −λx is the absence term kept.
            pos = pos + present @ self._absent_pos_.T
            neg = neg + present @ self._absent_neg_.T
        return pos, neg

    def log_posterior(self, X: ArrayLike) -> NDArray[np.float64]:
        """log P(c=1 | x) per class, by Bayes' rule in log space."""
        pos, neg = self.log_joint(X)
        return pos - np.logaddexp(pos, neg)

    def posterior(self, X: ArrayLike) -> NDArray[np.float64]:
        """P(c=1 | x) per class."""
        return np.exp(self.log_posterior(X))

    def decide(self, x: ArrayLike) -> Decision:
        """Accepted classes (P(c=1|x) ≥ acceptance, best first) and the outcome for one count vector."""
        post = self.posterior(np.asarray(x, dtype=np.float64).reshape(-1))
        return self.decision_from_posterior(post)

    def decision_from_posterior(self, post: NDArray[np.float64]) -> Decision:
        order = np.argsort(-post, kind="stable")
        accepted = tuple(self.classes_[k] for k in order if post[k] >= self.acceptance)
        if len(accepted) == 1:
            outcome, label = Outcome.CLASSIFIED, accepted[0]
        elif accepted:
            outcome, label = Outcome.MULTIPLE, None
        else:
            outcome, label = Outcome.NOT_CLASSIFIED, None
        return Decision(outcome, accepted, label, {c: float(p) for c, p in zip(self.classes_, post, strict=True)})

    def best_class(self, x: ArrayLike) -> str | None:
        """The MAP class among those whose posterior the evidence raises above the empty-evidence one.

        ``None`` when the evidence raises no class (e.g. a free-standing object's type).
        """
        logp = self.log_posterior(np.asarray(x, dtype=np.float64).reshape(-1))
        raised = logp > self.log_posterior_empty_ + 1e-12
        if not raised.any():
            return None
        return self.classes_[int(np.argmax(np.where(raised, logp, -np.inf)))]

    # -- persistence -------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Hyperparameters and sufficient statistics (every learned table derives from them)."""
        self._check_fitted()
        return {
            "hyperparameters": self.hyperparameters(),
            "classes": list(self.classes_),
            "features": list(self.feature_names_),
            "n_pos": [int(v) for v in self.n_pos_],
            "n_neg": [int(v) for v in self.n_neg_],
            "count_pos": [[int(v) for v in row] for row in self.count_pos_],
            "count_neg": [[int(v) for v in row] for row in self.count_neg_],
        }

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> Self:
        """Rebuild a fitted model from :meth:`to_dict` output (raises KeyError/ValueError on bad input)."""
        hp = dict(doc["hyperparameters"])
        # Files written before the parameter existed kept only the distinctive positive entries.
        hp.setdefault("constraint_positives", ConstraintPositives.DISTINCTIVE.value)
        model = cls(**hp)
        classes = tuple(str(c) for c in doc["classes"])
        features = tuple(str(f) for f in doc["features"])
        count_pos = np.asarray(doc["count_pos"], dtype=np.float64)
        count_neg = np.asarray(doc["count_neg"], dtype=np.float64)
        n_pos = np.asarray(doc["n_pos"], dtype=np.float64)
        n_neg = np.asarray(doc["n_neg"], dtype=np.float64)
        shape = (len(classes), len(features))
        if count_pos.shape != shape or count_neg.shape != shape:
            raise ValueError(f"count tables must be {shape}, got {count_pos.shape} and {count_neg.shape}")
        if n_pos.shape != (len(classes),) or n_neg.shape != (len(classes),):
            raise ValueError(f"n_pos/n_neg must have {len(classes)} entries")
        model._set_statistics(
            classes, features, count_pos=count_pos, count_neg=count_neg, n_pos=n_pos, n_neg=n_neg
        )
        return model
