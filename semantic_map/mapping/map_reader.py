"""Reading the JSON map file (:mod:`semantic_map.mapping.serialization` describes the format): every field
checked, with a :class:`~semantic_map.errors.DataFormatError` naming it, then the map restored.

Objects, doors and the segmentation state are restored as written; group and place decisions are recomputed
from the models (the same models give the same numbers), so ``map_to_json(map_from_json(s)) == s``.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ..bounds import coordinate_m
from ..errors import DataFormatError, InputError, ModelError, SemanticMapError
from ..jsonio import loads
from .boxes import BoxState, quat_matrix
from .fusion import Track
from .params import FusionWeighting, MapParams
from .segmentation import Crossing, DoorPass
from .serialization import READABLE_FORMATS

if TYPE_CHECKING:
    from .semantic_map import ModelsArg, SemanticMap

__all__ = ["map_from_json"]


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


class _Reader:
    """Typed field access that raises DataFormatError naming the field."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, field: str, problem: str) -> DataFormatError:
        return DataFormatError(self.source, field, problem)

    def get(self, d: Any, key: str, where: str) -> Any:
        if not isinstance(d, dict):
            raise self.fail(where or "<document>", f"expected a JSON object, got {type(d).__name__}")
        if key not in d:
            raise self.fail(_join(where, key), "missing")
        return d[key]

    def num(self, d: Any, key: str, where: str) -> float:
        v = self.get(d, key, where)
        return self.as_num(v, _join(where, key))

    def as_num(self, v: Any, field: str) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise self.fail(field, f"expected a finite number, got {v!r}")
        return float(v)

    def _typed(
        self, d: Any, key: str, where: str, nullable: bool, kind: type, expected: str, shown: Callable[[Any], str]
    ) -> Any:
        """The field if it is a ``kind`` (never a bool: JSON's true is no integer), None if it is null and may be."""
        v = self.get(d, key, where)
        if v is None and nullable:
            return None
        if isinstance(v, bool) or not isinstance(v, kind):
            raise self.fail(_join(where, key), f"expected {expected}, got {shown(v)}")
        return v

    def int_(self, d: Any, key: str, where: str, *, nullable: bool = False) -> Any:
        return self._typed(d, key, where, nullable, int, "an integer", repr)

    def str_(self, d: Any, key: str, where: str, *, nullable: bool = False) -> Any:
        return self._typed(d, key, where, nullable, str, "a string", repr)

    def list_(self, d: Any, key: str, where: str, *, nullable: bool = False) -> Any:
        return self._typed(d, key, where, nullable, list, "a list", lambda v: type(v).__name__)

    def vec(self, d: Any, key: str, where: str, n: int, *, nullable: bool = False) -> Any:
        v = self.get(d, key, where)
        if v is None and nullable:
            return None
        if not isinstance(v, list) or len(v) != n:
            raise self.fail(_join(where, key), f"expected {n} numbers, got {v!r}")
        return tuple(self.as_num(x, f"{_join(where, key)}[{i}]") for i, x in enumerate(v))

    def coordinates(self, values: Any, field: str) -> tuple[float, ...]:
        """Positions in metres: finite numbers within the library's coordinate bound."""
        out = []
        for i, v in enumerate(values):
            try:
                out.append(coordinate_m(v, "a position"))
            except InputError as exc:
                raise self.fail(f"{field}[{i}]", str(exc)) from exc
        return tuple(out)

    def ints(self, d: Any, key: str, where: str) -> list[int]:
        v = self.list_(d, key, where)
        for i, x in enumerate(v):
            if isinstance(x, bool) or not isinstance(x, int):
                raise self.fail(f"{_join(where, key)}[{i}]", f"expected an integer id, got {x!r}")
        return list(v)

    def pairs(self, d: Any, key: str, where: str, n: int) -> list[list[Any]]:
        v = self.list_(d, key, where)
        for i, x in enumerate(v):
            if not isinstance(x, list) or len(x) != n:
                raise self.fail(f"{_join(where, key)}[{i}]", f"expected a list of {n} values, got {x!r}")
        return v


