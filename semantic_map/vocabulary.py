"""The canonical vocabularies: object types, concepts and place types; tabletop concepts and features.

Copies of ``shared/spec/*.json`` ship inside the package (``semantic_map/data``); a test checks that they
equal the spec where the spec folder exists.
"""

from __future__ import annotations

import difflib
import hashlib
import json
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from typing import Any

from .errors import DataFormatError, UnknownLabelError

__all__ = [
    "VOCABULARY_NAMES",
    "PlacesVocabulary",
    "TabletopVocabulary",
    "load_home_vocabulary",
    "load_places_vocabulary",
    "load_tabletop_vocabulary",
    "load_vocabulary",
    "vocabulary_for_digest",
    "vocabulary_text",
]

PLACES_FORMAT = "semantic_map.vocabulary/1"
# The shipped place vocabularies: "places" is the office/kitchen study's, "home" the homes-and-offices one.
VOCABULARY_FILES = {"places": "places_vocabulary.json", "home": "home_vocabulary.json"}
VOCABULARY_NAMES = tuple(VOCABULARY_FILES)
TABLETOP_FORMAT = "semantic_map.tabletop_vocabulary/1"


def vocabulary_text(name: str) -> str:
    """The shipped text of a vocabulary file (``places_vocabulary.json`` or ``tabletop_vocabulary.json``)."""
    return resources.files("semantic_map").joinpath("data", name).read_text(encoding="utf-8")


def _require(doc: dict[str, Any], key: str, source: str, fmt: str) -> Any:
    if doc.get("format") != fmt:
        raise DataFormatError(source, "format", f"expected {fmt!r}, got {doc.get('format')!r}")
    if key not in doc:
        raise DataFormatError(source, key, "missing")
    return doc[key]


@dataclass(frozen=True)
class PlacesVocabulary:
    """Object types, functional-group concepts and place types (of the office/kitchen study, or of homes).

    A concept's ``place`` in the file is one place type or a list of them (a concept at home in several
    rooms); ``concept_place`` holds the first, ``concept_places`` all of them.
    """

    object_types: tuple[str, ...]
    concepts: tuple[str, ...]
    place_types: tuple[str, ...]
    concept_place: dict[str, str]
    core: dict[str, tuple[str, ...]]
    optional: dict[str, tuple[str, ...]]
    free_standing: tuple[str, ...]
    digest: str
    concept_places: dict[str, tuple[str, ...]] = field(default_factory=dict)
    name: str = ""

    @classmethod
    def from_json(cls, text: str, source: str = "<vocabulary>", name: str = "") -> PlacesVocabulary:
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as exc:
            raise DataFormatError(source, "<document>", f"not JSON: {exc}") from exc
        concepts = _require(doc, "concepts", source, PLACES_FORMAT)
        object_types = tuple(_require(doc, "object_types", source, PLACES_FORMAT))
        place_types = tuple(_require(doc, "place_types", source, PLACES_FORMAT))
        free = tuple(_require(doc, "free_standing", source, PLACES_FORMAT))
        names = tuple(concepts)
        known = set(object_types)
        for c, spec in concepts.items():
            for t in (*spec.get("core", ()), *spec.get("optional", ())):
                if t not in known:
                    raise DataFormatError(source, f"concepts.{c}", f"member {t!r} is not an object type")
            homes = spec.get("place")
            homes = homes if isinstance(homes, list) and homes else [homes]
            for h in homes:
                if h not in place_types:
                    raise DataFormatError(source, f"concepts.{c}.place", f"{h!r} is no place type")
        digest = hashlib.sha256(
            json.dumps([object_types, names, place_types], separators=(",", ":")).encode()
        ).hexdigest()[:16]
        return cls(
            object_types=object_types,
            concepts=names,
            place_types=place_types,
            concept_place={c: _places_of(s)[0] for c, s in concepts.items()},
            core={c: tuple(s.get("core", ())) for c, s in concepts.items()},
            optional={c: tuple(s.get("optional", ())) for c, s in concepts.items()},
            free_standing=free,
            digest=digest,
            concept_places={c: _places_of(s) for c, s in concepts.items()},
            name=name,
        )

    @property
    def type_index(self) -> dict[str, int]:
        return _index(self.object_types)

    @property
    def concept_index(self) -> dict[str, int]:
        return _index(self.concepts)

    def check_label(self, label: str) -> str:
        """Return ``label`` if it is an object type, else raise :class:`UnknownLabelError` with suggestions."""
        if label in self.type_index:
            return label
        raise UnknownLabelError(label, "object type", nearest(label, self.object_types))

    def check_concept(self, name: str) -> str:
        if name in self.concept_index:
            return name
        raise UnknownLabelError(name, "concept", nearest(name, self.concepts))

    def check_place_type(self, name: str) -> str:
        if name in self.place_types:
            return name
        raise UnknownLabelError(name, "place type", nearest(name, self.place_types))


