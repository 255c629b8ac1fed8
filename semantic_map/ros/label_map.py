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
from functools import cache
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..errors import DataFormatError, InputError
from ..jsonio import loads, read_text_file
from ..vocabulary import VOCABULARY_NAMES, PlacesVocabulary, load_vocabulary, nearest
from ..yaml_errors import yaml_error_source, yaml_problem

__all__ = [
    "DOOR_LABEL",
    "LABEL_MAP_FORMAT",
    "MAX_LABEL_MAP_BYTES",
    "SHIPPED_LABEL_MAPS",
    "SHIPPED_LABEL_MAP_FILES",
    "VISION_INFO_PREFIX",
    "VISION_INFO_TOPIC",
    "LabelMap",
    "likely_label_map",
    "load_label_map",
    "normalise_key",
    "shipped_map_of_vision_info",
    "vocabulary_ids",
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
    ("home", "vocabulary"): ("home_vocabulary.json", "id"),
}  # fmt: skip
_SENSE_RE = re.compile(r"_\([^)]*\)$")

MAX_LABEL_MAP_BYTES = 16 << 20  # a map of every class of the largest detectors is a few hundred kB
VISION_INFO_PREFIX = "semantic_map/label_maps/"  # VisionInfo.database_location of a shipped map: prefix + name
VISION_INFO_TOPIC = "/detections/vision_info"  # where the simulations write their VisionInfo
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
        passthrough = doc.get("passthrough", True)
        if not isinstance(passthrough, bool):
            raise DataFormatError(source, "passthrough", f"expected true or false, got {passthrough!r}")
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


@cache
def _shipped(key: tuple[str, str]) -> LabelMap:
    """A shipped map, parsed once: ``key`` is (vocabulary, name) of :data:`SHIPPED_LABEL_MAP_FILES`."""
    fname, id_field = SHIPPED_LABEL_MAP_FILES[key]
    text = resources.files("semantic_map").joinpath("data", "label_maps", fname).read_text(encoding="utf-8")
    return _from_doc(json.loads(text), key[1], id_field)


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
        return _shipped(key)
    path = Path(spec)
    if not path.exists():
        raise DataFormatError(
            str(path), "<file>",
            f"no such label map file; give a YAML/JSON file or one of {', '.join(SHIPPED_LABEL_MAPS)}",
        )  # fmt: skip
    text = read_text_file(path, max_bytes=MAX_LABEL_MAP_BYTES, what="label map")
    doc = _load_yaml(text, str(path)) if path.suffix.lower() in (".yaml", ".yml") else loads(text, str(path))
    return _from_doc(doc, str(path), vocabulary=vocabulary)


def _load_yaml(text: str, source: str) -> Any:
    """YAML with :class:`_UniqueKeyLoader`; a syntax error is one line naming where."""
    import yaml

    loader = _unique_key_loader()(text)
    loader.name = source
    try:
        return loader.get_single_data()
    except DataFormatError:
        raise
    except yaml.YAMLError as exc:
        problem = f"not valid YAML: {yaml_problem(exc)}"
        raise DataFormatError(yaml_error_source(source, exc), "<document>", problem) from None
    finally:
        loader.dispose()


@cache
def _unique_key_loader() -> type:
    """A ``yaml.SafeLoader`` that refuses a key given twice in one mapping (as place files refuse it)."""
    import yaml

    class UniqueKeyLoader(yaml.SafeLoader):
        def construct_mapping(self, node: Any, deep: bool = False) -> dict[Any, Any]:
            seen: dict[Any, int] = {}
            for key_node, _value in node.value:
                key = self.construct_object(key_node, deep=True)
                line = key_node.start_mark.line + 1
                try:
                    first = seen.setdefault(key, line)
                except TypeError:  # an unhashable key: the base class reports it
                    continue
                if first != line:
                    raise DataFormatError(
                        self.name, str(key), f"appears twice in one mapping (line {line}, first at line {first}); "
                        "keep one"
                    )  # fmt: skip
            return super().construct_mapping(node, deep)

    return UniqueKeyLoader


def shipped_map_of_vision_info(database_location: str) -> str | None:
    """The shipped label map a ``vision_msgs/VisionInfo.database_location`` names
    (``semantic_map/label_maps/<name>``), else None."""
    text = database_location.strip()
    if text.startswith(VISION_INFO_PREFIX) and text[len(VISION_INFO_PREFIX) :] in SHIPPED_LABEL_MAPS:
        return text[len(VISION_INFO_PREFIX) :]
    return None


def likely_label_map(class_counts: Mapping[str, int], exclude: str = "") -> tuple[str, int] | None:
    """The shipped map (other than ``exclude``) that maps most of the detections counted per class id, and
    how many it maps; None when none maps any."""
    best: tuple[str, int] | None = None
    for name in SHIPPED_LABEL_MAPS:
        if name == exclude:
            continue
        m = load_label_map(name)
        n = sum(k for cid, k in class_counts.items() if m.resolve(cid) is not None)
        if n > 0 and (best is None or n > best[1]):
            best = (name, n)
    return best


def vocabulary_ids(vocabulary: str = "places") -> dict[str, int]:
    """Label -> integer id of the shipped ``vocabulary`` label map (``door`` included) of ``vocabulary``
    (``places`` or ``home``): the ids simulated ROS 1 bags carry."""
    fname = "vocabulary.json" if vocabulary == "places" else f"{vocabulary}_vocabulary.json"
    doc = json.loads(resources.files("semantic_map").joinpath("data", "label_maps", fname).read_text())
    return {c["type"]: int(c["id"]) for c in doc["classes"]}
