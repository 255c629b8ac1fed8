"""Noun and adjective detectors taught how training objects look in robot-regime scenes.

The training objects are measured alone at the table centre; a robot sees them in a crowded scene, partly
hidden, far and near, through the scene's own segmentation. Calibration percepts are robot-regime scenes of
the *training* objects (calibration seeds, never test seeds or test objects): every percept that is one
object — it hosts exactly one true object and at least ``min_share`` of its pixels are that object's —
joins the training objects as another instance of its noun and adjectives. :func:`refit_on_percepts` then
refits the noun and adjective detectors (prototypes and calibration) on both; relations and verbs are left
as they are.

File (``robot_calibration.json`` in a dataset folder, written by ``tools/make_robot_calibration.py``):
``{"format": "semantic_map.tabletop_robot_calibration/1", "seeds": [...], "percepts": [{"noun",
"adjectives": {"hard|soft": "hard", ...}, "entity": [91]}]}``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import DataFormatError, InputError
from ..jsonio import load_json_file
from ..tabletop_data import FLOAT_DECIMALS, FrozenMap
from ..tabletop_data.percepts import PerceivedScene
from ..vocabulary import load_tabletop_vocabulary
from .interpret import TabletopWebModel

__all__ = [
    "CALIBRATION_FILE",
    "CALIBRATION_FORMAT",
    "CalibrationPercept",
    "calibration_percepts",
    "dump_calibration",
    "load_calibration",
    "refit_on_percepts",
]

CALIBRATION_FORMAT = "semantic_map.tabletop_robot_calibration/1"
CALIBRATION_FILE = "robot_calibration.json"


@dataclass(frozen=True)
class CalibrationPercept:
    """One percept of a training object seen in a robot-regime scene."""

    noun: str
    adjectives: Mapping[str, str]  # "hard|soft" -> "hard"
    entity: np.ndarray  # 91

    @property
    def adjective_labels(self) -> tuple[str, ...]:
        return tuple(self.adjectives.values())


def calibration_percepts(scenes: Iterable[PerceivedScene], min_share: float = 0.9) -> tuple[CalibrationPercept, ...]:
    """The percepts of ``scenes`` that are one object (see the module docstring), in scene and percept order."""
    if not 0.5 < min_share <= 1.0:
        raise InputError(f"min_share must lie in (0.5, 1], got {min_share!r}")
    out = []
    for s in scenes:
        for p in s.percepts.objects:
            rep = s.represented(p.id)
            own = s.owners[p.id]
            if len(rep) != 1:
                continue
            (oid,) = rep
            if own.get(oid, 0) < min_share * sum(own.values()):
                continue
            t = s.truth.object(oid)
            entity = np.asarray(p.entity, dtype=np.float64)
            out.append(CalibrationPercept(t.noun, FrozenMap(dict(t.adjectives)), entity))
    return tuple(out)


def refit_on_percepts(
    model: TabletopWebModel, training_objects: Sequence[Any], percepts: Sequence[CalibrationPercept]
) -> TabletopWebModel:
    """Refit ``model``'s noun and adjective detectors on the training objects (``split == "train"``) and the
    calibration percepts (in place; returns the model)."""
    if not percepts:
        raise InputError("no calibration percepts; generate them with tools/make_robot_calibration.py")
    train = [o for o in training_objects if getattr(o, "split", "train") == "train"]
    model.detectors.fit_entity_detectors([*train, *percepts])
    model.n_calibration_percepts_ = len(percepts)  # type: ignore[attr-defined]
    return model


def dump_calibration(percepts: Iterable[CalibrationPercept], seeds: Sequence[int]) -> dict[str, Any]:
    """The calibration file's document."""
    return {
        "format": CALIBRATION_FORMAT,
        "seeds": [int(s) for s in seeds],
        "percepts": [
            {
                "noun": p.noun,
                "adjectives": dict(p.adjectives),
                "entity": [round(float(v), FLOAT_DECIMALS) + 0.0 for v in p.entity],
            }
            for p in percepts
        ],
    }


def load_calibration(path: str | Path) -> tuple[CalibrationPercept, ...]:
    """Read a calibration file (see the module docstring)."""
    voc = load_tabletop_vocabulary()
    doc = load_json_file(path, what="robot calibration file")
    where = str(path)
    if not isinstance(doc, dict) or doc.get("format") != CALIBRATION_FORMAT:
        raise DataFormatError(where, "format", f"expected {CALIBRATION_FORMAT!r}; regenerate the file")
    out = []
    for k, raw in enumerate(doc.get("percepts", [])):
        try:
            entity = np.asarray(raw["entity"], dtype=np.float64)
            noun, adjectives = str(raw["noun"]), FrozenMap({str(a): str(v) for a, v in raw["adjectives"].items()})
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise DataFormatError(where, f"percepts[{k}]", f"expected noun, adjectives and entity: {exc!r}") from exc
        if entity.shape != (voc.entity_length,) or not np.all(np.isfinite(entity)):
            raise DataFormatError(where, f"percepts[{k}].entity", f"expected {voc.entity_length} finite numbers")
        if noun not in voc.nouns:
            raise DataFormatError(where, f"percepts[{k}].noun", f"unknown noun {noun!r}; expected one of {voc.nouns}")
        out.append(CalibrationPercept(noun, adjectives, entity))
    return tuple(out)