def _read_track(r: _Reader, d: Any, where: str, weighting: FusionWeighting) -> Track:
    fusion = r.get(d, "fusion", where)
    info = None
    if weighting is FusionWeighting.INVERSE_COVARIANCE:
        info = list(r.vec(fusion, "information", f"{where}.fusion", 12))
    sightings = r.int_(d, "sightings", where)
    if sightings < 1:
        raise r.fail(f"{where}.sightings", f"expected >= 1, got {sightings}")
    x, y, z = r.coordinates(r.vec(d, "position", where, 3), f"{where}.position")
    max_score = r.num(d, "max_score", where)
    if not 0.0 <= max_score <= 1.0:
        raise r.fail(f"{where}.max_score", f"a score must lie in [0, 1], got {max_score!r}")
    first_stamp, last_stamp = r.num(d, "first_stamp", where), r.num(d, "last_stamp", where)
    if last_stamp < first_stamp:
        raise r.fail(f"{where}.last_stamp", f"{last_stamp!r} is before first_stamp {first_stamp!r}")
    box = _read_box(r, d, fusion, where)
    return Track(
        id=r.int_(d, "id", where), label=r.str_(d, "label", where), x=x, y=y, z=z,
        weight=r.num(fusion, "weight", f"{where}.fusion"), sightings=sightings,
        score_sum=r.num(fusion, "score_sum", f"{where}.fusion"), max_score=max_score,
        first_stamp=first_stamp, last_stamp=last_stamp, information=info,
        box=box,
    )  # fmt: skip


def _read_box(r: _Reader, d: Any, fusion: Any, where: str) -> BoxState | None:
    """The fused box of an object (version 2; absent in version 1 and in doors: None)."""
    doc = d.get("box") if isinstance(d, dict) else None
    if doc is None:
        return None
    w = f"{where}.box"
    size = r.vec(doc, "size_m", w, 3)
    if not all(v > 0.0 for v in size):
        raise r.fail(f"{w}.size_m", f"expected three edge lengths > 0, got {list(size)!r}")
    q = r.vec(doc, "quat_xyzw", w, 4)
    if not abs(math.sqrt(sum(v * v for v in q)) - 1.0) < 1e-6:
        raise r.fail(f"{w}.quat_xyzw", f"expected a unit quaternion, got {list(q)!r}")
    fb = r.get(fusion, "box", f"{where}.fusion")
    weight = r.num(fb, "weight", f"{where}.fusion.box")
    acc = list(r.vec(fb, "orientation_sum", f"{where}.fusion.box", 10))
    quat = (q[0], q[1], q[2], q[3])
    return BoxState([0.5 * size[0], 0.5 * size[1], 0.5 * size[2]], quat, quat_matrix(quat), acc, weight)


def _read_params(r: _Reader, d: Any) -> MapParams:
    where = "state.params"
    if not isinstance(d, dict):
        raise r.fail(where, "expected a JSON object")
    known = set(MapParams.__dataclass_fields__)
    extra = sorted(set(d) - known)
    if extra:
        raise r.fail(f"{where}.{extra[0]}", "not a MapParams field; written by a newer version?")
    kwargs = dict(d)
    if "door_labels" in kwargs:
        kwargs["door_labels"] = tuple(r.list_(d, "door_labels", where))
    if "label_gate_m" in kwargs and not isinstance(kwargs["label_gate_m"], dict):
        raise r.fail(f"{where}.label_gate_m", "expected a JSON object")
    try:
        return MapParams(**kwargs)
    except (InputError, TypeError, ValueError) as exc:
        raise r.fail(where, str(exc)) from exc


