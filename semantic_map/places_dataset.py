"""Place dataset files: load, validate and save ``datasets/places/<place_id>.json``.

Format ``semantic_map.place/1`` (docs/formats.md)::

    {"format": "semantic_map.place/1", "place_id": str, "place_type": "office" | "kitchen",
     "split": "train" | "test",
     "polygon": [[x, y], ...],                      # optional: room outline, metres, counter-clockwise
     "objects": [{"id": int | str, "label": object type, "position": [x, y, z],
                  "group": int | str | null, "concept": concept | null}, ...]}

Objects are listed in their fixed, recorded order. Positions are in the place's frame (metres, z up).
A free-standing object has ``"group": null, "concept": null``; the objects of one group share one
concept; ids are unique within a place. Object and group ids are JSON integers or non-empty strings
(``3``, ``"chair_3"``, ``"g2"``; not booleans, not floats) and are kept as given: ``3`` and ``"3"`` are two
different ids. Unknown fields are rejected, so a typo cannot pass silently.

Every problem raises :class:`~semantic_map.errors.DataFormatError` with a one-line message naming the file
and the field (``objects[3].position``).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from .atomic import atomic_write_text
from .bounds import coordinate_m
from .errors import DataFormatError, InputError, UnknownLabelError
from .jsonio import loads, read_text_file
from .records import LabelledObject, LabelledPlace, ObjectId
from .vocabulary import PlacesVocabulary, load_places_vocabulary

__all__ = [
    "PLACE_FORMAT",
    "SPLITS",
    "load_place",
    "load_places",
    "place_from_dict",
    "place_from_json",
    "place_to_dict",
    "place_to_json",
    "save_place",
]

PLACE_FORMAT = "semantic_map.place/1"
SPLITS = ("train", "test")

_TOP_FIELDS = ("format", "place_id", "place_type", "split", "objects")
_OPTIONAL_TOP_FIELDS = ("polygon",)
_OBJECT_FIELDS = ("id", "label", "position", "group", "concept")


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_id(value: object) -> bool:
    """An object or group id: an integer (not a bool) or a non-empty string."""
    return _is_int(value) or (isinstance(value, str) and value != "")


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _numbers(value: object, n: int | None, source: str, field: str, what: str) -> tuple[float, ...]:
    if not isinstance(value, list) or (n is not None and len(value) != n):
        count = f"{n} numbers" if n is not None else "a list of numbers"
        raise DataFormatError(source, field, f"expected {what} as {count}, got {value!r}")
    out = []
    for v in value:
        if not _is_number(v):
            raise DataFormatError(source, field, f"expected numbers ({what}), got {v!r} in {value!r}")
        try:
            out.append(coordinate_m(v, what))
        except InputError as exc:
            raise DataFormatError(source, field, f"{exc}; fix or drop the object") from exc
    return tuple(out)


def _string(doc: dict[str, Any], key: str, source: str, field: str) -> str:
    value = doc[key]
    if not isinstance(value, str) or not value:
        raise DataFormatError(source, field, f"expected a non-empty string, got {value!r}")
    return value


def _check_fields(doc: dict[str, Any], required: tuple[str, ...], optional: tuple[str, ...],
                  source: str, prefix: str) -> None:
    for key in required:
        if key not in doc:
            raise DataFormatError(source, f"{prefix}{key}", "missing")
    allowed = set(required) | set(optional)
    for key in doc:
        if key not in allowed:
            raise DataFormatError(
                source, f"{prefix}{key}", f"unknown field; expected only {', '.join(required + optional)}"
            )


def _vocabulary_name(check: Any, name: str, source: str, field: str) -> str:
    try:
        return str(check(name))
    except UnknownLabelError as exc:
        hint = f"; nearest names: {', '.join(exc.suggestions)}" if exc.suggestions else ""
        raise DataFormatError(
            source, field, f"unknown {exc.kind} {name!r}{hint}; use a name of the places vocabulary"
        ) from exc


def place_from_dict(doc: object, source: str = "<place>", vocabulary: PlacesVocabulary | None = None
                    ) -> LabelledPlace:
    """Validate a decoded place document and build the :class:`LabelledPlace`."""
    vocab = vocabulary if vocabulary is not None else load_places_vocabulary()
    if not isinstance(doc, dict):
        raise DataFormatError(source, "<document>", f"expected a JSON object, got {type(doc).__name__}")
    if "format" not in doc:
        raise DataFormatError(source, "format", f"missing; expected {PLACE_FORMAT!r}")
    if doc["format"] != PLACE_FORMAT:
        raise DataFormatError(
            source, "format", f"expected {PLACE_FORMAT!r}, got {doc['format']!r}; convert the file or use a "
            "reader for that version"
        )
    _check_fields(doc, _TOP_FIELDS, _OPTIONAL_TOP_FIELDS, source, "")
    place_id = _string(doc, "place_id", source, "place_id")
    place_type = _vocabulary_name(vocab.check_place_type, _string(doc, "place_type", source, "place_type"),
                                  source, "place_type")
    split = doc["split"]
    if split not in SPLITS:
        raise DataFormatError(source, "split", f"expected 'train' or 'test', got {split!r}")
    polygon: tuple[tuple[float, float], ...] | None = None
    if "polygon" in doc:
        raw = doc["polygon"]
        if not isinstance(raw, list) or len(raw) < 3:
            raise DataFormatError(source, "polygon", f"expected at least 3 [x, y] vertices, got {raw!r}")
        vertices = []
        for i, v in enumerate(raw):
            vx, vy = _numbers(v, 2, source, f"polygon[{i}]", "a vertex [x, y] in metres")
            vertices.append((vx, vy))
        polygon = tuple(vertices)
    raw_objects = doc["objects"]
    if not isinstance(raw_objects, list):
        raise DataFormatError(source, "objects", f"expected a list of objects, got {type(raw_objects).__name__}")
    objects: list[LabelledObject] = []
    first_index: dict[ObjectId, int] = {}
    group_concept: dict[ObjectId, tuple[str, int]] = {}
    for i, item in enumerate(raw_objects):
        prefix = f"objects[{i}]"
        if not isinstance(item, dict):
            raise DataFormatError(source, prefix, f"expected a JSON object, got {item!r}")
        _check_fields(item, _OBJECT_FIELDS, (), source, prefix + ".")
        oid = item["id"]
        if not _is_id(oid):
            raise DataFormatError(source, f"{prefix}.id",
                                  f"expected an integer or a non-empty string, got {oid!r}")
        if oid in first_index:
            raise DataFormatError(source, f"{prefix}.id",
                                  f"duplicate id {oid!r} (first at objects[{first_index[oid]}]); ids are unique")
        first_index[oid] = i
        label = _vocabulary_name(vocab.check_label, _string(item, "label", source, f"{prefix}.label"),
                                 source, f"{prefix}.label")
        position = _numbers(item["position"], 3, source, f"{prefix}.position", "a position [x, y, z] in metres")
        group, concept = item["group"], item["concept"]
        if group is not None and not _is_id(group):
            raise DataFormatError(source, f"{prefix}.group",
                                  f"expected a group id (an integer or a non-empty string) or null, got {group!r}")
        if concept is not None:
            if not isinstance(concept, str):
                raise DataFormatError(source, f"{prefix}.concept", f"expected a concept name or null, got {concept!r}")
            concept = _vocabulary_name(vocab.check_concept, concept, source, f"{prefix}.concept")
        if (group is None) != (concept is None):
            have = "a group but no concept" if concept is None else "a concept but no group"
            raise DataFormatError(source, f"{prefix}.{'concept' if concept is None else 'group'}",
                                  f"object has {have}; a grouped object has both, a free-standing one neither")
        if group is not None:
            assert concept is not None
            seen = group_concept.setdefault(group, (concept, i))
            if seen[0] != concept:
                raise DataFormatError(
                    source, f"{prefix}.concept",
                    f"group {group!r} has concept {concept!r} here but {seen[0]!r} at objects[{seen[1]}]; "
                    "the objects of one group share one concept"
                )
        x, y, z = position
        objects.append(LabelledObject(id=oid, label=label, position=(x, y, z), group=group, concept=concept))
    return LabelledPlace(place_id=place_id, place_type=place_type, split=split, objects=tuple(objects),
                         polygon_xy=polygon)


def place_from_json(text: str, source: str = "<place>", vocabulary: PlacesVocabulary | None = None
                    ) -> LabelledPlace:
    """Parse and validate the text of a place file; ``source`` names it in error messages."""
    return place_from_dict(loads(text, source), source, vocabulary)


def load_place(path: str | os.PathLike[str], vocabulary: PlacesVocabulary | None = None) -> LabelledPlace:
    """Load and validate one place file."""
    return place_from_json(read_text_file(path, what="place file"), str(path), vocabulary)


def load_places(directory: str | os.PathLike[str], vocabulary: PlacesVocabulary | None = None
                ) -> list[LabelledPlace]:
    """Load every ``*.json`` place file of ``directory``, sorted by place_id.

    Each file must be named ``<place_id>.json``, and place ids are unique.
    """
    folder = Path(directory)
    if not folder.is_dir():
        raise DataFormatError(str(folder), "<directory>", "not a directory; pass the folder of place files")
    paths = sorted(folder.glob("*.json"))
    if not paths:
        raise DataFormatError(str(folder), "<directory>", "holds no place files (*.json)")
    places: dict[str, tuple[LabelledPlace, Path]] = {}
    for path in paths:
        place = load_place(path, vocabulary)
        if place.place_id != path.stem:
            raise DataFormatError(str(path), "place_id",
                                  f"{place.place_id!r} does not match the file name; name the file "
                                  f"{place.place_id}.json")
        places[place.place_id] = (place, path)
    return [places[k][0] for k in sorted(places)]


def _object_doc(obj: LabelledObject) -> dict[str, Any]:
    return {"id": obj.id, "label": obj.label, "position": [float(v) for v in obj.position],
            "group": obj.group, "concept": obj.concept}


def place_to_dict(place: LabelledPlace, vocabulary: PlacesVocabulary | None = None) -> dict[str, Any]:
    """The place as a JSON-ready document (validated against ``vocabulary``, default the places one: the same
    checks as :func:`load_place`)."""
    doc: dict[str, Any] = {"format": PLACE_FORMAT, "place_id": place.place_id, "place_type": place.place_type,
                           "split": place.split}
    if place.polygon_xy is not None:
        doc["polygon"] = [[float(x), float(y)] for x, y in place.polygon_xy]
    doc["objects"] = [_object_doc(o) for o in place.objects]
    place_from_dict(doc, f"<place {place.place_id!r}>", vocabulary)
    return doc


def place_to_json(place: LabelledPlace, vocabulary: PlacesVocabulary | None = None) -> str:
    """The canonical text of a place file: one object per line, floats as Python's shortest repr.

    The place is validated first, so what is saved loads again and equals ``place``.
    """
    doc = place_to_dict(place, vocabulary)
    lines = ["{"]
    for key, value in doc.items():
        if key != "objects":
            lines.append(f"  {json.dumps(key)}: {json.dumps(value, separators=(', ', ': '))},")
    rows = [f"    {json.dumps(o, separators=(', ', ': '), allow_nan=False)}" for o in doc["objects"]]
    if rows:
        lines += ['  "objects": [', ",\n".join(rows), "  ]"]
    else:
        lines.append('  "objects": []')
    lines.append("}")
    return "\n".join(lines) + "\n"


def save_place(place: LabelledPlace, path: str | os.PathLike[str],
               vocabulary: PlacesVocabulary | None = None) -> None:
    """Validate ``place`` and write it to ``path`` atomically (temporary file, then rename)."""
    atomic_write_text(path, place_to_json(place, vocabulary))
