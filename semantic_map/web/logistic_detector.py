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

__all__ = ["LogisticDetector"]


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
        return self

    def _check(self) -> None:
        if not hasattr(self, "models_"):
            raise ModelError("LogisticDetector is not fitted; call fit(features, membership, concepts) first")

    def log_proba(self, X: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(log P(member), log P(not member))``, each (n, C); the first sums to one (in probability) per row
        and group."""
        self._check()
        x = self.scaler_.transform(np.atleast_2d(np.asarray(X, dtype=np.float64)))
        lp = np.empty((x.shape[0], len(self.concepts_)))
        for g, fit in zip(self.groups_, self.models_, strict=True):
            lp[:, g] = fit.predict_log_proba(x)
        lq = np.log1p(-np.minimum(np.exp(lp), 1.0 - 1e-12))
        return lp, np.asarray(lq)

    def proba(self, X: npt.ArrayLike) -> FloatArray:
        return np.asarray(np.exp(self.log_proba(X)[0]))
