"""The robot-regime calibration file: which percepts and pairs of calibration scenes teach the detectors, and the
file that carries them (``robot_calibration.json`` in a dataset folder, written by
``tools/make_robot_calibration.py``; the fitting is :mod:`.robot_calibration` and :mod:`.relation_calibration`).

A calibration percept is one object: it hosts exactly one true object and at least ``min_share`` of its pixels are
that object's. A calibration pair is two calibration percepts of one scene, with the truth of their objects on
each axis ("first REL second"): how pairs of real percepts stand against the relation truth.

Format ``semantic_map.tabletop_robot_calibration/4``: ``{"format", "seeds": [...], "percepts": [{"noun",
"adjectives": {"hard|soft": "hard", ...}, "object": id, "centre_offset": [dx, dy, dz], "entity": [91]}], "pairs":
[[first, second, vertical, lateral, depth]]}`` (``object``: the training object the percept shows;
``centre_offset``: the percept's bounding-box centre minus the object's, m, robot frame; a pair names two percepts
by their index in ``percepts`` and gives the truth of "first REL second" on the vertical, lateral and depth axes,
e.g. ``[3, 5, "neither", "left", "behind"]``). Format ``/3`` files (no pairs) are read too and leave the relation
detectors as trained; ``/2`` files (no offsets either) get no sight bias; ``/1`` files (no objects) no
temperatures.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import DataFormatError, InputError
from ..jsonio import load_json_file
from ..tabletop_data import FLOAT_DECIMALS, NEITHER, Axis, FrozenMap, json_text, relation_axis
from ..tabletop_data.percepts import PerceivedScene
from ..vocabulary import load_tabletop_vocabulary

__all__ = [
    "CALIBRATION_FILE",
    "CALIBRATION_FORMAT",
    "CalibrationFile",
    "CalibrationPair",
    "CalibrationPercept",
    "calibration_pairs",
    "calibration_percepts",
    "calibration_text",
    "dump_calibration",
    "load_calibration",
    "load_calibration_file",
]

CALIBRATION_FORMAT = "semantic_map.tabletop_robot_calibration/4"
_READABLE_FORMATS = (
    "semantic_map.tabletop_robot_calibration/1",
    "semantic_map.tabletop_robot_calibration/2",
    "semantic_map.tabletop_robot_calibration/3",
    CALIBRATION_FORMAT,
)
CALIBRATION_FILE = "robot_calibration.json"
#: the axes of a pair record, in file order
PAIR_AXES = (Axis.VERTICAL, Axis.LATERAL, Axis.DEPTH)


@dataclass(frozen=True)
class CalibrationPercept:
    """One percept of a training object seen in a robot-regime scene."""

    noun: str
    adjectives: Mapping[str, str]  # "hard|soft" -> "hard"
    entity: np.ndarray  # 91
    object_id: int | None = None  # the training object it shows (None: not recorded, a format /1 file)
    #: perceived minus true centre (m, robot frame; None: not recorded, a format /1 or /2 file)
    centre_offset_m: np.ndarray | None = None

    @property
    def adjective_labels(self) -> tuple[str, ...]:
        return tuple(self.adjectives.values())


@dataclass(frozen=True)
class CalibrationPair:
    """Two calibration percepts of one scene (indices into the file's percepts) and the truth of "first REL
    second" on each axis (``Axis`` value -> relation or ``"neither"``)."""

    first: int
    second: int
    axes: Mapping[str, str]


@dataclass(frozen=True)
class CalibrationFile:
    """What a calibration file holds."""

    seeds: tuple[int, ...]
    percepts: tuple[CalibrationPercept, ...]
    pairs: tuple[CalibrationPair, ...] = ()


def _one_object_percepts(scene: PerceivedScene, min_share: float) -> Iterator[tuple[int, int]]:
    """(percept id, object id) of the scene's percepts that are one object, in percept order."""
    for p in scene.percepts.objects:
        rep = scene.represented(p.id)
        own = scene.owners[p.id]
        if len(rep) != 1:
            continue
        (oid,) = rep
        if own.get(oid, 0) >= min_share * sum(own.values()):
            yield p.id, oid


def _check_share(min_share: float) -> None:
    if not 0.5 < min_share <= 1.0:
        raise InputError(f"min_share must lie in (0.5, 1], got {min_share!r}")


def calibration_percepts(scenes: Iterable[PerceivedScene], min_share: float = 0.9) -> tuple[CalibrationPercept, ...]:
    """The percepts of ``scenes`` that are one object (see the module docstring), in scene and percept order."""
    _check_share(min_share)
    position = slice(*load_tabletop_vocabulary().entity_blocks["position_xyz"])
    out = []
    for s in scenes:
        for pid, oid in _one_object_percepts(s, min_share):
            t = s.truth.object(oid)
            entity = np.asarray(s.percepts.object(pid).entity, dtype=np.float64)
            offset = entity[position] - np.asarray(t.position, dtype=np.float64)
            out.append(CalibrationPercept(t.noun, FrozenMap(dict(t.adjectives)), entity, int(oid), offset))
    return tuple(out)


def calibration_pairs(
    scenes: Iterable[PerceivedScene], min_share: float = 0.9, start: int = 0
) -> tuple[CalibrationPair, ...]:
    """Every pair of one-object percepts within a scene of ``scenes``, their indices those of
    :func:`calibration_percepts` of the same scenes plus ``start`` (the percepts listed before them), with their
    objects' truth (earlier percept first)."""
    _check_share(min_share)
    if start < 0:
        raise InputError(f"start must be >= 0, got {start!r}")
    out = []
    for s in scenes:
        chosen = list(_one_object_percepts(s, min_share))
        for a in range(len(chosen)):
            for b in range(a + 1, len(chosen)):
                oa, ob = chosen[a][1], chosen[b][1]
                pair = s.truth.pair(oa, ob)
                axes = {axis.value: pair.value(axis, oa) for axis in PAIR_AXES}
                out.append(CalibrationPair(start + a, start + b, FrozenMap(axes)))
        start += len(chosen)
    return tuple(out)


def dump_calibration(
    percepts: Iterable[CalibrationPercept], seeds: Sequence[int], pairs: Iterable[CalibrationPair] = ()
) -> dict[str, Any]:
    """The calibration file's document."""
    return {
        "format": CALIBRATION_FORMAT,
        "seeds": [int(s) for s in seeds],
        "percepts": [
            {
                "noun": p.noun,
                "adjectives": dict(p.adjectives),
                **({} if p.object_id is None else {"object": int(p.object_id)}),
                **(
                    {}
                    if p.centre_offset_m is None
                    else {"centre_offset": [round(float(v), FLOAT_DECIMALS) + 0.0 for v in p.centre_offset_m]}
                ),
                "entity": [round(float(v), FLOAT_DECIMALS) + 0.0 for v in p.entity],
            }
            for p in percepts
        ],
        "pairs": [[int(q.first), int(q.second), *(q.axes[a.value] for a in PAIR_AXES)] for q in pairs],
    }


def calibration_text(doc: Mapping[str, Any]) -> str:
    """The calibration document as JSON text: one percept per line (:func:`~semantic_map.tabletop_data.json_text`'s
    rule for lists), the pairs twenty to a line; deterministic, keys sorted."""
    head = json.dumps({k: v for k, v in doc.items() if k not in ("percepts", "pairs")}, sort_keys=True, allow_nan=False)
    pairs = doc.get("pairs", [])
    rows = ",\n  ".join(json.dumps(pairs[k : k + 20], allow_nan=False)[1:-1] for k in range(0, len(pairs), 20))
    return (
        head[:-1]
        + ', "percepts": '
        + json_text(list(doc["percepts"]), sort_keys=True).rstrip("\n")
        + (', "pairs": [\n  ' + rows + "\n]" if pairs else ', "pairs": []')
        + "}\n"
    )


def load_calibration(path: str | Path) -> tuple[CalibrationPercept, ...]:
    """The percepts of a calibration file (see the module docstring)."""
    return load_calibration_file(path).percepts


def load_calibration_file(path: str | Path) -> CalibrationFile:
    """Read a calibration file (see the module docstring)."""
    voc = load_tabletop_vocabulary()
    doc = load_json_file(path, what="robot calibration file")
    where = str(path)
    if not isinstance(doc, dict) or doc.get("format") not in _READABLE_FORMATS:
        raise DataFormatError(where, "format", f"expected {CALIBRATION_FORMAT!r}; regenerate the file")
    version = _READABLE_FORMATS.index(doc["format"]) + 1
    needs_object, needs_offset = version >= 2, version >= 3
    out = []
    for k, raw in enumerate(doc.get("percepts", [])):
        try:
            entity = np.asarray(raw["entity"], dtype=np.float64)
            noun, adjectives = str(raw["noun"]), FrozenMap({str(a): str(v) for a, v in raw["adjectives"].items()})
            object_id = int(raw["object"]) if needs_object else None
            offset = np.asarray(raw["centre_offset"], dtype=np.float64) if needs_offset else None
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            fields = ", ".join(["noun", "adjectives", *(["object"] if needs_object else [])])
            fields += ", centre_offset and entity" if needs_offset else " and entity"
            raise DataFormatError(where, f"percepts[{k}]", f"expected {fields}: {exc!r}") from exc
        if entity.shape != (voc.entity_length,) or not np.all(np.isfinite(entity)):
            raise DataFormatError(where, f"percepts[{k}].entity", f"expected {voc.entity_length} finite numbers")
        if offset is not None and (offset.shape != (3,) or not np.all(np.isfinite(offset))):
            raise DataFormatError(where, f"percepts[{k}].centre_offset", "expected 3 finite numbers (m)")
        if noun not in voc.nouns:
            raise DataFormatError(where, f"percepts[{k}].noun", f"unknown noun {noun!r}; expected one of {voc.nouns}")
        out.append(CalibrationPercept(noun, adjectives, entity, object_id, offset))
    pairs = _pairs(doc.get("pairs", []) if version >= 4 else [], len(out), where)
    seeds = tuple(int(s) for s in doc.get("seeds", []))
    return CalibrationFile(seeds, tuple(out), pairs)


def _pairs(raw: Any, n_percepts: int, where: str) -> tuple[CalibrationPair, ...]:
    voc = load_tabletop_vocabulary()
    allowed = {a: {NEITHER, *(r for r in voc.spatial_relations if relation_axis(r) == a)} for a in PAIR_AXES}
    if not isinstance(raw, list):
        raise DataFormatError(where, "pairs", "expected a list of [first, second, vertical, lateral, depth]")
    out = []
    for k, row in enumerate(raw):
        ok = isinstance(row, list) and len(row) == 5 and all(isinstance(i, int) for i in row[:2])
        if not ok or not all(0 <= i < n_percepts for i in row[:2]) or row[0] == row[1]:
            raise DataFormatError(
                where, f"pairs[{k}]", f"expected [first, second, vertical, lateral, depth] with two distinct percept "
                f"indices in 0..{n_percepts - 1}, got {row!r}"
            )
        axes = {a.value: str(v) for a, v in zip(PAIR_AXES, row[2:], strict=True)}
        for a in PAIR_AXES:
            if axes[a.value] not in allowed[a]:
                raise DataFormatError(
                    where, f"pairs[{k}]", f"{a.value} {axes[a.value]!r} is not one of {sorted(allowed[a])}"
                )
        out.append(CalibrationPair(int(row[0]), int(row[1]), FrozenMap(axes)))
    return tuple(out)
