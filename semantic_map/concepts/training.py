"""Training the two layers from labelled places: group concepts from object types, place types from concepts.

Exemplars (seed 001, IV.A): every true group of a training place is one exemplar of its concept and a
negative exemplar of every other concept; free-standing objects (no group) are negative exemplars of all
concepts (parameter ``free_standing_negatives``). Every training place is one exemplar of its place type,
its features the counts of its true groups per concept.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError
from ..records import LabelledPlace
from ..vocabulary import PlacesVocabulary, load_places_vocabulary
from .likelihood import DEFAULT_DELTA, DEFAULT_LAMBDA
from .model import ConceptModel, OccurrenceMode
from .selection import ConstraintPositives

__all__ = ["TrainParams", "group_exemplars", "place_exemplars", "train_layers"]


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

    def as_dict(self) -> dict[str, object]:
        d = asdict(self)
        d["splits"] = list(self.splits)
        if self.place_types is None:
            del d["place_types"]  # model files written before the parameter existed stay byte-identical
        else:
            d["place_types"] = list(self.place_types)
        return d


def group_exemplars(
    places: Sequence[LabelledPlace], vocab: PlacesVocabulary, *, free_standing: bool = True
) -> tuple[NDArray[np.float64], list[str | None]]:
    """Count matrix (exemplars × object types) and the concept of each exemplar (None: free-standing)."""
    tindex = vocab.type_index
    rows: list[NDArray[np.float64]] = []
    labels: list[str | None] = []
    for place in places:
        groups: dict[int, list[str]] = defaultdict(list)
        concept_of: dict[int, str | None] = {}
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
        for gid in sorted(groups):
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
        seen: dict[int, str] = {}
        for obj in place.objects:
            if obj.group is not None and obj.concept is not None:
                seen[obj.group] = obj.concept
        for concept in seen.values():
            X[row, cindex[concept]] += 1.0
    return X, [p.place_type for p in places]


def train_layers(
    places: Sequence[LabelledPlace],
    *,
    constrained: bool,
    params: TrainParams = TrainParams(),
    vocab: PlacesVocabulary | None = None,
) -> tuple[ConceptModel, ConceptModel]:
    """Fit the concept layer and the place layer of one variant on the places of ``params.splits``."""
    vocab = vocab or load_places_vocabulary()
    train = [p for p in places if p.split in params.splits]
    if not train:
        raise InputError(f"no places of split {list(params.splits)} to train on (got {len(places)} places)")
    def layer(kappa: float, prior: float | None, acceptance: float) -> ConceptModel:
        return ConceptModel(
            lam=params.lam,
            delta=params.delta,
            kappa=kappa,
            constrained=constrained,
            constraint_positives=params.constraint_positives,
            occurrence_mode=params.occurrence_mode,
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
    Xp, yp = place_exemplars(train, vocab)
    place_model = layer(params.place_kappa, params.place_prior, params.place_acceptance).fit(
        Xp, yp, classes=classes, feature_names=vocab.concepts
    )
    return concepts, place_model
