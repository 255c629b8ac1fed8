"""The semantic map as a networkx graph: objects -> groups -> places -> the building, doors between places.

``to_networkx(source)`` takes a :class:`~semantic_map.mapping.SemanticMap` or its JSON document
(``semantic_map.map/1`` or ``/2``, parsed), so a saved map exports without its models. The graph is a
``networkx.DiGraph``:

- nodes ``object/<id>``: ``kind="object"``, ``id``, ``label`` (object type), ``position`` (x, y, z) and
  ``x``, ``y``, ``z`` (metres, map frame), ``sightings``, ``score`` (mean detection score),
  ``first_stamp``, ``last_stamp``, ``group``, and ``box`` — ``{"center": [x, y, z], "size_m": [dx, dy, dz],
  "quat_xyzw": [x, y, z, w]}`` — where the map knows the object's box;
- nodes ``group/<id>``: ``kind="group"``, ``id``, ``concept`` (None unless classified), ``outcome``,
  ``accepted``, ``posterior`` {concept: P(c=1 | objects)}, ``centroid``/``x``/``y``/``z``, ``place``;
- nodes ``place/<id>``: ``kind="place"``, ``id``, ``type`` (the classified place type or ``"unknown"``),
  ``outcome``, ``accepted``, ``posterior`` {type: p}, ``polygon`` [[x, y], ...] (the room outline when the map
  was given room polygons, else the convex hull of its objects grown by ``PLACE_MARGIN_M``; empty for a place
  without objects), ``polygon_source`` (``"room"``, ``"hull"`` or ``"none"``), ``x``, ``y`` (its centre);
- one node ``building/0``: ``kind="building"``, ``frame``;
- edges child -> parent: object -> its group (``kind="in_group"``), group -> its place (``"in_place"``),
  place -> building (``"in_building"``); and one edge per pair of places a door joins, from the lower to
  the higher place id (``kind="door"``, ``doors``: the door ids, ``x``, ``y``, ``z``: the first door's centre).
  A door joins the two places on its sides: with door segmentation, the places of its two crossed sides;
  with room polygons, the rooms whose outlines lie within ``door_half_width_m`` of the door.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from ..errors import InputError
from ..mapping.segmentation import point_in_polygon, side_key
from ..viz.topdown import region_polygon

if TYPE_CHECKING:
    import networkx as nx

    from ..mapping import SemanticMap

__all__ = ["PLACE_MARGIN_M", "building_node", "group_node", "map_doc", "object_node", "place_node", "to_networkx"]

PLACE_MARGIN_M = 0.3  # how far a place's hull reaches past its outermost objects


def object_node(object_id: int) -> str:
    return f"object/{object_id}"


def group_node(group_id: int) -> str:
    return f"group/{group_id}"


def place_node(place_id: int) -> str:
    return f"place/{place_id}"


def building_node() -> str:
    return "building/0"


def _box(position: Sequence[float], value: Any) -> dict[str, list[float]] | None:
    """An object's box as ``{"center", "size_m", "quat_xyzw"}`` from the map file's form
    (``semantic_map.map/2``: ``{"size_m", "quat_xyzw"}``, centred at the object's ``position``); None when
    the object has no box (a ``semantic_map.map/1`` file, or a detector without boxes)."""
    if not isinstance(value, Mapping) or value.get("size_m") is None:
        return None
    try:
        size = [float(v) for v in value["size_m"]]
        quat = [float(v) for v in value.get("quat_xyzw", (0.0, 0.0, 0.0, 1.0))]
    except (TypeError, ValueError):
        return None
    if len(size) != 3 or len(quat) != 4 or not all(math.isfinite(v) for v in (*size, *quat)):
        return None
    return {"center": [float(v) for v in position], "size_m": size, "quat_xyzw": quat}


def map_doc(source: SemanticMap | Mapping[str, Any]) -> dict[str, Any]:
    """The JSON document of ``source`` (a SemanticMap or a parsed map file), each object's ``box`` included
    where the map knows it."""
    if isinstance(source, Mapping):
        if not isinstance(source.get("objects"), list) or not isinstance(source.get("groups"), list):
            raise InputError("a map document needs 'objects' and 'groups' lists (format semantic_map.map/2)")
        return dict(source)
    from ..mapping.serialization import map_to_doc

    return map_to_doc(source)


def _door_adjacency(doc: Mapping[str, Any], places: set[int]) -> dict[tuple[int, int], list[int]]:
    """{(place a, place b) with a < b: [door ids]} (see the module docstring)."""
    state = doc.get("state") or {}
    doors = {d["id"]: d for d in doc.get("doors", [])}
    pairs: dict[tuple[int, int], list[int]] = {}

    def join(a: int | None, b: int | None, door: int) -> None:
        if a is None or b is None or a == b or a not in places or b not in places:
            return
        ids = pairs.setdefault((min(a, b), max(a, b)), [])
        if door not in ids:
            ids.append(door)

    polygons = state.get("room_polygons")
    if polygons:
        reach = float((state.get("params") or {}).get("door_half_width_m", 0.45))
        for d in doors.values():
            x, y = d["position"][0], d["position"][1]
            near = [i for i, poly in enumerate(polygons) if _outline_distance(x, y, poly) <= reach
                    or point_in_polygon(x, y, [tuple(p) for p in poly])]  # fmt: skip
            for k, a in enumerate(near):
                for b in near[k + 1 :]:
                    join(a, b, d["id"])
        return pairs
    seg = state.get("segmentation") or {}
    parent = {int(k): int(v) for k, v in seg.get("parent", [])}
    place_of_root = {int(k): int(v) for k, v in seg.get("place_of_root", [])}

    def place_of(key: int) -> int | None:
        if key not in parent:
            return None
        while parent[key] != key:
            key = parent[key]
        return place_of_root.get(key)

    for crossing in seg.get("crossings", []):
        door = int(crossing[0])
        join(place_of(side_key(door, 1)), place_of(side_key(door, -1)), door)
    return pairs


def _outline_distance(x: float, y: float, polygon: Sequence[Sequence[float]]) -> float:
    best = math.inf
    n = len(polygon)
    for k in range(n):
        (x1, y1), (x2, y2) = polygon[k][:2], polygon[(k + 1) % n][:2]
        dx, dy = x2 - x1, y2 - y1
        L2 = dx * dx + dy * dy
        t = 0.0 if L2 == 0.0 else max(0.0, min(1.0, ((x - x1) * dx + (y - y1) * dy) / L2))
        best = min(best, math.hypot(x1 + t * dx - x, y1 + t * dy - y))
    return best


def to_networkx(source: SemanticMap | Mapping[str, Any]) -> nx.DiGraph:
    """The map as a ``networkx.DiGraph`` (nodes and edges: the module docstring)."""
    import networkx as nx

    doc = map_doc(source)
    g = nx.DiGraph(format="semantic_map.graph/1", frame=doc.get("frame", "map"))
    by_obj = {o["id"]: o for o in doc["objects"]}
    for o in doc["objects"]:
        x, y, z = (float(v) for v in o["position"])
        attrs: dict[str, Any] = {
            "kind": "object", "id": o["id"], "label": o["label"], "position": (x, y, z), "x": x, "y": y, "z": z,
            "sightings": int(o["sightings"]), "score": float(o["score"]), "group": o.get("group"),
            "first_stamp": o.get("first_stamp"), "last_stamp": o.get("last_stamp"),
        }  # fmt: skip
        box = _box((x, y, z), o.get("box"))
        if box is not None:
            attrs["box"] = box
        g.add_node(object_node(o["id"]), **attrs)
    for grp in doc["groups"]:
        cx, cy, cz = (float(v) for v in grp["centroid"])
        pts = [by_obj[i]["position"][:2] for i in grp["objects"] if i in by_obj]
        g.add_node(
            group_node(grp["id"]), kind="group", id=grp["id"], concept=grp.get("concept"), outcome=grp["outcome"],
            accepted=tuple(grp.get("accepted", ())), posterior=dict(grp.get("posterior", {})),
            centroid=(cx, cy, cz), x=cx, y=cy, z=cz, place=grp.get("place"), size=len(grp["objects"]),
            hull=[list(p) for p in region_polygon(pts, 0.0)] if pts else [],
        )  # fmt: skip
        for i in grp["objects"]:
            g.add_edge(object_node(i), group_node(grp["id"]), kind="in_group")
    g.add_node(building_node(), kind="building", id=0, frame=doc.get("frame", "map"))
    polygons = (doc.get("state") or {}).get("room_polygons")
    by_group = {grp["id"]: grp for grp in doc["groups"]}
    for p in doc.get("places", []):
        members = [i for gid in p.get("groups", []) for i in by_group.get(gid, {}).get("objects", [])]
        pts = [by_obj[i]["position"][:2] for i in members if i in by_obj]
        if polygons and 0 <= p["id"] < len(polygons):
            polygon, source_kind = [[float(v) for v in q[:2]] for q in polygons[p["id"]]], "room"
        elif pts:
            polygon, source_kind = [list(q) for q in region_polygon(pts, PLACE_MARGIN_M)], "hull"
        else:
            polygon, source_kind = [], "none"
        ring = polygon or pts
        cx = sum(q[0] for q in ring) / len(ring) if ring else 0.0
        cy = sum(q[1] for q in ring) / len(ring) if ring else 0.0
        g.add_node(
            place_node(p["id"]), kind="place", id=p["id"], type=p.get("type") or "unknown", outcome=p["outcome"],
            accepted=tuple(p.get("accepted", ())), posterior=dict(p.get("posterior", {})), polygon=polygon,
            polygon_source=source_kind, x=cx, y=cy, z=0.0,
        )  # fmt: skip
        g.add_edge(place_node(p["id"]), building_node(), kind="in_building")
    for grp in doc["groups"]:
        if grp.get("place") is not None and g.has_node(place_node(grp["place"])):
            g.add_edge(group_node(grp["id"]), place_node(grp["place"]), kind="in_place")
    doors = {d["id"]: d for d in doc.get("doors", [])}
    for (a, b), ids in sorted(_door_adjacency(doc, {p["id"] for p in doc.get("places", [])}).items()):
        dx, dy, dz = (float(v) for v in doors[ids[0]]["position"]) if ids[0] in doors else (math.nan,) * 3
        g.add_edge(place_node(a), place_node(b), kind="door", doors=tuple(ids), x=dx, y=dy, z=dz)
    return g