def map_from_json(text: str, models: ModelsArg = None, *, source: str = "<map>") -> SemanticMap:
    """Rebuild a :class:`SemanticMap` from its JSON (see the module docstring)."""
    from .semantic_map import SemanticMap, resolve_models

    r = _Reader(source)
    doc = loads(text, source)
    if not isinstance(doc, dict):
        raise r.fail("<document>", "expected a JSON object")
    fmt = doc.get("format")
    if fmt not in READABLE_FORMATS:
        raise r.fail("format", f"expected one of {list(READABLE_FORMATS)!r}, got {fmt!r}")
    state = r.get(doc, "state", "")
    params = _read_params(r, r.get(state, "params", "state"))
    minfo = r.get(state, "models", "state")
    variant = r.str_(minfo, "variant", "state.models")
    digest = r.str_(minfo, "vocabulary_digest", "state.models")
    if models is None:
        # the shipped model of the map's vocabulary (home maps load the home model)
        from ..concepts import SHIPPED_MODELS, load_model_set

        for name in SHIPPED_MODELS:
            try:
                if load_model_set(name).vocabulary_digest == digest:
                    models = name
                    break
            except SemanticMapError:
                continue
    bundle = resolve_models(models, variant)
    if bundle.vocabulary_digest != digest:
        raise ModelError(
            f"{source}: the map was built with models of vocabulary {digest}, but the given models have "
            f"{bundle.vocabulary_digest}; load it with the models it was made with"
        )
    label_map = r.get(state, "label_map", "state")
    if label_map is not None and not (
        isinstance(label_map, dict) and all(isinstance(v, str) for v in label_map.values())
    ):
        raise r.fail("state.label_map", "expected null or an object of label -> vocabulary name")
    polygons = r.list_(state, "room_polygons", "state", nullable=True)
    try:
        smap = SemanticMap(
            bundle, params=params, unknown=r.str_(state, "unknown", "state"), label_map=label_map,
            room_polygons=polygons,
        )  # fmt: skip
    except SemanticMapError as exc:
        raise r.fail("state", str(exc)) from exc
    weighting = params.fusion_weighting
    try:
        _restore_objects(r, doc, smap, weighting)
        _restore_doors(r, doc, state, smap, weighting)
    except InputError as exc:  # duplicate ids and the like
        raise r.fail("objects", str(exc)) from exc
    valid_places = set(smap.place_ids())
    for i, g in enumerate(doc["groups"]):
        if g["place"] not in valid_places:
            raise r.fail(f"groups[{i}].place", f"place {g['place']} is not a place of the map {sorted(valid_places)}")
    for i, p in enumerate(r.pairs(doc, "trajectory", "", 4)):
        t = r.as_num(p[0], f"trajectory[{i}]")
        smap._trajectory.append((t, *r.coordinates(p[1:], f"trajectory[{i}]")))  # type: ignore[arg-type]
    unknown = r.get(doc, "unknown_labels", "")
    if not isinstance(unknown, dict) or not all(isinstance(v, int) and v > 0 for v in unknown.values()):
        raise r.fail("unknown_labels", "expected an object of label -> positive count")
    smap._unknown = Counter(unknown)
    smap._fuser.next_id = max(smap._fuser.next_id, r.int_(state, "next_object_id", "state"))
    smap._clusterer.next_group_id = max(smap._clusterer.next_group_id, r.int_(state, "next_group_id", "state"))
    smap._doorseg.fuser.next_id = max(smap._doorseg.fuser.next_id, r.int_(state, "next_door_id", "state"))
    smap._dirty_objects.update(smap._fuser.tracks)
    smap._dirty_groups.update(g.id for g in smap._clusterer.states())
    smap._objects = smap._groups = smap._places = None
    return smap


