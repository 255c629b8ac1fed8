"""Frozen records of the tabletop dataset: axes and relations, objects, formations, scenes, queries.

Relation conventions are the vocabulary's ``frame``: REP-103 robot frame, x forward (away from the robot),
y left, z up; "A left of B": A has larger y; "A in front of B": A is nearer the robot (smaller x);
"A on B": A rests on B's top surface.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary

__all__ = [
    "AXIS_RELATIONS",
    "NEITHER",
    "Axis",
    "Formation",
    "FrozenMap",
    "Query",
    "QueryForm",
    "Scene",
    "SceneObject",
    "ScenePair",
    "TabletopDataset",
    "TabletopObject",
    "adjective_key",
    "inverse_value",
    "relation_axis",
    "spatial_vector",
]

NEITHER = "neither"


class Axis(StrEnum):
    """The three relation axes of a pair; each holds one of its two relations or ``neither``."""

    VERTICAL = "vertical"  # on / below
    LATERAL = "lateral"  # left / right
    DEPTH = "depth"  # in_front_of / behind


AXIS_RELATIONS: Mapping[Axis, tuple[str, str]] = MappingProxyType(
    {Axis.VERTICAL: ("on", "below"), Axis.LATERAL: ("left", "right"), Axis.DEPTH: ("in_front_of", "behind")}
)


def relation_axis(relation: str) -> Axis:
    """The axis a relation lies on (``"left"`` -> LATERAL)."""
    for axis, pair in AXIS_RELATIONS.items():
        if relation in pair:
            return axis
    raise InputError(
        f"unknown spatial relation {relation!r}; expected one of {load_tabletop_vocabulary().spatial_relations}"
    )


def adjective_key(pair: Sequence[str]) -> str:
    """The key of an adjective pair in ``objects.json``: ``("hard", "soft")`` -> ``"hard|soft"``."""
    return f"{pair[0]}|{pair[1]}"


def spatial_vector(visual_first: np.ndarray, visual_second: np.ndarray) -> np.ndarray:
    """A pair's 135-vector from its two objects' visual 66-vectors (the entity vector's first 66 entries):
    relative xyz (first − second, from the perceived positions) | visual first | visual second. Stacks of pairs
    ((..., 66) each) give (..., 135)."""
    a, b = np.asarray(visual_first, dtype=np.float64), np.asarray(visual_second, dtype=np.float64)
    return np.concatenate([a[..., :3] - b[..., :3], a, b], axis=-1)


def inverse_value(relation: str) -> str:
    """An axis value read with the pair's two objects swapped: the inverse relation, or ``"neither"``."""
    return relation if relation == NEITHER else load_tabletop_vocabulary().inverse_relation[relation]


class FrozenMap(dict):
    """A read-only dict that pickles (records cross process boundaries); mutators raise TypeError."""

    def _readonly(self, *args: object, **kwargs: object) -> None:
        raise TypeError("a FrozenMap is read-only; build a new one")

    __setitem__ = _readonly
    __delitem__ = _readonly
    clear = _readonly
    pop = _readonly
    popitem = _readonly  # type: ignore[assignment]
    setdefault = _readonly
    update = _readonly
    __ior__ = _readonly  # type: ignore[assignment]

    def __reduce__(self) -> tuple[type, tuple[dict]]:
        return (FrozenMap, (dict(self),))

    def __hash__(self) -> int:  # type: ignore[override]
        return hash(tuple(sorted(self.items(), key=repr)))


# --------------------------------------------------------------------------------------------- records


@dataclass(frozen=True)
class TabletopObject:
    """One of the 60 objects: its labels and the features measured in isolation.

    ``entity`` (91) = visual 66 | audio 13 | haptic 6 | proprioceptive 6 (vocabulary layout);
    ``effects[verb]`` (66) = visual after the behaviour − visual before.
    """

    id: int
    noun: str
    adjectives: Mapping[str, str]  # "hard|soft" -> "hard"
    split: str  # "train" | "test"
    entity: np.ndarray
    effects: Mapping[str, np.ndarray]

    @property
    def adjective_labels(self) -> tuple[str, ...]:
        """The five active adjectives, in vocabulary pair order."""
        return tuple(self.adjectives[adjective_key(p)] for p in load_tabletop_vocabulary().adjective_pairs)


@dataclass(frozen=True)
class Formation:
    """A training formation that stood after simulation: "first REL second" (object ids).

    ``relation`` is the relation the formation was *designed* to stand in (it holds: physics kept it);
    ``axes[axis]`` is the physical truth of "first REL second" on every axis, computed on the settled
    world exactly as for scene pairs (:func:`semantic_map.sim.tabletop.relations.true_axes`): a "left"
    formation also holds "in_front_of", "behind" or "neither" on the depth axis. ``axes[relation's axis]``
    equals ``relation``.
    """

    first: int
    second: int
    relation: str
    features: np.ndarray  # 135 = relative xyz (first − second) | visual(first) | visual(second)
    axes: Mapping[Axis, str]

    def __post_init__(self) -> None:
        for axis, allowed in AXIS_RELATIONS.items():
            if axis not in self.axes or self.axes[axis] not in (*allowed, NEITHER):
                raise InputError(
                    f"formation ({self.first}, {self.second}): axis {axis.value!r} must hold one of "
                    f"{(*allowed, NEITHER)}, got {self.axes.get(axis)!r}"
                )
        on_axis = relation_axis(self.relation)
        if self.axes[on_axis] != self.relation:
            raise InputError(
                f"formation ({self.first}, {self.second}) is labelled {self.relation!r} but its "
                f"{on_axis.value} axis holds {self.axes[on_axis]!r}; a kept formation stands in its designed relation"
            )
        if not isinstance(self.axes, FrozenMap):
            object.__setattr__(self, "axes", FrozenMap({Axis(a): str(v) for a, v in self.axes.items()}))

    def value(self, axis: Axis | str) -> str:
        """The true relation of "first REL second" on ``axis`` (or ``"neither"``)."""
        return self.axes[Axis(axis)]

    @property
    def relations(self) -> tuple[str, ...]:
        """Every relation that holds as "first REL second" (the designed one among them), axis order."""
        return tuple(v for v in (self.axes[a] for a in Axis) if v != NEITHER)


@dataclass(frozen=True)
class SceneObject:
    """A test object as seen in one scene: visual measured from that scene's depth frame."""

    id: int
    noun: str
    adjectives: Mapping[str, str]
    position: tuple[float, float, float]  # true centre of its bounding box, robot frame, metres
    entity: np.ndarray  # 91, measured in this scene (see README)


@dataclass(frozen=True)
class ScenePair:
    """An unordered pair of scene objects (``first`` earlier in the scene's object order).

    ``axes[axis]`` is the relation that holds as "first REL second" on that axis, or ``"neither"``.
    ``features`` is the 135-vector with ``first`` as first object, ``features_reversed`` with ``second``.
    """

    first: int
    second: int
    axes: Mapping[Axis, str]
    features: np.ndarray
    features_reversed: np.ndarray

    def value(self, axis: Axis, first: int) -> str:
        """The relation on ``axis`` read with object ``first`` as first object (or ``"neither"``)."""
        rel = self.axes[axis]
        if first == self.first:
            return rel
        if first != self.second:
            raise InputError(f"object {first} is not in the pair ({self.first}, {self.second})")
        return inverse_value(rel)

    def features_for(self, first: int) -> np.ndarray:
        """The spatial vector with ``first`` as first object."""
        if first == self.first:
            return self.features
        if first == self.second:
            return self.features_reversed
        raise InputError(f"object {first} is not in the pair ({self.first}, {self.second})")


@dataclass(frozen=True)
class Scene:
    """A test scene: 3–6 test objects on the table, every unordered pair with its true relations."""

    id: str
    canonical: bool
    seed: int
    objects: tuple[SceneObject, ...]
    pairs: tuple[ScenePair, ...]

    def object(self, object_id: int) -> SceneObject:
        for o in self.objects:
            if o.id == object_id:
                return o
        raise InputError(f"object {object_id} is not in scene {self.id!r}; it holds {[o.id for o in self.objects]}")

    def pair(self, a: int, b: int) -> ScenePair:
        for p in self.pairs:
            if (p.first, p.second) in ((a, b), (b, a)):
                return p
        raise InputError(f"no pair ({a}, {b}) in scene {self.id!r}")

    def holds(self, a: int, relation: str, b: int) -> bool:
        """True when "a RELATION b" holds in the scene."""
        if a == b:
            return False
        return self.pair(a, b).value(relation_axis(relation), a) == relation

    @property
    def nouns(self) -> dict[int, str]:
        return {o.id: o.noun for o in self.objects}


class QueryForm(StrEnum):
    """The four query forms of Table V of the concept-web paper."""

    OBJECTS_REL_NOUN = "objects_rel_noun"  # "Object(s) on the right of the box?"   first=None, asked first
    NOUN_IS_REL_WHAT = "noun_is_rel_what"  # "Box is on the right of what?"         second=None, asked second
    NOUN_REL_ANOTHER = "noun_rel_another"  # "Cup that is on another object?"       second=None, asked first
    NOUN_REL_NOUN = "noun_rel_noun"  # "Ball that is behind the box?"             both nouns, asked first


@dataclass(frozen=True)
class Query:
    """A query over a scene: the pattern "first RELATION second" (None: any object) and the asked side.

    ``answer`` holds the object ids on the asked side of every match; empty means "no such object".
    """

    id: str
    scene: str
    text: str
    form: QueryForm
    first: str | None
    relation: str
    second: str | None
    asked: str  # "first" | "second"
    answer: frozenset[int]

    @property
    def target(self) -> str | None:
        """The noun the answer objects must have (None: any)."""
        return self.first if self.asked == "first" else self.second

    @property
    def reference(self) -> str | None:
        """The noun of the other side (None: "another object" / "what")."""
        return self.second if self.asked == "first" else self.first


@dataclass(frozen=True)
class TabletopDataset:
    """Everything in ``datasets/tabletop``."""

    objects: tuple[TabletopObject, ...]
    formations: tuple[Formation, ...]
    scenes: tuple[Scene, ...]
    queries: tuple[Query, ...]
    manifest: Mapping[str, Any]

    def split(self, name: str) -> tuple[TabletopObject, ...]:
        return tuple(o for o in self.objects if o.split == name)

    def object(self, object_id: int) -> TabletopObject:
        for o in self.objects:
            if o.id == object_id:
                return o
        raise InputError(f"no object {object_id} in the dataset (ids 0..{len(self.objects) - 1})")
