"""The map as a Spark-DSG scene graph (Hydra's ``spark_dsg.DynamicSceneGraph``), built from :func:`to_networkx`.

Layers (Spark-DSG layer ids; a parent sits in a higher layer than its children):

- ``OBJECTS`` (2): one ``ObjectNodeAttributes`` per map object, symbol ``O<id>``; ``name`` the object type,
  ``semantic_label`` its index in the OBJECTS label space, ``position``, ``bounding_box`` (an AABB) where the
  map knows the object's box, ``color`` its group's concept colour; ``metadata``: ``sightings``, ``score``,
  ``group``, ``first_stamp``, ``last_stamp``.
- ``GROUPS`` (3, :data:`GROUPS_LAYER`): one ``SemanticNodeAttributes`` per functional group, symbol ``G<id>``;
  ``name`` its concept (``"none"`` unless classified), ``semantic_label`` the concept's index in the GROUPS
  label space (unset unless classified), ``position`` its centroid, ``bounding_box`` the AABB of its objects;
  ``metadata``: ``outcome``, ``accepted``, ``posterior``. Layer 3 is the layer of Hydra's free-space places,
  which this map does not have; a group, like such a place, sits between the objects and the rooms, and the
  file names the layer ``GROUPS``.
- ``ROOMS`` (4): one ``RoomNodeAttributes`` per place, symbol ``R<id>``; ``name`` the place type (``"unknown"``
  when untyped), ``semantic_label`` its index in the ROOMS label space, ``semantic_class_probabilities`` the
  type posteriors; ``metadata``: ``outcome``, ``accepted``, ``polygon``, ``polygon_source``. Doors join rooms by
  intra-layer edges (``metadata``: ``doors``).
- ``BUILDINGS`` (5): one node ``B0``.

Edges: object -> group -> room -> building (inter-layer), room - room (doors). The label spaces (the
vocabulary's object types, concepts and place types, in vocabulary order, then any other name of the map in
sorted order) are set per layer with ``set_labelspace`` and saved in the graph's metadata.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from ..extras import Extra, import_extra
from ..viz.topdown import concept_colour

if TYPE_CHECKING:
    from ..mapping import SemanticMap

__all__ = ["GROUPS_LAYER", "LAYERS", "labelspaces", "to_spark_dsg"]

GROUPS_LAYER = 3
LAYERS = {"OBJECTS": 2, "GROUPS": GROUPS_LAYER, "ROOMS": 4, "BUILDINGS": 5}
_SYMBOL = {
    "object": ("O", "OBJECTS"), "group": ("G", "GROUPS"), "place": ("R", "ROOMS"), "building": ("B", "BUILDINGS"),
}  # fmt: skip


def _space(known: tuple[str, ...], used: set[str]) -> dict[str, int]:
    names = list(known) + sorted(used - set(known))
    return {n: i for i, n in enumerate(names)}


def labelspaces(g: Any) -> dict[str, dict[str, int]]:
    """{layer name: {name: label}} for the OBJECTS, GROUPS and ROOMS layers of the exported graph ``g``."""
    from ..vocabulary import load_places_vocabulary

    voc = load_places_vocabulary()
    used: dict[str, set[str]] = {"object": set(), "group": set(), "place": set()}
    for _, a in g.nodes(data=True):
        if a["kind"] == "object":
            used["object"].add(a["label"])
        elif a["kind"] == "group" and a.get("concept"):
            used["group"].add(a["concept"])
        elif a["kind"] == "place" and a.get("type") != "unknown":
            used["place"].add(a["type"])
    return {
        "OBJECTS": _space(voc.object_types, used["object"]),
        "GROUPS": _space(voc.concepts, used["group"]),
        "ROOMS": _space(voc.place_types, used["place"]),
    }


def _rgb(concept: str | None) -> Any:
    import numpy as np

    return np.array([round(255 * c) for c in concept_colour(concept)], dtype=np.uint8)


def to_spark_dsg(source: SemanticMap | Mapping[str, Any]) -> Any:
    """The map (a SemanticMap or its JSON document) as a ``spark_dsg.DynamicSceneGraph`` (module docstring)."""
    dsg = import_extra("spark_dsg", Extra.GRAPH, "export --format spark-dsg")
    import numpy as np

    from .graph import to_networkx

    g = to_networkx(source)
    keys = {name: dsg.LayerKey(layer) for name, layer in LAYERS.items()}
    graph = dsg.DynamicSceneGraph(list(keys.values()), keys)
    spaces = labelspaces(g)
    for layer, space in spaces.items():
        graph.set_labelspace(dsg.Labelspace({i: n for n, i in space.items()}), layer)
    concept_of = {n: a.get("concept") for n, a in g.nodes(data=True) if a["kind"] == "group"}

    def aabb(points: list[tuple[float, float, float]]) -> Any:
        lo, hi = np.min(points, axis=0), np.max(points, axis=0)
        return dsg.BoundingBox(np.asarray(hi - lo, dtype=np.float32), np.asarray((hi + lo) / 2, dtype=np.float32))

    symbols: dict[str, Any] = {}
    for node, a in g.nodes(data=True):
        prefix, layer = _SYMBOL[a["kind"]]
        sym = symbols[node] = dsg.NodeSymbol(prefix, int(a["id"]))
        kind = a["kind"]
        if kind == "object":
            attrs = dsg.ObjectNodeAttributes()
            attrs.name = a["label"]
            attrs.semantic_label = spaces["OBJECTS"][a["label"]]
            parent = next(iter(g.successors(node)), None)
            attrs.color = _rgb(concept_of.get(parent) if parent is not None else None)
            if "box" in a:
                attrs.bounding_box = dsg.BoundingBox(np.asarray(a["box"]["size_m"], dtype=np.float32),
                                                     np.asarray(a["box"]["center"], dtype=np.float32))  # fmt: skip
            meta = {k: a[k] for k in ("sightings", "score", "group", "first_stamp", "last_stamp")}
        elif kind == "group":
            attrs = dsg.SemanticNodeAttributes()
            attrs.name = a["concept"] or "none"
            if a["concept"]:
                attrs.semantic_label = spaces["GROUPS"][a["concept"]]
            attrs.color = _rgb(a["concept"])
            pts = [g.nodes[o]["position"] for o in g.predecessors(node) if g.nodes[o]["kind"] == "object"]
            if pts:
                attrs.bounding_box = aabb(pts)
            meta = {"outcome": a["outcome"], "accepted": list(a["accepted"]), "posterior": a["posterior"]}
        elif kind == "place":
            attrs = dsg.RoomNodeAttributes()
            attrs.name = a["type"]
            if a["type"] != "unknown":
                attrs.semantic_label = spaces["ROOMS"][a["type"]]
            attrs.semantic_class_probabilities = {k: float(v) for k, v in a["posterior"].items()}
            meta = {"outcome": a["outcome"], "accepted": list(a["accepted"]), "polygon": a["polygon"],
                    "polygon_source": a["polygon_source"]}  # fmt: skip
        else:
            attrs = dsg.SemanticNodeAttributes()
            attrs.name = "building"
            meta = {"frame": a["frame"]}
        attrs.position = np.array([a.get("x", 0.0), a.get("y", 0.0), a.get("z", 0.0)], dtype=float)
        attrs.metadata.set(meta)
        graph.add_node(layer, sym, attrs)
    for a, b, e in g.edges(data=True):
        info = dsg.EdgeAttributes()
        if e["kind"] == "door":
            info.metadata.set({"doors": list(e["doors"])})
        graph.insert_edge(symbols[a], symbols[b], info)
    graph.metadata.add({"format": "semantic_map.graph/1", "frame": g.graph.get("frame", "map"),
                        "layers": {"GROUPS": "functional groups (semantic_map)"}})  # fmt: skip
    return graph
