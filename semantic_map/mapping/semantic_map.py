"""SemanticMap: the incremental semantic map for a mapping stack.

Per detection: label map -> door or object -> (unknown label check) -> instance fusion -> for a new
object, its place and the NN + MAP clustering rule; for a fused sighting, the object's position (and its
group's centroid) moves. Records (objects, groups, places) are rebuilt lazily, only for what changed.
"""

from __future__ import annotations

import logging
import os
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ..atomic import atomic_write_text
from ..bounds import finite_number, position_m
from ..errors import InputError, UnknownLabelError
from ..jsonio import read_text_file
from ..records import Box3D, Detection, Group, MapObject, PlaceEstimate
from ..vocabulary import nearest
from .clustering import IncrementalClusterer
from .fusion import InstanceFuser, Track
from .params import MapParams, MultipleEvidence, UnknownLabels
from .places import classify_place
from .protocols import BundleLike
from .segmentation import Crossing, Door, DoorSegmentation, PolygonSegmentation

__all__ = ["SemanticMap", "resolve_models"]

log = logging.getLogger("semantic_map.mapping")

ModelsArg = BundleLike | str | os.PathLike[str] | None


def resolve_models(models: object, variant: str | None = None) -> BundleLike:
    """A model bundle from None (the shipped file), a shipped model's name, a path to a model file, a ModelSet
    or a ModelBundle; ``variant`` None is the file's default variant (constrained for office_kitchen,
    distinctiveness for home)."""
    from ..concepts import ModelSet, load_models

    if models is None or isinstance(models, str | os.PathLike):
        return load_models(models, variant)
    if isinstance(models, ModelSet):
        return models.bundle(variant)
    if all(hasattr(models, a) for a in ("concepts", "places", "variant", "vocabulary_digest")):
        return models  # type: ignore[return-value]
    raise InputError(
        f"models must be None, a model file path, a ModelSet or a ModelBundle, got {type(models).__name__}"
    )


def fused_box(t: Track) -> Box3D:
    """The fused box of a boxed track as a record (centred at the track's position)."""
    assert t.box is not None
    h = t.box.half
    return Box3D((t.x, t.y, t.z), (2.0 * h[0], 2.0 * h[1], 2.0 * h[2]), t.box.quat_xyzw)


