"""A scene record read from JSON (``datasets/tabletop/scenes.json`` or a user's file) as :class:`SceneEvidence`."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..bounds import position_m
from ..errors import DataFormatError, InputError
from ..vocabulary import load_tabletop_vocabulary
from .evidence import SceneEvidence, effects_array

__all__ = ["evidence_from_json", "scene_positions"]


def evidence_from_json(doc: Any, source: str = "<scene>") -> SceneEvidence:
    """A scene record as in ``datasets/tabletop/scenes.json`` (labels, if present, are ignored):
    ``{"objects": [{"id", "entity": [91]}, ...], "pairs": [{"first", "second", "features": [135],
    "features_reversed": [135]}, ...]}`` with every unordered pair once. An object may carry ``"effects":
    {verb: [66 numbers]}``, the effect vectors of the behaviours applied to it (evidence for its verbs)."""
    voc = load_tabletop_vocabulary()
    if not isinstance(doc, dict) or not isinstance(doc.get("objects"), list) or not isinstance(doc.get("pairs"), list):
        raise DataFormatError(source, "<scene>", "expected an object with lists 'objects' and 'pairs'")
    try:
        ids = tuple(int(o["id"]) for o in doc["objects"])
        entity = np.array([o["entity"] for o in doc["objects"]], dtype=np.float64)
    except (KeyError, TypeError, ValueError) as exc:
        raise DataFormatError(source, "objects", f"every object needs an 'id' and an 'entity' vector ({exc})") from exc
    first_at: dict[int, int] = {}
    for k, oid in enumerate(ids):
        if oid in first_at:
            raise DataFormatError(source, f"objects[{k}].id", f"duplicate object id {oid} (first at "
                                  f"objects[{first_at[oid]}]); ids are unique within a scene")  # fmt: skip
        first_at[oid] = k
    scene_positions(doc, source)
    n = len(ids)
    if n < 1:
        raise DataFormatError(source, "objects", "a scene needs at least one object, got none")
    if entity.shape != (n, voc.entity_length) or not np.isfinite(entity).all():
        raise DataFormatError(source, "objects[].entity", f"expected {voc.entity_length} finite numbers per object")
    pos = {oid: k for k, oid in enumerate(ids)}
    pf = np.full((n, n, voc.spatial_length), np.nan)
    for k, p in enumerate(doc["pairs"]):
        try:
            i, j = pos[int(p["first"])], pos[int(p["second"])]
            pf[i, j] = np.asarray(p["features"], dtype=np.float64)
            pf[j, i] = np.asarray(p["features_reversed"], dtype=np.float64)
        except (KeyError, TypeError, ValueError) as exc:
            raise DataFormatError(
                source,
                f"pairs[{k}]",
                f"needs 'first', 'second' (scene object ids), 'features' and "
                f"'features_reversed' ({voc.spatial_length} numbers each): {exc}",
            ) from exc
    off = ~np.eye(n, dtype=bool)
    if np.isnan(pf[off]).any():
        missing = [(ids[i], ids[j]) for i in range(n) for j in range(i + 1, n) if np.isnan(pf[i, j]).any()]
        raise DataFormatError(source, "pairs", f"missing or non-finite features for pairs {missing[:5]}")
    pf[~off] = 0.0
    effects: dict[int, dict[str, Any]] = {}
    for k, o in enumerate(doc["objects"]):
        applied = o.get("effects")
        if applied is None:
            continue
        if not isinstance(applied, dict):
            raise DataFormatError(source, f"objects[{k}].effects", "expected an object {verb: [66 numbers]}")
        effects[ids[k]] = applied
    try:
        eff = effects_array(ids, effects)
    except (InputError, TypeError, ValueError) as exc:
        raise DataFormatError(source, "objects[].effects", str(exc)) from exc
    return SceneEvidence(ids, entity, pf, eff)


def scene_positions(doc: Any, source: str = "<scene>") -> dict[int, tuple[float, float, float]]:
    """The objects' positions (metres; an object without ``position`` takes the first three entity
    numbers), each checked: three finite coordinates within the library's bound."""
    if not isinstance(doc, dict) or not isinstance(doc.get("objects"), list):
        raise DataFormatError(source, "<scene>", "expected an object with a list 'objects'")
    out = {}
    for k, o in enumerate(doc["objects"]):
        where = f"objects[{k}]"
        if not isinstance(o, dict) or "id" not in o:
            raise DataFormatError(source, where, "expected an object with an 'id'")
        key = "position" if o.get("position") is not None else "entity"
        raw = o.get(key)
        try:
            out[int(o["id"])] = position_m(raw if key == "position" else list(raw or [])[:3], "the position")
        except (InputError, TypeError, ValueError) as exc:
            raise DataFormatError(source, f"{where}.{key}", str(exc)) from exc
    return out
