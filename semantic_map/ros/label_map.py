"""Label maps: a detector's class ids (names or numbers) -> the vocabulary's object types (or ``door``).

A label map targets one vocabulary (``places``, the office/kitchen one, or ``home``). Shipped maps
(``semantic_map/data/label_maps``), by name and vocabulary: ``coco80`` (COCO names and official category
ids 1..90) and ``coco80-index`` (names and the contiguous 0..79 index YOLO-family detectors use) for both;
``vocabulary`` (the office/kitchen vocabulary's own names and integer ids; the example bags use it);
``lvis`` (LVIS v1 names, synonyms and ids) and ``behavior`` (BEHAVIOR-1K object categories) for ``home``.
A user's map is a YAML or JSON file in one of three shapes:

- ``{"format": "semantic_map.label_map/1", "classes": [{"name": ..., "id": ..., "type": ...}, ...]}``
  (a class may list ``"synonyms"``, further names that map the same)
- ``{"format": "semantic_map.label_map/1", "map": {class id or name: type or null}}``
- a bare mapping ``{class id or name: type or null}``

``null`` marks a class as known but not mapped (its detections are dropped and counted). Keys are
normalised: numbers to their integer text (``"07"`` -> ``"7"``), names to lower case with spaces and
hyphens as underscores (``"Dining Table"`` -> ``"dining_table"``). With ``passthrough`` (default on),
a class id that already is an object type of the vocabulary, or ``door``, maps to itself. A file may
name its vocabulary (``"vocabulary": "home"``; default ``places``).
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..errors import DataFormatError, InputError
from ..vocabulary import VOCABULARY_NAMES, PlacesVocabulary, load_vocabulary, nearest

__all__ = [
    "DOOR_LABEL",
    "LABEL_MAP_FORMAT",
    "SHIPPED_LABEL_MAPS",
    "SHIPPED_LABEL_MAP_FILES",
    "LabelMap",
    "load_label_map",
    "normalise_key",
]

LABEL_MAP_FORMAT = "semantic_map.label_map/1"
DOOR_LABEL = "door"
SHIPPED_LABEL_MAPS = {"coco80": ("coco80.json", "id"), "coco80-index": ("coco80.json", "index"),
                      "vocabulary": ("vocabulary.json", "id"), "lvis": ("lvis.json", "id"),
                      "behavior": ("behavior.json", "id")}  # fmt: skip
# (vocabulary, name) -> (file, id field): the map of that name for that vocabulary.
SHIPPED_LABEL_MAP_FILES = {
    ("places", "coco80"): ("coco80.json", "id"), ("places", "coco80-index"): ("coco80.json", "index"),
    ("places", "vocabulary"): ("vocabulary.json", "id"),
    ("home", "coco80"): ("coco80_home.json", "id"), ("home", "coco80-index"): ("coco80_home.json", "index"),
    ("home", "lvis"): ("lvis.json", "id"), ("home", "behavior"): ("behavior.json", "id"),
}  # fmt: skip
_SENSE_RE = re.compile(r"_\([^)]*\)$")

_INT_RE = re.compile(r"^[+-]?\d+$")


def normalise_key(key: object) -> str:
    """The lookup form of a class id or name."""
    if isinstance(key, bool):
        raise TypeError("a class id cannot be a boolean")
    if isinstance(key, int):
        return str(key)
    if isinstance(key, float) and key.is_integer():
        return str(int(key))
    text = str(key).strip()
    if _INT_RE.match(text):
        return str(int(text))
    return re.sub(r"[\s\-]+", "_", text.lower())


@dataclass(frozen=True)
class LabelMap:
    """Class key -> vocabulary type; ``None`` values are known-but-unmapped classes."""

    entries: Mapping[str, str | None]
    source: str = "<label map>"
    passthrough: bool = True
    vocabulary: str = "places"  # the name of the vocabulary it maps to

    def __post_init__(self) -> None:
        object.__setattr__(self, "entries", MappingProxyType(dict(self.entries)))

    def resolve(self, class_id: object) -> str | None:
        """The vocabulary type (or ``door``) of ``class_id``; None when the map does not map it."""
        key = normalise_key(class_id)
        if key in self.entries:
            return self.entries[key]
        if self.passthrough and (key == DOOR_LABEL or key in load_vocabulary(self.vocabulary).type_index):
            return key
        return None

    def mapping(self) -> dict[str, str]:
        """The mapped entries as a plain dictionary (normalised class key -> type)."""
        return {k: v for k, v in self.entries.items() if v is not None}

    def __len__(self) -> int:
        return len(self.entries)


def _check_type(value: object, source: str, field: str, vocab: PlacesVocabulary) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str):
        raise DataFormatError(source, field, f"expected an object type name or null, got {value!r}")
    if value == DOOR_LABEL or value in vocab.type_index:
        return value
    near = nearest(value, (*vocab.object_types, DOOR_LABEL))
    hint = f" (nearest: {', '.join(near)})" if near else ""
    raise DataFormatError(
        source, field, f"{value!r} is neither an object type of the {vocab.name} vocabulary nor 'door'{hint}; "
        "map the class to a vocabulary type, or to null to drop it"
    )


def _from_doc(doc: Any, source: str, id_field: str | None = None, vocabulary: str | None = None) -> LabelMap:
    if not isinstance(doc, Mapping):
        raise DataFormatError(source, "<document>", f"expected a mapping, got {type(doc).__name__}")
    passthrough = True
    entries: dict[str, str | None] = {}
    name = str(doc.get("vocabulary", vocabulary or "places")) if "format" in doc else (vocabulary or "places")
    if name not in VOCABULARY_NAMES:
        raise DataFormatError(source, "vocabulary",
                              f"{name!r} is no vocabulary; use one of {', '.join(VOCABULARY_NAMES)}")
    vocab = load_vocabulary(name)
    if "format" in doc:
        if doc["format"] != LABEL_MAP_FORMAT:
            raise DataFormatError(source, "format", f"expected {LABEL_MAP_FORMAT!r}, got {doc['format']!r}")
        passthrough = bool(doc.get("passthrough", True))
        if "classes" in doc:
            field = id_field or str(doc.get("id_field", "id"))
            classes = doc["classes"]
            if not isinstance(classes, list):
                raise DataFormatError(source, "classes", "expected a list of {name, id, type}")
            for i, c in enumerate(classes):
                if not isinstance(c, Mapping) or "type" not in c:
                    raise DataFormatError(source, f"classes[{i}]", "expected a mapping with 'type'")
                target = _check_type(c["type"], source, f"classes[{i}].type", vocab)
                keys = [c[k] for k in ("name", field) if c.get(k) is not None]
                if not keys:
                    raise DataFormatError(source, f"classes[{i}]", f"needs 'name' or {field!r}")
                synonyms = c.get("synonyms", [])
                if not isinstance(synonyms, list):
                    raise DataFormatError(source, f"classes[{i}].synonyms", "expected a list of names")
                for k in (*keys, *synonyms):
                    entries[normalise_key(k)] = target
            # a name's bare word ('mouse' for 'mouse_(computer_equipment)') where no class uses it already
            bare: dict[str, set[str | None]] = {}
            for k, v in entries.items():
                stripped = _SENSE_RE.sub("", k)
                if stripped != k and stripped:
                    bare.setdefault(stripped, set()).add(v)
            for k, targets in bare.items():
                if k not in entries and len(targets) == 1:
                    entries[k] = next(iter(targets))
        elif "map" in doc:
            if not isinstance(doc["map"], Mapping):
                raise DataFormatError(source, "map", "expected a mapping {class: type}")
            for k, v in doc["map"].items():
                entries[normalise_key(k)] = _check_type(v, source, f"map[{k!r}]", vocab)
        else:
            raise DataFormatError(source, "classes", "missing (or give 'map')")
    else:
        for k, v in doc.items():
            entries[normalise_key(k)] = _check_type(v, source, repr(k), vocab)
    if not entries:
        raise DataFormatError(source, "<document>", "the label map maps no class")
    return LabelMap(entries, source, passthrough, name)


def load_label_map(spec: str | Path | LabelMap | None = None, vocabulary: str | None = None) -> LabelMap:
    """A shipped map by name (``coco80`` default, ``coco80-index``, ``vocabulary``, ``lvis``, ``behavior``)
    or a YAML/JSON file, for ``vocabulary`` (a shipped vocabulary's name; None: the map's own, and for a
    shipped name that exists for both, ``places``). A map that targets another vocabulary than the one asked
    for is an error."""
    label_map = spec if isinstance(spec, LabelMap) else _load(spec, vocabulary)
    if vocabulary is not None and label_map.vocabulary != vocabulary:
        raise InputError(
            f"label map {label_map.source!r} maps to the {label_map.vocabulary} vocabulary, but the models use "
            f"the {vocabulary} one; give a map for {vocabulary}"
        )
    return label_map


def _load(spec: str | Path | None, vocabulary: str | None) -> LabelMap:
    if spec is None:
        spec = "coco80"
    if isinstance(spec, str) and spec in SHIPPED_LABEL_MAPS:
        key = (vocabulary or "places", spec)
        if key not in SHIPPED_LABEL_MAP_FILES:
            key = next(k for k in SHIPPED_LABEL_MAP_FILES if k[1] == spec)
        fname, id_field = SHIPPED_LABEL_MAP_FILES[key]
        text = resources.files("semantic_map").joinpath("data", "label_maps", fname).read_text(encoding="utf-8")
        return _from_doc(json.loads(text), spec, id_field)
    path = Path(spec)
    if not path.is_file():
        raise DataFormatError(
            str(path), "<file>",
            f"no such label map file; give a YAML/JSON file or one of {', '.join(SHIPPED_LABEL_MAPS)}",
        )  # fmt: skip
    text = path.read_text(encoding="utf-8")
    try:
        if path.suffix.lower() in (".yaml", ".yml"):
            import yaml

            doc = yaml.safe_load(text)
        else:
            doc = json.loads(text)
    except Exception as exc:
        kind = path.suffix.lstrip(".") or "JSON"
        raise DataFormatError(str(path), "<document>", f"not valid {kind}: {exc}") from None
    return _from_doc(doc, str(path), vocabulary=vocabulary)