class SemanticMap:
    """Objects fused into instances, clustered into functional groups, grouped into typed places.

    ``SemanticMap(models=None, *, variant=None, params=None, unknown="error", label_map=None,
    room_polygons=None)``

    - models: None loads the shipped office/kitchen bundle (``semantic_map.concepts.load_models()``), a
      shipped model's name (``"office_kitchen"``, ``"home"``), a model file path, a ModelSet or a ModelBundle
      (whose own variant is then used).
    - params: :class:`MapParams` (None: the defaults).
    - unknown: "error" raises :class:`UnknownLabelError` for a label that is no object type of the model;
      "count" drops the detection and counts it in ``unknown_labels``.
    - label_map: detector label -> vocabulary name, applied first; unmapped labels pass unchanged. A
      mapping, a :class:`~semantic_map.ros.LabelMap`, or a shipped map's name (``coco80``, ``coco80-index``,
      ``lvis`` ...) or a label map file, taken for the models' vocabulary (``coco80`` with the ``home``
      models is the COCO map to the home types); a named map's keys match case- and space-insensitively
      (``"Dining Table"``, ``"dining table"``).
    - room_polygons: room outlines (xy) — then places are these polygons; otherwise places come from door
      crossings of the robot's path (``add_pose``), and with neither the map is one place (id 0).

    An object's place is fixed when it is first seen: the polygon that holds its first position, else
    the place the robot was in at that moment (the latest ``add_pose``). Groups never span places.
    """

    def __init__(
        self,
        models: ModelsArg = None,
        *,
        variant: str | None = None,
        params: MapParams | None = None,
        unknown: UnknownLabels | str = UnknownLabels.ERROR,
        label_map: Mapping[str, str] | str | os.PathLike[str] | None = None,
        room_polygons: Sequence[Sequence[Sequence[float]]] | None = None,
    ) -> None:
        self._bundle = resolve_models(models, variant)
        self.params = params if params is not None else MapParams()
        try:
            self._unknown_mode = UnknownLabels(unknown)
        except ValueError as exc:
            raise InputError(f"unknown must be 'error' or 'count', got {unknown!r}") from exc
        self._label_key = None
        if isinstance(label_map, str | os.PathLike) or hasattr(label_map, "mapping"):
            from ..ros.label_map import load_label_map, normalise_key
            from ..vocabulary import vocabulary_for_digest

            vocab = vocabulary_for_digest(self._bundle.vocabulary_digest)
            named = load_label_map(label_map, vocabulary=vocab.name if vocab is not None else None)  # type: ignore[arg-type]
            self._label_map: dict[str, str] | None = named.mapping()
            self._label_key = normalise_key
        elif label_map is None:
            self._label_map = None
        else:
            self._label_map = {str(k): str(v) for k, v in label_map.items()}
        self._door_labels = frozenset(self.params.door_labels)
        self._polygons = None if room_polygons is None else PolygonSegmentation(room_polygons)
        concepts = self._bundle.concepts
        self._known = frozenset(concepts.feature_index_)
        self._fuser = InstanceFuser(self.params)
        self._clusterer = IncrementalClusterer(concepts, self.params)
        self._doorseg = DoorSegmentation(self.params)
        self._trajectory: list[tuple[float, float, float, float]] = []
        self._unknown = Counter[str]()
        # Records by id (object and group ids are dense, counting from 0); only changed ones are rebuilt.
        self._object_cache: list[MapObject] = []
        self._group_cache: list[Group] = []
        self._dirty_objects: set[int] = set()
        self._dirty_groups: set[int] = set()
        self._objects: tuple[MapObject, ...] | None = ()
        self._groups: tuple[Group, ...] | None = ()
        self._places: tuple[PlaceEstimate, ...] | None = None

    # ------------------------------------------------------------------------------------ input
    def add(self, detection: Detection) -> int | None:
        """Add one detection (map frame). Returns the id of the object it fused into or created, or None
        when it was a door or an unknown label counted under ``unknown="count"``."""
        if not isinstance(detection, Detection):
            raise InputError(
                f"add() takes a Detection, got {type(detection).__name__}; build one with "
                "Detection(label, position, score, stamp)"
            )
        label = detection.label
        if self._label_map is not None:
            mapped = self._label_map.get(label)
            if mapped is None and self._label_key is not None:
                mapped = self._label_map.get(self._label_key(label))
            label = mapped if mapped is not None else label
        x, y, z = detection.position
        if label in self._door_labels:
            self._doorseg.add_door(label, x, y, z, detection.score, detection.stamp, detection.covariance_m2)
            return None
        if label not in self._known:
            if self._unknown_mode is UnknownLabels.COUNT:
                self._unknown[label] += 1
                return None
            raise UnknownLabelError(label, "object type", nearest(label, tuple(sorted(self._known))))
        track, created = self._fuser.fuse(
            label, x, y, z, detection.score, detection.stamp, detection.covariance_m2, detection.box
        )
        oid = track.id
        if created:
            place = self._polygons.place_of(x, y) if self._polygons is not None else self._doorseg.current_place
            gid = self._clusterer.add(oid, label, (x, y, z), place)
            self._places = None
        else:
            gid = self._clusterer.move(oid, (track.x, track.y, track.z))
        self._dirty_objects.add(oid)
        self._dirty_groups.add(gid)
        self._objects = None
        self._groups = None
        return oid

    def add_many(self, detections: Iterable[Detection]) -> list[int | None]:
        """``add`` each detection in order; returns their results."""
        add = self.add
        out: list[int | None] = []
        for i, d in enumerate(detections):
            if not isinstance(d, Detection):
                raise InputError(
                    f"add_many() takes Detection records; item {i} is a {type(d).__name__} "
                    "(the detections before it were added)"
                )
            out.append(add(d))
        return out

    def add_pose(self, stamp: float, position_xyz: Sequence[float]) -> list[Crossing]:
        """Add a robot pose (map frame). Returns the door crossings this step of the path made."""
        try:
            t = finite_number(stamp, "pose stamp", what="a time in seconds")
            x, y, z = position_m(position_xyz, "pose position")
        except InputError as exc:
            raise InputError(f"{exc}; drop the pose or fix the TF") from exc
        self._trajectory.append((t, x, y, z))
        n_before = len(self._doorseg.crossings)
        merges = self._doorseg.add_pose(t, x, y)
        if merges and self._polygons is None:
            for old, new in merges:
                for gid in self._clusterer.relabel_place(old, new):
                    self._dirty_groups.add(gid)
            self._groups = None
        crossed = self._doorseg.crossings[n_before:]
        if crossed:
            self._places = None
            for c in crossed:
                log.debug("t=%.3f: door %d, place %d -> %d", c.stamp, c.door, c.from_place, c.to_place)
            for old, new in merges:
                log.debug("place %d is place %d: merged", old, new)
        return crossed

    # ------------------------------------------------------------------------------------ queries
    @property
    def models(self) -> BundleLike:
        return self._bundle

    @property
    def objects(self) -> tuple[MapObject, ...]:
        """Every map object (id order), current."""
        if self._objects is None:
            cache = self._object_cache
            tracks = self._fuser.tracks
            group_of = self._clusterer.group_of
            for oid in sorted(self._dirty_objects):
                t = tracks[oid]
                record = MapObject(
                    id=oid, label=t.label, position=(t.x, t.y, t.z), sightings=t.sightings,
                    score=t.mean_score, first_stamp=t.first_stamp, last_stamp=t.last_stamp, group=group_of(oid),
                    box=None if t.box is None else fused_box(t),
                )  # fmt: skip
                if oid < len(cache):
                    cache[oid] = record
                else:
                    assert oid == len(cache), "object ids are dense"
                    cache.append(record)
            self._dirty_objects.clear()
            self._objects = tuple(cache)
        return self._objects

    @property
    def groups(self) -> tuple[Group, ...]:
        """Every group (id order) with its decision: ``concept`` is the accepted concept when CLASSIFIED."""
        if self._groups is None:
            cache = self._group_cache
            for gid in sorted(self._dirty_groups):
                record = self._clusterer.group_record(gid)
                if gid < len(cache):
                    cache[gid] = record
                else:
                    assert gid == len(cache), "group ids are dense"
                    cache.append(record)
            self._dirty_groups.clear()
            self._groups = tuple(cache)
        return self._groups

    def place_ids(self) -> list[int]:
        if self._polygons is not None:
            return self._polygons.place_ids
        return self._doorseg.place_ids

    @property
    def places(self) -> tuple[PlaceEstimate, ...]:
        """Every place (id order) with its type decision over its groups' concepts."""
        if self._places is None:
            out = []
            model = self._bundle.places
            rule = getattr(self._bundle, "place_rule", None)
            mode = self.params.multiple_evidence if rule is None else MultipleEvidence(rule.multiple_evidence)
            for pid in self.place_ids():
                gids = sorted(self._clusterer.place_groups(pid))
                decisions = [self._clusterer.decide(g) for g in gids]
                members = [set(self._clusterer.state(g).labels) for g in gids]
                out.append(classify_place(pid, gids, decisions, model, mode, rule, members))
            self._places = tuple(out)
        return self._places

    @property
    def current_place(self) -> int:
        """The place the robot is in (door segmentation; 0 before any crossing)."""
        return self._doorseg.current_place

    @property
    def trajectory(self) -> tuple[tuple[float, float, float, float], ...]:
        """The robot's poses (t, x, y, z) in call order."""
        return tuple(self._trajectory)

    @property
    def doors(self) -> tuple[Door, ...]:
        return self._doorseg.doors()

    @property
    def crossings(self) -> tuple[Crossing, ...]:
        return tuple(self._doorseg.crossings)

    @property
    def unknown_labels(self) -> Counter[str]:
        """Labels dropped under ``unknown="count"``, with their counts (a copy)."""
        return Counter(self._unknown)

    @property
    def clusterer(self) -> IncrementalClusterer:
        return self._clusterer

    def track(self, object_id: int) -> Track:
        """The fusion state of one object (weights, score sum, max score)."""
        return self._fuser.tracks[object_id]

    def __len__(self) -> int:
        return len(self._fuser.tracks)

    def __repr__(self) -> str:
        return (
            f"SemanticMap({len(self._fuser.tracks)} objects, {self._clusterer.next_group_id} groups, "
            f"{len(self.place_ids())} places, {len(self._trajectory)} poses)"
        )

    # ------------------------------------------------------------------------------------ files
    def to_json(self) -> str:
        """The map as JSON (format ``semantic_map.map/2``), deterministic and lossless (see from_json)."""
        from .serialization import map_to_json

        return map_to_json(self)

    @classmethod
    def from_json(cls, text: str, models: ModelsArg = None, *, source: str = "<map>") -> SemanticMap:
        """Rebuild a map from ``to_json`` text. ``models`` as in the constructor; None loads the shipped
        bundle of the variant the map records. Malformed text raises DataFormatError naming the field."""
        from .map_reader import map_from_json

        return map_from_json(text, models, source=source)

    def to_networkx(self) -> Any:
        """The map as a ``networkx.DiGraph`` (objects -> groups -> places -> building, doors between places);
        see :func:`semantic_map.export.to_networkx`."""
        from ..export.graph import to_networkx

        return to_networkx(self)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write ``to_json()`` to ``path`` atomically."""
        atomic_write_text(path, self.to_json())

    @classmethod
    def load(cls, path: str | os.PathLike[str], models: ModelsArg = None) -> SemanticMap:
        return cls.from_json(read_text_file(path, what="map file"), models, source=str(Path(path)))
