"""Choosing κ by cross-validation over places: scikit-learn's ``GridSearchCV`` with a ``GroupKFold``.

The concept layer's exemplars (true groups and free-standing objects) are grouped by the place they come
from, so that a fold holds out whole places: a held-out place's groups were never seen in training, as
in the protocol's test places. Each κ of the grid is scored on the held-out places by two object-weighted
shares (each exemplar weighs its number of objects, as Tables II/III count objects):

- ``correct``: :meth:`ConceptModel.score` — objects whose exemplar is decided right (its concept the only
  one accepted; a free-standing object left without a concept);
- ``classified``: objects whose exemplar gets exactly one concept, right or wrong (Tables II/III's
  "correct + incorrect"; the gap between the variants' ``classified`` is place_models/README.md's criterion).

The search refits on ``correct``: ``best_params_["kappa"]`` is the κ with the highest mean held-out share.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.model_selection import GridSearchCV, GroupKFold

from ..errors import InputError
from ..records import LabelledPlace, Outcome
from ..vocabulary import PlacesVocabulary, load_places_vocabulary
from .model import ConceptModel
from .training import TrainParams, group_exemplars

__all__ = ["KAPPA_GRID", "KappaSearch", "classified_share", "correct_share", "grouped_exemplars", "search_kappa"]

#: The κ values place_models/README.md's sweeps covered.
KAPPA_GRID: tuple[float, ...] = (0.05, 0.1, 0.2, 0.3, 0.35, 0.4, 0.45, 0.5)


def correct_share(model: ConceptModel, X: ArrayLike, y: Sequence[str | None]) -> float:
    """Object-weighted :meth:`ConceptModel.score` (a scorer for ``GridSearchCV``)."""
    counts = np.asarray(X, dtype=np.float64)
    return model.score(counts, y, sample_weight=np.maximum(counts.sum(axis=1), 1.0))


def classified_share(model: ConceptModel, X: ArrayLike, y: Sequence[str | None]) -> float:
    """Object-weighted share of exemplars given exactly one concept (a scorer for ``GridSearchCV``)."""
    counts = np.asarray(X, dtype=np.float64)
    weight = np.maximum(counts.sum(axis=1), 1.0)
    post = model.posterior(counts)
    one = np.array([model.decision_from_posterior(row).outcome is Outcome.CLASSIFIED for row in post])
    return float(one @ weight / weight.sum())


def grouped_exemplars(
    places: Sequence[LabelledPlace], vocab: PlacesVocabulary, *, free_standing: bool = True
) -> tuple[NDArray[np.float64], list[str | None], list[str]]:
    """The concept layer's exemplars (see :func:`group_exemplars`) and the place id of each."""
    rows, labels, groups = [], [], []
    for place in places:
        X, y = group_exemplars([place], vocab, free_standing=free_standing)
        rows.append(X)
        labels.extend(y)
        groups.extend([place.place_id] * len(y))
    if not rows:
        raise InputError("no places to take exemplars from")
    return np.vstack(rows), labels, groups


@dataclass(frozen=True)
class KappaSearch:
    """The two searches (one per variant) over the same folds; ``chosen`` is the constrained one's κ."""

    constrained: GridSearchCV
    distinctiveness: GridSearchCV
    kappas: tuple[float, ...]
    n_splits: int

    @property
    def chosen(self) -> float:
        return float(self.constrained.best_params_["kappa"])

    def rows(self) -> list[dict[str, float]]:
        """Per κ: mean held-out ``correct`` and ``classified`` of both variants and the classified gap."""
        out = []
        c, d = self.constrained.cv_results_, self.distinctiveness.cv_results_
        for k, kappa in enumerate(self.kappas):
            out.append(
                {
                    "kappa": kappa,
                    "correct_constrained": float(c["mean_test_correct"][k]),
                    "correct_distinctiveness": float(d["mean_test_correct"][k]),
                    "classified_constrained": float(c["mean_test_classified"][k]),
                    "classified_distinctiveness": float(d["mean_test_classified"][k]),
                    "classified_gap": float(c["mean_test_classified"][k] - d["mean_test_classified"][k]),
                }
            )
        return out


def search_kappa(
    places: Sequence[LabelledPlace],
    params: TrainParams = TrainParams(),
    *,
    kappas: Sequence[float] = KAPPA_GRID,
    n_splits: int = 5,
    vocab: PlacesVocabulary | None = None,
) -> KappaSearch:
    """Cross-validate the concept layer's κ over the places of ``params.splits``, whole places held out.

    Every other hyperparameter is ``params``'; both variants are searched on the same ``GroupKFold`` folds.
    """
    vocab = vocab or load_places_vocabulary()
    train = [p for p in places if p.split in params.splits]
    if len(train) < n_splits or n_splits < 2:
        raise InputError(
            f"n_splits must lie in [2, {len(train)}] (the places of split {list(params.splits)}), got {n_splits}"
        )
    X, y, groups = grouped_exemplars(train, vocab, free_standing=params.free_standing_negatives)
    grid = {"kappa": [float(k) for k in kappas]}
    searches = {}
    for constrained in (True, False):
        base = ConceptModel(
            lam=params.lam,
            delta=params.delta,
            constrained=constrained,
            constraint_positives=params.constraint_positives,
            occurrence_mode=params.occurrence_mode,
            prior=params.prior,
            acceptance=params.acceptance,
            classes=vocab.concepts,
            feature_names=vocab.object_types,
        )
        search = GridSearchCV(
            base,
            grid,
            scoring={"correct": correct_share, "classified": classified_share},
            refit="correct",
            cv=GroupKFold(n_splits=n_splits),
            error_score="raise",
        )
        searches[constrained] = search.fit(X, y, groups=groups)
    return KappaSearch(searches[True], searches[False], tuple(grid["kappa"]), n_splits)
