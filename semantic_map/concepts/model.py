"""One-vs-rest naive-Bayes concept models (seed 001, eq. 1 and Fig. 2), the scikit-learn estimator.

One binary model per class c: P(c, o_1..o_n) = P(c) Π P(o_i | c), trained on positive exemplars (of c)
against all other exemplars. The same estimator serves both layers: groups from object types, and
places from group concepts. The tables and the inference are :class:`~semantic_map.concepts.tables.ConceptTables`'
(plain numpy, what a loaded model file is); this module adds fitting, scoring and scikit-learn's contract.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.base import BaseEstimator
from sklearn.exceptions import NotFittedError
from sklearn.utils import check_array

from ..errors import InputError, ModelError, UnknownLabelError
from ..records import Outcome
from ..vocabulary import nearest
from .likelihood import OccurrenceMode
from .tables import ConceptTables, Decision

__all__ = ["ConceptModel", "Decision", "NotFittedModelError", "OccurrenceMode"]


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


class ConceptModel(ConceptTables, BaseEstimator):
    """One-vs-rest naive-Bayes concept models with the 1 − exp(−λx) likelihood, a scikit-learn estimator.

    The hyperparameters are stored as given and checked by :meth:`fit`; ``clone``, ``get_params`` /
    ``set_params``, ``GridSearchCV`` and ``cross_val_score`` work (e.g. with ``GroupKFold``, groups = place
    ids). Not a ``ClassifierMixin``: a decision may accept no class or several, and an exemplar may belong
    to no class (``y`` = ``None``), so :meth:`score` is the protocol's own "decided right" share, not
    accuracy over a label set. Inference (``posterior``, ``decide``, ``best_class``, ...) is
    :class:`~semantic_map.concepts.tables.ConceptTables`'.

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

    _not_fitted_error: ClassVar[type[Exception]] = NotFittedModelError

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

    # -- inference ---------------------------------------------------------------------------------
    def __sklearn_is_fitted__(self) -> bool:
        return hasattr(self, "kept_")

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
