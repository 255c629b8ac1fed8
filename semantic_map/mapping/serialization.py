"""The JSON map file (format ``semantic_map.map/2``): deterministic and lossless.

Shape (issue 3) plus the keys that make it lossless::

    {"format": "semantic_map.map/2", "frame": "map",
     "objects": [{"id", "label", "position": [x, y, z], "sightings", "group", "score" (mean), "max_score",
                  "first_stamp", "last_stamp", "box": null | {"size_m": [x, y, z], "quat_xyzw": [x, y, z, w]},
                  "fusion": {"weight", "score_sum"[, "information"][, "box": {"weight", "orientation_sum"}]}}],
     "groups":  [{"id", "concept", "outcome", "posterior": {concept: p}, "objects": [ids], "accepted",
                  "place", "centroid", "cluster_concept", "centroid_sum"}],
     "places":  [{"id", "type", "outcome", "accepted", "posterior": {type: p}, "groups": [ids]}],
     "trajectory": [[t, x, y, z], ...],
     "doors": [{"id", "label", "position", "sightings", "normal", "entry", "max_score", "first_stamp",
                "last_stamp", "fusion"}],
     "unknown_labels": {label: n},
     "state": {"models": {"variant", "vocabulary_digest"}, "params", "unknown", "label_map",
               "room_polygons", "next_object_id", "next_group_id", "next_door_id",
               "segmentation": {"parent", "place_of_root", "next_place", "current", "crossings"}}}

Floats are written with Python's shortest round-trip repr, so positions and centroid sums come back bit
for bit; ``groups`` and ``places`` decisions are recomputed from the models on load (the same models
give the same numbers), so ``to_json(from_json(s)) == s``. Version 2 added the objects' ``box`` (the fused
box, centred at ``position``; ``orientation_sum`` is Σ w q qᵀ, 10 numbers); version 1 files (no boxes)
are still read (:func:`semantic_map.mapping.map_reader.map_from_json`).
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

from .fusion import Track

if TYPE_CHECKING:
    from .semantic_map import SemanticMap

__all__ = ["MAP_FORMAT", "READABLE_FORMATS", "map_to_doc", "map_to_json"]

MAP_FORMAT = "semantic_map.map/2"
READABLE_FORMATS = ("semantic_map.map/1", MAP_FORMAT)


# ------------------------------------------------------------------------------------------------ write
def _track_doc(t: Track) -> dict[str, Any]:
    fusion: dict[str, Any] = {"weight": t.weight, "score_sum": t.score_sum}
    if t.information is not None:
        fusion["information"] = list(t.information)
    if t.box is not None:
        fusion["box"] = {"weight": t.box.weight, "orientation_sum": list(t.box.acc)}
    return {
        "max_score": t.max_score,
        "first_stamp": t.first_stamp,
        "last_stamp": t.last_stamp,
        "fusion": fusion,
    }


def _box_doc(t: Track) -> dict[str, Any] | None:
    if t.box is None:
        return None
    h = t.box.half
    return {"size_m": [2.0 * h[0], 2.0 * h[1], 2.0 * h[2]], "quat_xyzw": list(t.box.quat_xyzw)}


def map_to_doc(smap: SemanticMap) -> dict[str, Any]:
    """The JSON document of a map (plain dicts, lists, strings and floats)."""
    fuser, clusterer, seg = smap._fuser, smap._clusterer, smap._doorseg
    objects = []
    for o in smap.objects:
        t = fuser.tracks[o.id]
        objects.append(
            {"id": o.id, "label": o.label, "position": list(o.position), "sightings": o.sightings,
             "group": o.group, "score": o.score, "box": _box_doc(t), **_track_doc(t)}
        )  # fmt: skip
    groups = []
    for g in smap.groups:
        st = clusterer.state(g.id)
        groups.append(
            {"id": g.id, "concept": g.concept, "outcome": g.outcome.value, "posterior": dict(g.posterior),
             "objects": list(g.objects), "accepted": list(g.accepted), "place": g.place,
             "centroid": list(g.centroid), "cluster_concept": st.concept,
             "centroid_sum": [st.sum_x, st.sum_y, st.sum_z]}
        )  # fmt: skip
    places = [
        {"id": p.id, "type": p.type, "outcome": p.outcome.value, "accepted": list(p.accepted),
         "posterior": dict(p.posterior), "groups": list(p.groups)}
        for p in smap.places
    ]  # fmt: skip
    doors = []
    for d in smap.doors:
        t = seg.fuser.tracks[d.id]
        entry = seg.passes[d.id].entry
        doors.append(
            {"id": d.id, "label": d.label, "position": list(d.position), "sightings": d.sightings,
             "normal": None if d.normal_xy is None else list(d.normal_xy),
             "entry": None if entry is None else list(entry), **_track_doc(t)}
        )  # fmt: skip
    polygons = None if smap._polygons is None else [[list(v) for v in poly] for poly in smap._polygons.polygons]
    state = {
        "models": {"variant": smap.models.variant, "vocabulary_digest": smap.models.vocabulary_digest},
        "params": smap.params.to_dict(),
        "unknown": smap._unknown_mode.value,
        "label_map": smap._label_map,
        "room_polygons": polygons,
        "next_object_id": fuser.next_id,
        "next_group_id": clusterer.next_group_id,
        "next_door_id": seg.fuser.next_id,
        "segmentation": {
            "parent": [[k, v] for k, v in sorted(seg.parent.items())],
            "place_of_root": [[k, v] for k, v in sorted(seg.place_of_root.items())],
            "next_place": seg.next_place,
            "current": seg.current,
            "crossings": [[c.door, c.stamp, c.from_place, c.to_place] for c in seg.crossings],
        },
    }
    return {
        "format": MAP_FORMAT,
        "frame": smap.params.frame,
        "objects": objects,
        "groups": groups,
        "places": places,
        "trajectory": [list(p) for p in smap._trajectory],
        "doors": doors,
        "unknown_labels": dict(smap._unknown),
        "state": state,
    }


def map_to_json(smap: SemanticMap) -> str:
    return json.dumps(map_to_doc(smap), separators=(",", ":"), allow_nan=False) + "\n"


# ------------------------------------------------------------------------------------------------ read
