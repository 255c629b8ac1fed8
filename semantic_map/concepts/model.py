"""One-vs-rest naive-Bayes concept models (seed 001, eq. 1 and Fig. 2).

One binary model per class c: P(c, o_1..o_n) = P(c) Π P(o_i | c), trained on positive exemplars (of c)
against all other exemplars. The same estimator serves both layers: groups from object types, and
places from group concepts.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum, StrEnum
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.base import BaseEstimator
from sklearn.exceptions import NotFittedError
from sklearn.utils import check_array

from ..errors import InputError, ModelError, UnknownLabelError
from ..records import Outcome
from ..vocabulary import nearest
from .likelihood import DEFAULT_DELTA, DEFAULT_LAMBDA, OccurrenceMode, likelihood, smoothed_ratio
from .selection import ConstraintPositives, constrain, constraint_candidates, distinctive

__all__ = ["ConceptModel", "Decision", "NotFittedModelError", "OccurrenceMode"]


def _check_choice(name: str, value: str, choices: type[StrEnum]) -> None:
    """Raise InputError naming ``value`` and the valid choices unless it is one of ``choices``."""
    try:
        choices(value)
    except ValueError as exc:
        valid = ", ".join(m.value for m in choices)
        raise InputError(f"{name} {value!r} unknown; use one of {valid}") from exc


class NotFittedModelError(ModelError, NotFittedError):
    """A :class:`ConceptModel` used before :meth:`~ConceptModel.fit` (also scikit-learn's NotFittedError)."""


def _count_matrix(X: ArrayLike, n_features: int | None = None) -> NDArray[np.float64]:
    """``X`` as a finite, dense (n_exemplars ≥ 1, n_features) float matrix, or InputError saying what it is."""
    try:
        counts = check_array(X, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"X must be a dense (n_exemplars, n_features) matrix of finite counts: {exc}") from exc
    if n_features is not None and counts.shape[1] != n_features:
        raise InputError(
            f"X has {counts.shape[1]} features, but ConceptModel is expecting {n_features} features as input"
        )
    return np.asarray(counts)


def _labels(y: Sequence[str | None]) -> list[str | None]:
    """``y`` as a list of class names (``None``: an exemplar of no class); other labels are read as text."""
    if isinstance(y, str) or np.ndim(np.asarray(y, dtype=object)) != 1:
        raise InputError(f"y should be a 1d array of class names (or None) per exemplar, got {type(y).__name__}")
    return [None if label is None else str(label) for label in y]


@dataclass(frozen=True)
class Decision:
    """The outcome of one classification: the classes accepted and every posterior P(c=1 | x)."""

    outcome: Outcome
    accepted: tuple[str, ...]
    label: str | None
    posterior: dict[str, float]


class ConceptModel(BaseEstimator):
    """One-vs-rest naive-Bayes concept models with the 1 − exp(−λx) likelihood, a scikit-learn estimator.

    The hyperparameters are stored as given and checked by :meth:`fit`; ``clone``, ``get_params`` /
    ``set_params``, ``GridSearchCV`` and ``cross_val_score`` work (e.g. with ``GroupKFold``, groups = place
    ids). Not a ``ClassifierMixin``: a decision may accept no class or several, and an exemplar may belong
    to no class (``y`` = ``None``), so :meth:`score` is the protocol's own "decided right" share, not
    accuracy over a label set.

    Parameters
    ----------
    lam : λ of f(x) = 1 − exp(−λx); ln 4 gives f(0.5) = 0.5.
    delta : δ of x = (n + δ)/(N + 2δ).
    kappa : distinctiveness threshold κ: an entry is kept only if |P(o=1|c=1) − P(o=1|c=0)| ≥ κ.
    constrained : apply the constraint Σ P(o_i=1|c=1) ≥ Σ P(o_i=1|c=0) (the constrained model).
    constraint_positives : which positive entries the constrained model keeps (see
        :class:`~semantic_map.concepts.selection.ConstraintPositives`); ignored when ``constrained`` is False.
    occurrence_mode : see :class:`OccurrenceMode`.
    prior : P(c=1) for every class; ``None`` uses the smoothed exemplar frequency (n_t + δ)/(n + 2δ).
    acceptance : a class is accepted when P(c=1 | x) ≥ ``acceptance``.
    classes : the classes, in order; ``None`` takes the distinct labels of ``y`` in sorted order. Give the
        vocabulary's when cross-validating, so that every fold's model knows every class.
    feature_names : the name of each column of ``X``; ``None`` names them ``x0``, ``x1``, ...
    """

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
        """The hyperparameters a model file stores: :meth:`get_params` without the vocabularies (stored
        beside them as the fitted ``classes_`` and ``feature_names_``), choices as plain strings."""
        params = self.get_params()
        del params["classes"], params["feature_names"]
        return {k: v.value if isinstance(v, Enum) else v for k, v in params.items()}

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

    # -- training ----------------------------------------------------------------------------------
    def fit(
        self,
        X: ArrayLike,
        y: Sequence[str | None],
        *,
        classes: Sequence[str] | None = None,
        feature_names: Sequence[str] | None = None,
    ) -> ConceptModel:
        """Learn every class's model from exemplars; returns ``self``.

        ``X[e, i]`` counts the occurrences of feature i in exemplar e; ``y[e]`` is the exemplar's class or
        ``None`` (an exemplar of no class: negative for all). Each class is trained on its exemplars
        against all other exemplars. ``classes`` and ``feature_names`` given here take the place of the
        constructor's (the hyperparameters are not changed).
        """
        self._check_params()
        counts = _count_matrix(X)
        labels = _labels(y)
        classes = classes if classes is not None else self.classes
        feature_names = feature_names if feature_names is not None else self.feature_names
        if feature_names is None:
            feature_names = tuple(f"x{i}" for i in range(counts.shape[1]))
        if classes is None:
            classes = tuple(sorted({label for label in labels if label is not None}))
        if counts.shape[1] != len(feature_names):
            raise InputError(
                f"X must be (n_exemplars, {len(feature_names)}) counts, got shape {counts.shape}"
            )
        if counts.shape[0] != len(labels):
            raise InputError(f"X has {counts.shape[0]} exemplars but y has {len(labels)} labels")
        if not classes:
            raise InputError("fit needs at least one class; give classes or label some exemplars")
        if np.any(counts < 0):
            raise InputError(
                "Negative values in data passed to ConceptModel.fit; X must hold non-negative occurrence counts"
            )
        classes = tuple(classes)
        index = {c: k for k, c in enumerate(classes)}
        membership = np.zeros((len(classes), counts.shape[0]), dtype=bool)
        for e, label in enumerate(labels):
            if label is None:
                continue
            if label not in index:
                raise UnknownLabelError(label, "class", nearest(label, classes))
            membership[index[label], e] = True
        self._set_statistics(
            classes,
            tuple(feature_names),
            count_pos=membership.astype(np.float64) @ counts,
            count_neg=(~membership).astype(np.float64) @ counts,
            n_pos=membership.sum(axis=1).astype(np.float64),
            n_neg=(~membership).sum(axis=1).astype(np.float64),
        )
        return self

    def __sklearn_tags__(self) -> Any:
        tags = super().__sklearn_tags__()
        tags.input_tags.positive_only = True
        tags.target_tags.required = True
        return tags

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
        """Derive every learned table from the sufficient statistics (also used when loading a file)."""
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
    def __sklearn_is_fitted__(self) -> bool:
        return hasattr(self, "kept_")

    def _check_fitted(self) -> None:
        if not self.__sklearn_is_fitted__():
            raise NotFittedModelError("this ConceptModel is not fitted; call fit() or load a model file first")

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

    def predict(self, X: ArrayLike) -> NDArray[np.object_]:
        """The decided class of each count vector (an object array): the one accepted class, or ``None``
        when no class or several are accepted."""
        self._check_fitted()
        post = self.posterior(_count_matrix(X, self.n_features_in_))
        return np.array([self.decision_from_posterior(row).label for row in post], dtype=object)

    def score(self, X: ArrayLike, y: Sequence[str | None], sample_weight: ArrayLike | None = None) -> float:
        """The share of exemplars decided right (weighted by ``sample_weight``, default 1 each).

        An exemplar of class c is decided right when c is the only class accepted (the protocol's
        "correct"); an exemplar of no class (``None``: a free-standing object) when no class is accepted.
        Several accepted classes are never right. With ``sample_weight`` = objects per exemplar (row sums
        of ``X``) on a place's true groups this is Table II/III's "correct + free-standing left alone" share
        of its objects, under a perfect clustering.
        """
        self._check_fitted()
        labels = _labels(y)
        counts = _count_matrix(X, self.n_features_in_)
        if counts.shape[0] != len(labels):
            raise InputError(f"X has {counts.shape[0]} exemplars but y has {len(labels)} labels")
        post = self.posterior(counts)
        right = np.zeros(len(labels))
        for e, (row, label) in enumerate(zip(post, labels, strict=True)):
            decision = self.decision_from_posterior(row)
            if label is None:
                right[e] = decision.outcome is Outcome.NOT_CLASSIFIED
            else:
                right[e] = decision.label == label
        weight = np.ones(len(labels)) if sample_weight is None else np.asarray(sample_weight, dtype=np.float64)
        if weight.shape != right.shape or np.any(weight < 0) or not weight.sum() > 0:
            raise InputError(
                f"sample_weight must be {len(labels)} non-negative weights with a positive sum, got {weight!r}"
            )
        return float(right @ weight / weight.sum())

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
    def from_dict(cls, doc: Mapping[str, Any]) -> ConceptModel:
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
