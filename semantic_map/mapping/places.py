"""Place classification: the second naive-Bayes layer, over the concepts of a place's groups (seed 001).

The evidence of a place is a count vector over the place model's features (concepts):
  - a CLASSIFIED group counts its concept once;
  - a MULTIPLE group counts each accepted concept (``MultipleEvidence.EACH``, the default), only its best
    accepted concept (BEST) or nothing (NONE);
  - a NOT_CLASSIFIED group counts nothing.
Concepts the place model does not know are ignored. The place type is then ``places.decide(counts)``.

Telling evidence. With ``telling`` (concept -> its telling types, a place rule's; see
``semantic_map.concepts.place_rule``) a group counts toward a concept only if it holds one of that
concept's telling types: five knives, a bowl of fruit with bottles or a pile of cushions, accepted as a
counter-run or a lounge by small differences of rates, are no room evidence. A MULTIPLE group counts, under
BEST, its best accepted concept it holds a telling type of. A concept without telling types counts no group.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from ..errors import InputError
from ..records import Outcome, PlaceEstimate
from .params import MapParams, MultipleEvidence
from .protocols import ConceptModelLike, DecisionLike

__all__ = ["classify_place", "holds_telling", "place_concept_counts", "place_evidence"]


def holds_telling(concept: str, labels: Iterable[str], telling: Mapping[str, Collection[str]]) -> bool:
    """Whether a group of object types ``labels`` holds a telling type of ``concept``."""
    types = telling.get(concept, ())
    return any(label in types for label in labels)


def place_concept_counts(
    decisions: Iterable[DecisionLike],
    feature_names: Sequence[str],
    params: MapParams | None = None,
    members: Iterable[Collection[str]] | None = None,
    telling: Mapping[str, Collection[str]] | None = None,
) -> np.ndarray:
    """Concept counts over ``feature_names`` (the place model's features) from groups' decisions, with
    ``params.multiple_evidence`` deciding what a MULTIPLE group counts; with ``telling``, ``members`` gives
    each group's object types (in the order of ``decisions``) and a group counts toward a concept only if
    it holds a telling type of it (see the module docstring)."""
    mode = (params if params is not None else MapParams()).multiple_evidence
    index = {name: k for k, name in enumerate(feature_names)}
    x = np.zeros(len(index))
    decisions = list(decisions)
    if telling:
        if members is None:
            raise InputError("telling evidence needs each group's member types; pass members= (one list of "
                             "object types per decision)")
        groups = [tuple(m) for m in members]
        if len(groups) != len(decisions):
            raise InputError(f"{len(decisions)} group decisions but {len(groups)} member lists; give one list "
                             "of object types per decision, in the same order")
    for i, d in enumerate(decisions):
        if d.outcome is Outcome.CLASSIFIED:
            names: tuple[str, ...] = (d.label,) if d.label is not None else ()
        elif d.outcome is Outcome.MULTIPLE:
            names = tuple(d.accepted) if mode is not MultipleEvidence.NONE else ()
        else:
            names = ()
        if telling:
            names = tuple(c for c in names if holds_telling(c, groups[i], telling))
        if d.outcome is Outcome.MULTIPLE and mode is MultipleEvidence.BEST:
            names = names[:1]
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
    members: Iterable[Collection[str]] | None = None,
) -> PlaceEstimate:
    """The :class:`PlaceEstimate` of one place from its groups' decisions; ``rule`` (a model bundle's
    ``place_rule``) decides instead of ``place_model.decide`` when given, and a rule with telling evidence
    (``rule.telling``) needs ``members``, each group's object types."""
    telling = getattr(rule, "telling", None)
    counts = place_concept_counts(decisions, place_model.feature_names_, MapParams(multiple_evidence=mode),
                                  members, telling)
    d = place_model.decide(counts) if rule is None else rule.decide(place_model, counts)
    return PlaceEstimate(
        id=place_id,
        type=d.label,
        outcome=d.outcome,
        accepted=tuple(d.accepted),
        posterior={k: float(v) for k, v in d.posterior.items()},
        groups=tuple(groups),
    )