def _places_of(spec: dict[str, Any]) -> tuple[str, ...]:
    place = spec["place"]
    return tuple(place) if isinstance(place, list) else (place,)


@cache
def _index(names: tuple[str, ...]) -> dict[str, int]:
    return {n: i for i, n in enumerate(names)}


def nearest(name: str, candidates: tuple[str, ...], n: int = 3) -> list[str]:
    """The vocabulary names closest to ``name`` (for error messages)."""
    return difflib.get_close_matches(name, candidates, n=n, cutoff=0.5)


@dataclass(frozen=True)
class TabletopVocabulary:
    """Nouns, adjective pairs, verbs, spatial relations and feature layout of the tabletop concept web."""

    nouns: tuple[str, ...]
    adjective_pairs: tuple[tuple[str, str], ...]
    verbs: tuple[str, ...]
    spatial_relations: tuple[str, ...]
    inverse_relation: dict[str, str]
    entity_blocks: dict[str, tuple[int, int]]
    entity_length: int
    effect_length: int
    spatial_blocks: dict[str, tuple[int, int]]
    spatial_length: int
    mu_high: float
    mu_low: float
    sigma2_high: float

    @classmethod
    def from_json(cls, text: str, source: str = "<tabletop vocabulary>") -> TabletopVocabulary:
        doc = json.loads(text)
        nouns = tuple(_require(doc, "nouns", source, TABLETOP_FORMAT))
        ent = _require(doc, "entity_features", source, TABLETOP_FORMAT)
        spa = _require(doc, "spatial_features", source, TABLETOP_FORMAT)
        thr = _require(doc, "prototype_thresholds", source, TABLETOP_FORMAT)
        return cls(
            nouns=nouns,
            adjective_pairs=tuple((a, b) for a, b in _require(doc, "adjective_pairs", source, TABLETOP_FORMAT)),
            verbs=tuple(_require(doc, "verbs", source, TABLETOP_FORMAT)),
            spatial_relations=tuple(_require(doc, "spatial_relations", source, TABLETOP_FORMAT)),
            inverse_relation=dict(_require(doc, "inverse_relation", source, TABLETOP_FORMAT)),
            entity_blocks={k: (int(a), int(b)) for k, (a, b) in ent["blocks"].items()},
            entity_length=int(ent["length"]),
            effect_length=int(_require(doc, "effect_features", source, TABLETOP_FORMAT)["length"]),
            spatial_blocks={k: (int(a), int(b)) for k, (a, b) in spa["blocks"].items()},
            spatial_length=int(spa["length"]),
            mu_high=float(thr["mu_high"]),
            mu_low=float(thr["mu_low"]),
            sigma2_high=float(thr["sigma2_high"]),
        )


@cache
def load_places_vocabulary() -> PlacesVocabulary:
    """The shipped office/kitchen vocabulary (cached)."""
    return load_vocabulary("places")


@cache
def load_home_vocabulary() -> PlacesVocabulary:
    """The shipped homes-and-offices vocabulary (cached)."""
    return load_vocabulary("home")


@cache
def load_vocabulary(name: str) -> PlacesVocabulary:
    """A shipped place vocabulary by name: ``places`` (office/kitchen) or ``home`` (cached)."""
    if name not in VOCABULARY_FILES:
        raise UnknownLabelError(name, "vocabulary", nearest(name, VOCABULARY_NAMES))
    fname = VOCABULARY_FILES[name]
    return PlacesVocabulary.from_json(vocabulary_text(fname), fname, name)


def vocabulary_for_digest(digest: str) -> PlacesVocabulary | None:
    """The shipped place vocabulary whose digest is ``digest`` (None when none is)."""
    for name in VOCABULARY_NAMES:
        vocab = load_vocabulary(name)
        if vocab.digest == digest:
            return vocab
    return None


@cache
def load_tabletop_vocabulary() -> TabletopVocabulary:
    """The shipped tabletop vocabulary (cached)."""
    return TabletopVocabulary.from_json(vocabulary_text("tabletop_vocabulary.json"), "tabletop_vocabulary.json")
