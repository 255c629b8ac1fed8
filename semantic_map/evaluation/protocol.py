"""The office/kitchen protocol of seed 001 (Tables I–IV) over a place dataset and a model file.

Each place's objects are fed one by one, in their recorded order, to the incremental clusterer (with the
clustering variant's concept layer); every predicted group is then classified by both variants' concept
layers, and every place by both variants' place layers from its predicted group concepts. Every object
counts once — in Tables I–III only when its place has true groups (:func:`~.scoring.has_truth_groups`);
without any, the report says so (:attr:`PlacesReport.no_truth_groups`) and only Table IV is scored.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from ..concepts import VARIANTS, Decision, ModelBundle, ModelSet
from ..mapping import IncrementalClusterer, MapParams, place_concept_counts
from ..progress import Progress
from ..records import LabelledPlace, ObjectId
from .confusion import confusion_matrix, per_type_accuracy
from .scoring import ClusterCase, ConceptCase, cluster_cases, concept_case, count_cases, has_truth_groups

__all__ = ["PlaceResult", "PlacesReport", "evaluate_place", "evaluate_places"]

log = logging.getLogger("semantic_map.evaluation")

CLUSTER_KEYS = [c.value for c in ClusterCase]
CONCEPT_KEYS = [c.value for c in ConceptCase]


@dataclass(frozen=True)
class PlaceResult:
    """One place: predicted groups, each group's decision per variant, the place decision per variant."""

    place: LabelledPlace
    assignment: dict[ObjectId, int]  # object id (as the place file gives it) -> predicted group id
    group_decisions: dict[str, dict[int, Decision]]  # variant -> group id -> decision
    place_decisions: dict[str, Decision]  # variant -> decision
    cluster_cases: dict[ObjectId, ClusterCase]
    concept_cases: dict[str, dict[ObjectId, ConceptCase]]  # variant -> object id -> case


@dataclass(frozen=True)
class PlacesReport:
    """Tables I–IV as numbers, and the per-place results behind them.

    ``clustering`` and ``conceptualization`` (Tables I–III) count the objects of the places with true
    groups; ``no_truth_groups`` names the places without any, which only Table IV scores.
    """

    clustering: dict[str, int]
    conceptualization: dict[str, dict[str, int]]
    places: dict[str, dict[str, list[int]]]
    results: tuple[PlaceResult, ...] = field(repr=False)
    cluster_variant: str = "constrained"
    no_truth_groups: tuple[str, ...] = ()
    place_types: tuple[str, ...] = ()  # the model's place types (the confusion matrix's columns)

    @property
    def groups_scored(self) -> bool:
        """Whether Tables I–III were scored: some place has true groups."""
        return len(self.no_truth_groups) < len(self.results)

    @property
    def confusion(self) -> dict[str, dict[str, int]]:
        """True type × typed type (or ``unknown``) of the ``cluster_variant``'s place decisions."""
        return confusion_matrix(
            [r.place.place_type for r in self.results],
            [r.place_decisions[self.cluster_variant] for r in self.results],
            self.place_types,
        )

    def to_dict(self) -> dict[str, object]:
        """The tables as numbers; Tables I–III are null when no place has true groups."""
        confusion = self.confusion
        places: dict[str, object] = dict(self.places)
        places["confusion"] = confusion
        places["accuracy"] = per_type_accuracy(confusion)
        return {
            "clustering": self.clustering if self.groups_scored else None,
            "conceptualization": self.conceptualization if self.groups_scored else None,
            "places": places,
            "no_truth_groups": list(self.no_truth_groups),
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2, sort_keys=False) + "\n"


def _cluster(place: LabelledPlace, bundle: ModelBundle, params: MapParams) -> dict[ObjectId, int]:
    """Object id -> predicted group; the clusterer knows the objects by their index in the place."""
    clusterer = IncrementalClusterer(bundle.concepts, params)
    for k, obj in enumerate(place.objects):
        clusterer.add(k, obj.label, obj.position)
    by_index = clusterer.assignments()
    return {obj.id: by_index[k] for k, obj in enumerate(place.objects)}


def evaluate_place(
    place: LabelledPlace, models: ModelSet, *, cluster_variant: str | None = None, params: MapParams | None = None
) -> PlaceResult:
    """Cluster one place with ``cluster_variant`` (None: the file's default variant) and classify its groups
    and itself with every variant."""
    params = params or MapParams()
    cluster_variant = cluster_variant or models.default_variant
    assignment = _cluster(place, models.bundle(cluster_variant), params)
    members: dict[int, list[str]] = {}
    for obj in place.objects:
        members.setdefault(assignment[obj.id], []).append(obj.label)
    group_decisions: dict[str, dict[int, Decision]] = {}
    place_decisions: dict[str, Decision] = {}
    concept_cases: dict[str, dict[ObjectId, ConceptCase]] = {}
    for variant in VARIANTS:
        bundle = models.bundle(variant)
        decisions = {g: bundle.concepts.decide(bundle.concepts.counts(labels)) for g, labels in members.items()}
        group_decisions[variant] = decisions
        rule = getattr(bundle, "place_rule", None)
        evidence = params if rule is None else replace(params, multiple_evidence=rule.multiple_evidence)
        counts = place_concept_counts(decisions.values(), bundle.places.feature_names_, evidence,
                                      members.values(), getattr(rule, "telling", None))
        place_decisions[variant] = bundle.decide_place(counts)
        concept_cases[variant] = {o.id: concept_case(decisions[assignment[o.id]], o.concept) for o in place.objects}
    return PlaceResult(
        place=place,
        assignment=assignment,
        group_decisions=group_decisions,
        place_decisions=place_decisions,
        cluster_cases=cluster_cases(place, assignment),
        concept_cases=concept_cases,
    )


def evaluate_places(
    places: Sequence[LabelledPlace],
    models: ModelSet,
    *,
    cluster_variant: str | None = None,
    params: MapParams | None = None,
    progress: bool = False,
) -> PlacesReport:
    """Tables I–IV over ``places`` (every object counts once), clustered with ``cluster_variant`` (None: the
    file's default variant, whose place decisions also make the confusion matrix)."""
    cluster_variant = cluster_variant or models.default_variant
    results = []
    with Progress(len(places), "evaluate", unit="places", enabled=progress) as bar:
        for place in places:
            results.append(evaluate_place(place, models, cluster_variant=cluster_variant, params=params))
            bar.update(1)
    scored = [r for r in results if has_truth_groups(r.place)]
    no_truth = tuple(r.place.place_id for r in results if not has_truth_groups(r.place))
    all_cluster = [case for r in scored for case in r.cluster_cases.values()]
    clustering = count_cases(all_cluster, CLUSTER_KEYS)
    clustering["total"] = len(all_cluster)
    conceptualization = {
        v: count_cases([case for r in scored for case in r.concept_cases[v].values()], CONCEPT_KEYS)
        for v in VARIANTS
    }
    place_types = sorted({r.place.place_type for r in results}, key=lambda t: (t != "office", t))
    table4: dict[str, dict[str, list[int]]] = {}
    for v in VARIANTS:
        table4[v] = {}
        for t in place_types:
            rs = [r for r in results if r.place.place_type == t]
            ok = sum(1 for r in rs if r.place_decisions[v].label == t)
            table4[v][t] = [ok, len(rs)]
    model_types = tuple(models.bundle(cluster_variant).places.classes_)
    return PlacesReport(clustering, conceptualization, table4, tuple(results), cluster_variant, no_truth,
                        model_types)
