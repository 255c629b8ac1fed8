"""Place classification: the second naive-Bayes layer, over the concepts of a place's groups (seed 001).

The evidence of a place is a count vector over the place model's features (concepts):
  - a CLASSIFIED group counts its concept once;
  - a MULTIPLE group counts each accepted concept (``MultipleEvidence.EACH``, the default), only its best
    accepted concept (BEST) or nothing (NONE);
  - a NOT_CLASSIFIED group counts nothing.
Concepts the place model does not know are ignored. The place type is then ``places.decide(counts)``.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from ..records import Outcome, PlaceEstimate
from .params import MultipleEvidence
from .protocols import ConceptModelLike, DecisionLike

__all__ = ["classify_place", "place_evidence"]


def place_evidence(
    decisions: Iterable[DecisionLike], place_model: ConceptModelLike, mode: MultipleEvidence = MultipleEvidence.EACH
) -> np.ndarray:
    """Concept counts of a place from its groups' decisions (see the module docstring)."""
    index = place_model.feature_index_
    x = np.zeros(len(place_model.feature_names_))
    for d in decisions:
        if d.outcome is Outcome.CLASSIFIED:
            names: tuple[str, ...] = (d.label,) if d.label is not None else ()
        elif d.outcome is Outcome.MULTIPLE:
            if mode is MultipleEvidence.EACH:
                names = tuple(d.accepted)
            elif mode is MultipleEvidence.BEST:
                names = tuple(d.accepted[:1])
            else:
                names = ()
        else:
            names = ()
        for name in names:
            k = index.get(name)
            if k is not None:
                x[k] += 1.0
    return x


def classify_place(
    place_id: int,
    groups: Iterable[int],
    decisions: Iterable[DecisionLike],
    place_model: ConceptModelLike,
    mode: MultipleEvidence = MultipleEvidence.EACH,
) -> PlaceEstimate:
    """The :class:`PlaceEstimate` of one place from its groups' decisions."""
    d = place_model.decide(place_evidence(decisions, place_model, mode))
    return PlaceEstimate(
        id=place_id,
        type=d.label,
        outcome=d.outcome,
        accepted=tuple(d.accepted),
        posterior={k: float(v) for k, v in d.posterior.items()},
        groups=tuple(groups),
    )