def _restore_objects(r: _Reader, doc: Any, smap: SemanticMap, weighting: FusionWeighting) -> None:
    clusterer = smap._clusterer
    group_field: dict[int, Any] = {}
    for i, o in enumerate(r.list_(doc, "objects", "")):
        where = f"objects[{i}]"
        track = _read_track(r, o, where, weighting)
        if track.id != i:
            raise r.fail(f"{where}.id", f"expected {i}: object ids count from 0 in list order, got {track.id}")
        if track.label not in smap._known:
            raise r.fail(f"{where}.label", f"{track.label!r} is not an object type of the models")
        smap._fuser.restore(track)
        clusterer.restore_object(track.id, track.label, track.position)
        group_field[track.id] = r.int_(o, "group", where, nullable=True)
    seen: set[int] = set()
    concepts = set(smap.models.concepts.classes_)
    for i, g in enumerate(r.list_(doc, "groups", "")):
        where = f"groups[{i}]"
        gid = r.int_(g, "id", where)
        if gid != i:
            raise r.fail(f"{where}.id", f"expected {i}: group ids count from 0 in list order, got {gid}")
        members = r.ints(g, "objects", where)
        if not members:
            raise r.fail(f"{where}.objects", "a group has at least one object")
        for m in members:
            if m not in group_field:
                raise r.fail(f"{where}.objects", f"object {m} is not in 'objects'")
            if m in seen or group_field[m] != gid:
                raise r.fail(f"{where}.objects", f"object {m} is listed in two groups or its 'group' disagrees")
            seen.add(m)
        concept = r.str_(g, "cluster_concept", where, nullable=True)
        if concept is not None and concept not in concepts:
            raise r.fail(f"{where}.cluster_concept", f"{concept!r} is not a concept of the models")
        sums = r.vec(g, "centroid_sum", where, 3)
        try:
            clusterer.restore_group(gid, r.int_(g, "place", where), members, sums, concept)
        except InputError as exc:
            raise r.fail(f"{where}.id", str(exc)) from exc
    missing = sorted(set(group_field) - seen)
    if missing:
        raise r.fail("groups", f"object {missing[0]} belongs to no group")


def _restore_doors(r: _Reader, doc: Any, state: Any, smap: SemanticMap, weighting: FusionWeighting) -> None:
    seg = smap._doorseg
    for i, d in enumerate(r.list_(doc, "doors", "")):
        where = f"doors[{i}]"
        track = _read_track(r, d, where, weighting)
        normal = r.vec(d, "normal", where, 2, nullable=True)
        entry = r.vec(d, "entry", where, 2, nullable=True)
        seg.restore_door(track, DoorPass(normal, entry))
    s = r.get(state, "segmentation", "state")
    where = "state.segmentation"
    parent = {}
    for k, v in r.pairs(s, "parent", where, 2):
        if not all(isinstance(x, int) and not isinstance(x, bool) for x in (k, v)):
            raise r.fail(f"{where}.parent", f"expected integer pairs, got {[k, v]!r}")
        parent[k] = v
    roots = {}
    for k, v in r.pairs(s, "place_of_root", where, 2):
        if not all(isinstance(x, int) and not isinstance(x, bool) for x in (k, v)):
            raise r.fail(f"{where}.place_of_root", f"expected integer pairs, got {[k, v]!r}")
        roots[k] = v
    current = r.int_(s, "current", where)
    seg.parent, seg.place_of_root = parent, roots
    seg.next_place = r.int_(s, "next_place", where)
    seg.current = current
    if seg.find(current) not in roots:
        raise r.fail(f"{where}.current", f"region {current} has no place")
    for i, c in enumerate(r.pairs(s, "crossings", where, 4)):
        stamp = r.as_num(c[1], f"{where}.crossings[{i}]")
        if not all(isinstance(c[k], int) for k in (0, 2, 3)):
            raise r.fail(f"{where}.crossings[{i}]", f"expected [door, stamp, from, to], got {c!r}")
        seg.crossings.append(Crossing(c[0], stamp, c[2], c[3]))
    traj = doc.get("trajectory")
    if isinstance(traj, list) and traj and isinstance(traj[-1], list) and len(traj[-1]) == 4:
        seg.last_xy = (r.as_num(traj[-1][1], "trajectory[-1]"), r.as_num(traj[-1][2], "trajectory[-1]"))
