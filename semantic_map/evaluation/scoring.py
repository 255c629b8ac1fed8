"""Scoring rules of the office/kitchen protocol (docs/protocols.md), independent of how groups were made.

Per object o with true group G (a free-standing object's true group is itself alone) and predicted group C:

- Table I: C and G *match* when G holds the most members of C and C holds the most members of G (mutual
  majority, ties broken by the smaller id: predicted groups by their number; among true groups, a group of
  the file before a free-standing object, then ids in :func:`~semantic_map.records.id_order_key`'s order —
  integers numerically, then strings by code point). **singleton**: C = {o} while G has other members; **correct**:
  C and G match; **fused or broken**: anything else.
- Tables II/III, from C's outcome: **not classified**; **multiple acceptable** when several concepts are
  accepted and o's true concept is among them; **correct** when exactly one is accepted and it is o's true
  concept; **incorrect** otherwise (a free-standing object in a classified group is incorrect).
- Table IV, per place: correct when exactly one place type is accepted and it is the true one.

Tables I–III need true groups: a place none of whose objects has a group (``"group": null`` everywhere, as
in files annotated with labels only) has no truth to score them against, so its objects are left out of
Tables I–III (:func:`has_truth_groups`); Table IV scores every place.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from collections.abc import Callable, Hashable, Mapping, Sequence
from enum import StrEnum
from typing import Any, TypeVar

from ..concepts import Decision
from ..records import LabelledPlace, ObjectId, Outcome, id_order_key

__all__ = [
    "ClusterCase",
    "ConceptCase",
    "cluster_cases",
    "concept_case",
    "count_cases",
    "has_truth_groups",
    "true_groups",
]


class ClusterCase(StrEnum):
    SINGLETON = "singleton"
    FUSED_OR_BROKEN = "fused_or_broken"
    CORRECT = "correct"


class ConceptCase(StrEnum):
    INCORRECT = "incorrect"
    NOT_CLASSIFIED = "not_classified"
    MULTIPLE_ACCEPTABLE = "multiple_acceptable"
    CORRECT = "correct"


TrueKey = tuple[int, ObjectId]  # (0, group id) for a true group, (1, object id) for a free-standing object
K = TypeVar("K", bound=Hashable)
V = TypeVar("V", bound=Hashable)


def has_truth_groups(place: LabelledPlace) -> bool:
    """Whether Tables I–III can be scored on ``place``: at least one of its objects has a true group."""
    return any(o.group is not None for o in place.objects)


def true_groups(place: LabelledPlace) -> dict[ObjectId, TrueKey]:
    """Each object's true group key; a free-standing object is a group of its own."""
    return {o.id: ((0, o.group) if o.group is not None else (1, o.id)) for o in place.objects}


def true_key_order(key: TrueKey) -> tuple[int, tuple[int, int, str]]:
    """The order of true group keys: groups before free-standing objects, then by id (id_order_key)."""
    return (key[0], id_order_key(key[1]))


def _majority(overlaps: Mapping[K, Counter[V]], order: Callable[[V], Any]) -> dict[K, V]:
    """For each group, the group of the other side holding most of its members (ties: the first in ``order``)."""
    out: dict[K, V] = {}
    for key, counter in overlaps.items():
        best = max(counter.values())
        out[key] = min((k for k, n in counter.items() if n == best), key=order)
    return out


def _predicted_order(group: int) -> int:
    return group


def cluster_cases(place: LabelledPlace, predicted: Mapping[ObjectId, int]) -> dict[ObjectId, ClusterCase]:
    """Table I case per object of ``place``, given each object's predicted group id."""
    truth = true_groups(place)
    missing = [o.id for o in place.objects if o.id not in predicted]
    if missing:
        raise KeyError(f"objects {missing[:5]} of place {place.place_id} have no predicted group")
    t_members: dict[TrueKey, list[ObjectId]] = defaultdict(list)
    p_members: dict[int, list[ObjectId]] = defaultdict(list)
    for o in place.objects:
        t_members[truth[o.id]].append(o.id)
        p_members[predicted[o.id]].append(o.id)
    true_of_pred = _majority({c: Counter(truth[i] for i in ids) for c, ids in p_members.items()}, true_key_order)
    pred_of_true = _majority({g: Counter(predicted[i] for i in ids) for g, ids in t_members.items()},
                             _predicted_order)
    cases: dict[ObjectId, ClusterCase] = {}
    for o in place.objects:
        g, c = truth[o.id], predicted[o.id]
        if len(p_members[c]) == 1 and len(t_members[g]) > 1:
            cases[o.id] = ClusterCase.SINGLETON
        elif true_of_pred[c] == g and pred_of_true[g] == c:
            cases[o.id] = ClusterCase.CORRECT
        else:
            cases[o.id] = ClusterCase.FUSED_OR_BROKEN
    return cases


def concept_case(decision: Decision, true_concept: str | None) -> ConceptCase:
    """Tables II/III case of one object from its predicted group's decision."""
    if decision.outcome is Outcome.NOT_CLASSIFIED:
        return ConceptCase.NOT_CLASSIFIED
    if decision.outcome is Outcome.MULTIPLE:
        if true_concept is not None and true_concept in decision.accepted:
            return ConceptCase.MULTIPLE_ACCEPTABLE
        return ConceptCase.INCORRECT
    return ConceptCase.CORRECT if decision.label == true_concept else ConceptCase.INCORRECT


def count_cases(cases: Sequence[StrEnum], keys: Sequence[str]) -> dict[str, int]:
    c = Counter(str(x) for x in cases)
    return {k: int(c.get(k, 0)) for k in keys}
