"""Training the two layers from labelled places: group concepts from object types, place types from concepts.

Exemplars (seed 001, IV.A): every true group of a training place is one exemplar of its concept and a
negative exemplar of every other concept; free-standing objects (no group) are negative exemplars of all
concepts (parameter ``free_standing_negatives``). Every training place is one exemplar of its place type,
its features the counts of its true groups per concept.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError
from ..records import LabelledPlace, ObjectId, id_order_key
from ..vocabulary import PlacesVocabulary, load_places_vocabulary
from .likelihood import DEFAULT_DELTA, DEFAULT_LAMBDA, OccurrenceMode
from .place_rule import telling_types
from .selection import ConstraintPositives
from .tables import ConceptTables

if TYPE_CHECKING:
    from .model import ConceptModel

__all__ = [
    "TrainParams",
    "clustered_place_exemplars",
    "group_exemplars",
    "place_exemplars",
    "place_training_exemplars",
    "train_layers",
]


@dataclass(frozen=True)
class TrainParams:
    """Every training choice, with its default.

    lam, delta: the likelihood f(x) = 1 − exp(−λx), x = (n + δ)/(N + 2δ) (paper: ln 4, 0.001).
    kappa: distinctiveness threshold of the concept layer (the paper's value is not given; 0.4 chosen on the
        datasets of seeds 2007 and 11–15, see place_models/README.md).
    place_kappa: distinctiveness threshold of the place layer.
    occurrence_mode: how k occurrences enter the likelihood (see OccurrenceMode).
    constraint_positives: which positive entries the constrained model keeps (see ConstraintPositives): "all"
        (every positively contributing entry, the paper's IV.D) or "distinctive" (those passing κ).
    prior: P(c=1) of every concept, or None for the smoothed exemplar frequency.
    place_prior: P(type=1) of every place type, or None for the smoothed exemplar frequency.
    acceptance: a concept is accepted when P(c=1 | objects) ≥ acceptance.
    place_acceptance: a place type is accepted when P(type=1 | concepts) ≥ place_acceptance.
    free_standing_negatives: free-standing objects are negative exemplars of every concept.
    splits: the splits whose places train (the paper trains on all but the test-only places).
    place_rule: how a room gets its type: "one_vs_rest" (exactly one place model accepts it, the paper's)
        or "typical" (the most likely type, none when the room is typical of no type; see place_rule.py).
    typical_quantile, typical_margin: the "typical" rule's threshold: this quantile of the training rooms'
        log-likelihoods under their own type, less this many nats.
    typical_stray_share, typical_unknown_stray_share: the "typical" rule's floors on a concept's rate in a
        type, as a share of its highest rate in any known type, in typing and in the unknown test (see
        place_rule.py; 0: no floor).
    place_occurrence_mode: the occurrence mode of the place layer (None: ``occurrence_mode``); "presence"
        counts a concept once however many groups of it a room holds (a dining table broken into three
        groups is one dining-space).
    place_evidence: what a training place's features are: "true" (the counts of its true groups' concepts,
        the paper's IV.A) or "clustered" (the concepts the trained concept layer gives the groups the
        incremental clusterer makes of its objects — the evidence the place layer meets at inference, so it
        learns that a living room's stray cushion pile can look like a sleeping-space).
    place_telling_evidence: a group counts toward a concept only if it holds one of the concept's telling
        object types (a core type, or one whose every concept is at home in the same rooms; see
        place_rule.telling_types): in the "clustered" exemplars and, through the typical rule's
        ``telling``, at inference.
    place_types: the place types the place layer learns (None: every type of the vocabulary). Rooms of the
        other types train no place type — they are neither positive nor negative exemplars, so the model
        knows nothing of them, as of a room type it has never met — while their groups still train the
        concept layer (the model still knows a bed when it sees one).
    """

    lam: float = DEFAULT_LAMBDA
    delta: float = DEFAULT_DELTA
    kappa: float = 0.4
    place_kappa: float = 0.05
    occurrence_mode: str = OccurrenceMode.POISSON.value
    constraint_positives: str = ConstraintPositives.ALL.value
    prior: float | None = None
    place_prior: float | None = None
    acceptance: float = 0.5
    place_acceptance: float = 0.5
    free_standing_negatives: bool = True
    splits: tuple[str, ...] = ("train",)
    place_types: tuple[str, ...] | None = None
    place_evidence: str = "true"
    place_telling_evidence: bool = False
    place_occurrence_mode: str | None = None
    place_rule: str = "one_vs_rest"
    typical_quantile: float = 0.0
    typical_margin: float = 3.0
    typical_stray_share: float = 0.0
    typical_unknown_stray_share: float = 0.0

    def as_dict(self) -> dict[str, object]:
        d = asdict(self)
        d["splits"] = list(self.splits)
        # model files written before these parameters existed stay byte-identical
        if self.place_types is None:
            del d["place_types"]
        else:
            d["place_types"] = list(self.place_types)
        if self.place_evidence == "true":
            del d["place_evidence"]
        if not self.place_telling_evidence:
            del d["place_telling_evidence"]
        if self.place_occurrence_mode is None:
            del d["place_occurrence_mode"]
        if self.place_rule == "one_vs_rest":
            del d["place_rule"], d["typical_quantile"], d["typical_margin"]
        if not (self.typical_stray_share or self.typical_unknown_stray_share):
            d.pop("typical_stray_share", None)
            d.pop("typical_unknown_stray_share", None)
        return d


def group_exemplars(
    places: Sequence[LabelledPlace], vocab: PlacesVocabulary, *, free_standing: bool = True
) -> tuple[NDArray[np.float64], list[str | None]]:
    """Count matrix (exemplars × object types) and the concept of each exemplar (None: free-standing)."""
    tindex = vocab.type_index
    rows: list[NDArray[np.float64]] = []
    labels: list[str | None] = []
    for place in places:
        groups: dict[ObjectId, list[str]] = defaultdict(list)
        concept_of: dict[ObjectId, str | None] = {}
        for obj in place.objects:
            if obj.group is None:
                if free_standing:
                    row = np.zeros(len(vocab.object_types))
                    row[tindex[obj.label]] = 1.0
                    rows.append(row)
                    labels.append(None)
                continue
            groups[obj.group].append(obj.label)
            concept_of[obj.group] = obj.concept
        for gid in sorted(groups, key=id_order_key):
            row = np.zeros(len(vocab.object_types))
            for label in groups[gid]:
                row[tindex[label]] += 1.0
            rows.append(row)
            labels.append(concept_of[gid])
    if not rows:
        raise InputError("no exemplars: the training places hold no objects")
    return np.vstack(rows), labels


def place_exemplars(
    places: Sequence[LabelledPlace], vocab: PlacesVocabulary
) -> tuple[NDArray[np.float64], list[str | None]]:
    """Count matrix (places × concepts) of true group concepts, and each place's type."""
    cindex = vocab.concept_index
    X = np.zeros((len(places), len(vocab.concepts)))
    for row, place in enumerate(places):
        seen: dict[ObjectId, str] = {}
        for obj in place.objects:
            if obj.group is not None and obj.concept is not None:
                seen[obj.group] = obj.concept
        for concept in seen.values():
            X[row, cindex[concept]] += 1.0
    return X, [p.place_type for p in places]


def clustered_place_exemplars(
    places: Sequence[LabelledPlace], concepts: ConceptTables, multiple_evidence: str = "each",
    telling: Mapping[str, Sequence[str]] | None = None,
) -> tuple[NDArray[np.float64], list[str | None]]:
    """Count matrix (places × concepts) of the concepts ``concepts`` gives the groups the incremental
    clusterer makes of each place's objects (fed in their recorded order), and each place's type; a group
    of several accepted concepts counts as ``multiple_evidence`` says (see MultipleEvidence), and with
    ``telling`` (concept -> types) a group counts toward a concept only if it holds one of its types."""
    from ..mapping import IncrementalClusterer, MapParams, place_concept_counts

    params = MapParams(multiple_evidence=multiple_evidence)  # type: ignore[arg-type]
    rows = []
    for place in places:
        clusterer = IncrementalClusterer(concepts, params)
        for k, obj in enumerate(place.objects):  # the clusterer knows an object by its index in the place
            clusterer.add(k, obj.label, obj.position)
        assignments = clusterer.assignments()
        members: dict[int, list[str]] = defaultdict(list)
        for k, obj in enumerate(place.objects):
            members[assignments[k]].append(obj.label)
        decisions = [concepts.decide(concepts.counts(labels)) for labels in members.values()]
        rows.append(place_concept_counts(decisions, concepts.classes_, params, members.values(), telling))
    return np.vstack(rows), [p.place_type for p in places]


def train_layers(
    places: Sequence[LabelledPlace],
    *,
    constrained: bool,
    params: TrainParams = TrainParams(),
    vocab: PlacesVocabulary | None = None,
) -> tuple[ConceptModel, ConceptModel]:
    """Fit the concept layer and the place layer of one variant on the places of ``params.splits``."""
    from .model import ConceptModel  # scikit-learn's estimator: only fitting needs it

    vocab = vocab or load_places_vocabulary()
    train = [p for p in places if p.split in params.splits]
    if not train:
        raise InputError(f"no places of split {list(params.splits)} to train on (got {len(places)} places)")
    def layer(kappa: float, prior: float | None, acceptance: float, mode: str | None = None) -> ConceptModel:
        return ConceptModel(
            lam=params.lam,
            delta=params.delta,
            kappa=kappa,
            constrained=constrained,
            constraint_positives=params.constraint_positives,
            occurrence_mode=mode or params.occurrence_mode,
            prior=prior,
            acceptance=acceptance,
        )

    Xg, yg = group_exemplars(train, vocab, free_standing=params.free_standing_negatives)
    concepts = layer(params.kappa, params.prior, params.acceptance).fit(
        Xg, yg, classes=vocab.concepts, feature_names=vocab.object_types
    )
    classes = vocab.place_types
    if params.place_types is not None:
        chosen = {vocab.check_place_type(t) for t in params.place_types}
        classes = tuple(t for t in vocab.place_types if t in chosen)
        train = [p for p in train if p.place_type in chosen]
        if not train:
            raise InputError(f"no training places of the types {sorted(chosen)}")
    Xp, yp = place_training_exemplars(train, concepts, params, vocab)
    place_model = layer(params.place_kappa, params.place_prior, params.place_acceptance,
                        params.place_occurrence_mode).fit(
        Xp, yp, classes=classes, feature_names=vocab.concepts
    )
    return concepts, place_model


def evidence_types(params: TrainParams, vocab: PlacesVocabulary) -> dict[str, tuple[str, ...]] | None:
    """The telling types place evidence requires (``params.place_telling_evidence``; see
    :func:`~.place_rule.telling_types`), or None."""
    return telling_types(vocab) if params.place_telling_evidence else None


def place_training_exemplars(
    train: Sequence[LabelledPlace], concepts: ConceptTables, params: TrainParams, vocab: PlacesVocabulary
) -> tuple[NDArray[np.float64], list[str | None]]:
    """The place layer's exemplars of the training places ``train`` (per ``params.place_evidence``)."""
    if params.place_evidence == "clustered":
        return clustered_place_exemplars(train, concepts, "best" if params.place_rule == "typical" else "each",
                                         evidence_types(params, vocab))
    if params.place_evidence == "true":
        return place_exemplars(train, vocab)
    raise InputError(f"place_evidence {params.place_evidence!r} unknown; use 'true' or 'clustered'")
