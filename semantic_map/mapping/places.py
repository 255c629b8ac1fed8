"""Place classification: the second naive-Bayes layer, over the concepts of a place's groups (seed 001).

The evidence of a place is a count vector over the place model's features (concepts):
  - a CLASSIFIED group counts its concept once;
  - a MULTIPLE group counts each accepted concept (``MultipleEvidence.EACH``, the default), only its best
    accepted concept (BEST) or nothing (NONE);
  - a NOT_CLASSIFIED group counts nothing.
Concepts the place model does not know are ignored. The place type is then ``places.decide(counts)``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from ..records import Outcome, PlaceEstimate
from .params import MapParams, MultipleEvidence
from .protocols import ConceptModelLike, DecisionLike

__all__ = ["classify_place", "place_concept_counts", "place_evidence"]


def place_concept_counts(
    decisions: Iterable[DecisionLike], feature_names: Sequence[str], params: MapParams | None = None
) -> np.ndarray:
    """Concept counts over ``feature_names`` (the place model's features) from groups' decisions, with
    ``params.multiple_evidence`` deciding what a MULTIPLE group counts (see the module docstring)."""
    mode = (params if params is not None else MapParams()).multiple_evidence
    index = {name: k for k, name in enumerate(feature_names)}
    x = np.zeros(len(index))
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


def place_evidence(
    decisions: Iterable[DecisionLike], place_model: ConceptModelLike, mode: MultipleEvidence = MultipleEvidence.EACH
) -> np.ndarray:
    """Concept counts of a place for ``place_model`` from its groups' decisions."""
    return place_concept_counts(decisions, place_model.feature_names_, MapParams(multiple_evidence=mode))


def classify_place(
    place_id: int,
    groups: Iterable[int],
    decisions: Iterable[DecisionLike],
    place_model: ConceptModelLike,
    mode: MultipleEvidence = MultipleEvidence.EACH,
    rule: Any = None,
) -> PlaceEstimate:
    """The :class:`PlaceEstimate` of one place from its groups' decisions; ``rule`` (a model bundle's
    ``place_rule``) decides instead of ``place_model.decide`` when given."""
    counts = place_evidence(decisions, place_model, mode)
    d = place_model.decide(counts) if rule is None else rule.decide(place_model, counts)
    return PlaceEstimate(
        id=place_id,
        type=d.label,
        outcome=d.outcome,
        accepted=tuple(d.accepted),
        posterior={k: float(v) for k, v in d.posterior.items()},
        groups=tuple(groups),
    )
