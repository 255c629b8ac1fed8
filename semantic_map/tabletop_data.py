"""The tabletop dataset (``datasets/tabletop/``): frozen records, a loader, writers and the query truth.

Pure json/numpy: this module imports neither mujoco nor open3d, so the concept web can load the data (and
fresh scenes from :func:`semantic_map.sim.tabletop.generate_scenes`) without the simulator.

Files (see ``datasets/tabletop/README.md`` for the full format):

- ``objects.json``: ``[{"id", "noun", "adjectives": {"hard|soft": "hard", ...}, "split", "entity": [91],
  "effects": {verb: [66]}}]``
- ``formations.json``: ``[{"first", "second", "relation", "features": [135]}]`` — "first REL second".
- ``scenes.json``: ``[{"id", "canonical", "seed", "objects": [...], "pairs": [...]}]``
- ``queries.json``: ``[{"id", "scene", "text", "form", "first", "relation", "second", "asked", "answer"}]``
- ``manifest.json``: format version, seeds, parameters and counts.

Relation conventions are the vocabulary's ``frame``: REP-103 robot frame, x forward (away from the robot),
y left, z up; "A left of B": A has larger y; "A in front of B": A is nearer the robot (smaller x);
"A on B": A rests on B's top surface.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from .errors import DataFormatError, InputError
from .vocabulary import load_tabletop_vocabulary

__all__ = [
    "AXIS_RELATIONS",
    "DATASET_FORMAT",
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
    "answer_pattern",
    "default_dataset_dir",
    "dump_formations",
    "dump_objects",
    "dump_queries",
    "dump_scenes",
    "formations_from_json",
    "load_tabletop_dataset",
    "objects_from_json",
    "parse_query_text",
    "queries_from_json",
    "query_text",
    "relation_axis",
    "scenes_from_json",
]

DATASET_FORMAT = "semantic_map.tabletop_dataset/1"
NEITHER = "neither"
FLOAT_DECIMALS = 6  # numbers in the files are rounded to this many decimals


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


def _frozen_vector(values: Any, length: int, path: str, field: str) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DataFormatError(path, field, f"expected {length} numbers: {exc}") from exc
    if arr.shape != (length,):
        raise DataFormatError(path, field, f"expected {length} numbers, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise DataFormatError(path, field, "holds a non-finite number; regenerate the dataset")
    arr = arr.copy()
    arr.flags.writeable = False
    return arr


def _vec_list(arr: np.ndarray | Sequence[float]) -> list[float]:
    return [round(float(v), FLOAT_DECIMALS) + 0.0 for v in np.asarray(arr, dtype=np.float64).ravel()]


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
    """A training formation that stood after simulation: "first REL second" (object ids)."""

    first: int
    second: int
    relation: str
    features: np.ndarray  # 135 = relative xyz (first − second) | visual(first) | visual(second)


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
        return rel if rel == NEITHER else load_tabletop_vocabulary().inverse_relation[rel]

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


# --------------------------------------------------------------------------------------------- queries

RELATION_PHRASE: Mapping[str, str] = MappingProxyType(
    {
        "on": "on",
        "below": "below",
        "left": "on the left of",
        "right": "on the right of",
        "in_front_of": "in front of",
        "behind": "behind",
    }
)


def answer_pattern(
    nouns: Mapping[int, str],
    holds: Callable[[int, str, int], bool],
    first: str | None,
    relation: str,
    second: str | None,
    asked: str,
) -> frozenset[int]:
    """The ids on the ``asked`` side of every match of "first RELATION second" (None: any other object).

    ``nouns`` maps object id -> noun, ``holds(a, rel, b)`` says whether "a rel b" holds. The same function
    gives the truth (with a scene's true nouns and relations) and an answer (with predicted ones).
    """
    if asked not in ("first", "second"):
        raise InputError(f"asked must be 'first' or 'second', got {asked!r}")
    relation_axis(relation)
    out: set[int] = set()
    for a, na in nouns.items():
        if first is not None and na != first:
            continue
        for b, nb in nouns.items():
            if a == b or (second is not None and nb != second):
                continue
            if holds(a, relation, b):
                out.add(a if asked == "first" else b)
    return frozenset(out)


def query_text(form: QueryForm, first: str | None, relation: str, second: str | None) -> str:
    """The Table V wording of a structured query."""
    phrase = RELATION_PHRASE[relation]
    if form is QueryForm.OBJECTS_REL_NOUN:
        return f"Object(s) {phrase} the {second}?"
    if form is QueryForm.NOUN_IS_REL_WHAT:
        return f"{str(first).capitalize()} is {phrase} what?"
    if form is QueryForm.NOUN_REL_ANOTHER:
        return f"{str(first).capitalize()} that is {phrase} another object?"
    return f"{str(first).capitalize()} that is {phrase} the {second}?"


_PHRASES = "|".join(re.escape(p) for p in sorted(RELATION_PHRASE.values(), key=len, reverse=True))
_PHRASE_REL = {v: k for k, v in RELATION_PHRASE.items()}
_PATTERNS: tuple[tuple[QueryForm, re.Pattern[str]], ...] = (
    (
        QueryForm.OBJECTS_REL_NOUN,
        re.compile(rf"^objects?(?:\(s\))? (?:that (?:is|are) )?({_PHRASES}) (?:the |a )?(\w+)\?*$"),
    ),
    (QueryForm.NOUN_IS_REL_WHAT, re.compile(rf"^(?:the |a )?(\w+) is ({_PHRASES})(?: of)? (?:what|which object)\?*$")),
    (
        QueryForm.NOUN_REL_ANOTHER,
        re.compile(rf"^(?:the |a )?(\w+) that is ({_PHRASES}) (?:another|an other|any) object\?*$"),
    ),
    (QueryForm.NOUN_REL_NOUN, re.compile(rf"^(?:the |a )?(\w+) that is ({_PHRASES}) (?:the |a )?(\w+)\?*$")),
)


def parse_query_text(text: str) -> tuple[QueryForm, str | None, str, str | None, str]:
    """Parse a Table V query -> (form, first noun or None, relation, second noun or None, asked side).

    Accepts the wordings :func:`query_text` writes, case-insensitive, plus "below of" (as in Table V).
    """
    nouns = load_tabletop_vocabulary().nouns
    t = " ".join(text.strip().lower().replace("below of", "below").split())
    for form, pat in _PATTERNS:
        m = pat.match(t)
        if not m:
            continue
        if form is QueryForm.OBJECTS_REL_NOUN:
            rel, first, second, asked = _PHRASE_REL[m.group(1)], None, m.group(2), "first"
        elif form is QueryForm.NOUN_IS_REL_WHAT:
            first, rel, second, asked = m.group(1), _PHRASE_REL[m.group(2)], None, "second"
        elif form is QueryForm.NOUN_REL_ANOTHER:
            first, rel, second, asked = m.group(1), _PHRASE_REL[m.group(2)], None, "first"
        else:
            first, rel, second, asked = m.group(1), _PHRASE_REL[m.group(2)], m.group(3), "first"
        for n in (first, second):
            if n is not None and n not in nouns:
                raise InputError(f"query {text!r}: {n!r} is not a noun; expected one of {nouns}")
        return form, first, rel, second, asked
    raise InputError(
        f"cannot parse query {text!r}; use a Table V form such as 'Object(s) on the right of the box?', "
        "'Box is on the right of what?', 'Cup that is on another object?' or 'Ball that is behind the box?'"
    )


# --------------------------------------------------------------------------------------------- json in


def _get(d: Any, key: str, path: str, where: str) -> Any:
    if not isinstance(d, dict) or key not in d:
        raise DataFormatError(path, f"{where}.{key}", "missing")
    return d[key]


def _adjectives(raw: Any, path: str, where: str) -> Mapping[str, str]:
    vocab = load_tabletop_vocabulary()
    if not isinstance(raw, dict):
        raise DataFormatError(path, where, "expected an object {'hard|soft': 'hard', ...}")
    out: dict[str, str] = {}
    for pair in vocab.adjective_pairs:
        key = adjective_key(pair)
        if raw.get(key) not in pair:
            raise DataFormatError(path, f"{where}.{key}", f"expected one of {pair}, got {raw.get(key)!r}")
        out[key] = raw[key]
    return FrozenMap(out)


def _noun(raw: Any, path: str, where: str) -> str:
    nouns = load_tabletop_vocabulary().nouns
    if raw not in nouns:
        raise DataFormatError(path, where, f"expected a noun of {nouns}, got {raw!r}")
    return str(raw)


def _relation(raw: Any, path: str, where: str) -> str:
    rels = load_tabletop_vocabulary().spatial_relations
    if raw not in rels:
        raise DataFormatError(path, where, f"expected a relation of {rels}, got {raw!r}")
    return str(raw)


def objects_from_json(doc: Any, path: str = "objects.json") -> tuple[TabletopObject, ...]:
    vocab = load_tabletop_vocabulary()
    if not isinstance(doc, list):
        raise DataFormatError(path, "<document>", "expected a list of objects")
    out = []
    for k, raw in enumerate(doc):
        w = f"[{k}]"
        split = _get(raw, "split", path, w)
        if split not in ("train", "test"):
            raise DataFormatError(path, f"{w}.split", f"expected 'train' or 'test', got {split!r}")
        effects_raw = _get(raw, "effects", path, w)
        if not isinstance(effects_raw, dict) or set(effects_raw) != set(vocab.verbs):
            raise DataFormatError(path, f"{w}.effects", f"expected one 66-vector per verb of {vocab.verbs}")
        out.append(
            TabletopObject(
                id=int(_get(raw, "id", path, w)),
                noun=_noun(_get(raw, "noun", path, w), path, f"{w}.noun"),
                adjectives=_adjectives(_get(raw, "adjectives", path, w), path, f"{w}.adjectives"),
                split=str(split),
                entity=_frozen_vector(_get(raw, "entity", path, w), vocab.entity_length, path, f"{w}.entity"),
                effects=FrozenMap(
                    {
                        v: _frozen_vector(effects_raw[v], vocab.effect_length, path, f"{w}.effects.{v}")
                        for v in vocab.verbs
                    }
                ),
            )
        )
    return tuple(out)


def formations_from_json(doc: Any, path: str = "formations.json") -> tuple[Formation, ...]:
    vocab = load_tabletop_vocabulary()
    if not isinstance(doc, list):
        raise DataFormatError(path, "<document>", "expected a list of formations")
    return tuple(
        Formation(
            first=int(_get(raw, "first", path, f"[{k}]")),
            second=int(_get(raw, "second", path, f"[{k}]")),
            relation=_relation(_get(raw, "relation", path, f"[{k}]"), path, f"[{k}].relation"),
            features=_frozen_vector(
                _get(raw, "features", path, f"[{k}]"), vocab.spatial_length, path, f"[{k}].features"
            ),
        )
        for k, raw in enumerate(doc)
    )


def scenes_from_json(doc: Any, path: str = "scenes.json") -> tuple[Scene, ...]:
    vocab = load_tabletop_vocabulary()
    if not isinstance(doc, list):
        raise DataFormatError(path, "<document>", "expected a list of scenes")
    scenes = []
    for k, raw in enumerate(doc):
        w = f"[{k}]"
        objs = []
        for m, o in enumerate(_get(raw, "objects", path, w)):
            wo = f"{w}.objects[{m}]"
            pos = _frozen_vector(_get(o, "position", path, wo), 3, path, f"{wo}.position")
            objs.append(
                SceneObject(
                    id=int(_get(o, "id", path, wo)),
                    noun=_noun(_get(o, "noun", path, wo), path, f"{wo}.noun"),
                    adjectives=_adjectives(_get(o, "adjectives", path, wo), path, f"{wo}.adjectives"),
                    position=(float(pos[0]), float(pos[1]), float(pos[2])),
                    entity=_frozen_vector(_get(o, "entity", path, wo), vocab.entity_length, path, f"{wo}.entity"),
                )
            )
        pairs = []
        for m, p in enumerate(_get(raw, "pairs", path, w)):
            wp = f"{w}.pairs[{m}]"
            axes: dict[Axis, str] = {}
            for axis, allowed in AXIS_RELATIONS.items():
                v = _get(p, axis.value, path, wp)
                if v not in (*allowed, NEITHER):
                    raise DataFormatError(
                        path, f"{wp}.{axis.value}", f"expected one of {(*allowed, NEITHER)}, got {v!r}"
                    )
                axes[axis] = str(v)
            pairs.append(
                ScenePair(
                    first=int(_get(p, "first", path, wp)),
                    second=int(_get(p, "second", path, wp)),
                    axes=FrozenMap(axes),
                    features=_frozen_vector(
                        _get(p, "features", path, wp), vocab.spatial_length, path, f"{wp}.features"
                    ),
                    features_reversed=_frozen_vector(
                        _get(p, "features_reversed", path, wp), vocab.spatial_length, path, f"{wp}.features_reversed"
                    ),
                )
            )
        n = len(objs)
        if len(pairs) != n * (n - 1) // 2:
            raise DataFormatError(
                path, f"{w}.pairs", f"expected {n * (n - 1) // 2} pairs for {n} objects, got {len(pairs)}"
            )
        scenes.append(
            Scene(
                id=str(_get(raw, "id", path, w)),
                canonical=bool(_get(raw, "canonical", path, w)),
                seed=int(_get(raw, "seed", path, w)),
                objects=tuple(objs),
                pairs=tuple(pairs),
            )
        )
    return tuple(scenes)


def queries_from_json(doc: Any, path: str = "queries.json") -> tuple[Query, ...]:
    if not isinstance(doc, list):
        raise DataFormatError(path, "<document>", "expected a list of queries")
    out = []
    for k, raw in enumerate(doc):
        w = f"[{k}]"
        first, second = _get(raw, "first", path, w), _get(raw, "second", path, w)
        asked = _get(raw, "asked", path, w)
        if asked not in ("first", "second"):
            raise DataFormatError(path, f"{w}.asked", f"expected 'first' or 'second', got {asked!r}")
        try:
            form = QueryForm(_get(raw, "form", path, w))
        except ValueError as exc:
            raise DataFormatError(path, f"{w}.form", f"expected one of {[f.value for f in QueryForm]}") from exc
        out.append(
            Query(
                id=str(_get(raw, "id", path, w)),
                scene=str(_get(raw, "scene", path, w)),
                text=str(_get(raw, "text", path, w)),
                form=form,
                first=None if first is None else _noun(first, path, f"{w}.first"),
                relation=_relation(_get(raw, "relation", path, w), path, f"{w}.relation"),
                second=None if second is None else _noun(second, path, f"{w}.second"),
                asked=str(asked),
                answer=frozenset(int(i) for i in _get(raw, "answer", path, w)),
            )
        )
    return tuple(out)


def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise DataFormatError(str(path), "<document>", f"not JSON: {exc}") from exc


def default_dataset_dir() -> Path:
    """``datasets/tabletop`` of the source tree this package was imported from."""
    return Path(__file__).resolve().parent.parent / "datasets" / "tabletop"


def load_tabletop_dataset(directory: str | Path | None = None) -> TabletopDataset:
    """Load ``objects.json``, ``formations.json``, ``scenes.json``, ``queries.json`` and ``manifest.json``."""
    d = Path(directory) if directory is not None else default_dataset_dir()
    if not d.is_dir():
        raise FileNotFoundError(2, "No such dataset directory", str(d))
    manifest = _read_json(d / "manifest.json")
    if not isinstance(manifest, dict) or manifest.get("format") != DATASET_FORMAT:
        got = manifest.get("format") if isinstance(manifest, dict) else manifest
        raise DataFormatError(str(d / "manifest.json"), "format", f"expected {DATASET_FORMAT!r}, got {got!r}")
    objects = objects_from_json(_read_json(d / "objects.json"), str(d / "objects.json"))
    ids = {o.id for o in objects}
    formations = formations_from_json(_read_json(d / "formations.json"), str(d / "formations.json"))
    for k, f in enumerate(formations):
        if f.first not in ids or f.second not in ids:
            raise DataFormatError(str(d / "formations.json"), f"[{k}]", f"unknown object id {f.first} or {f.second}")
    scenes = scenes_from_json(_read_json(d / "scenes.json"), str(d / "scenes.json"))
    queries = queries_from_json(_read_json(d / "queries.json"), str(d / "queries.json"))
    scene_ids = {s.id for s in scenes}
    for k, q in enumerate(queries):
        if q.scene not in scene_ids:
            raise DataFormatError(str(d / "queries.json"), f"[{k}].scene", f"unknown scene {q.scene!r}")
    return TabletopDataset(objects, formations, scenes, queries, MappingProxyType(dict(manifest)))


# --------------------------------------------------------------------------------------------- json out


def dump_objects(objects: Iterable[TabletopObject]) -> list[dict[str, Any]]:
    return [
        {
            "id": o.id,
            "noun": o.noun,
            "adjectives": dict(o.adjectives),
            "split": o.split,
            "entity": _vec_list(o.entity),
            "effects": {v: _vec_list(e) for v, e in o.effects.items()},
        }
        for o in objects
    ]


def dump_formations(formations: Iterable[Formation]) -> list[dict[str, Any]]:
    return [
        {"first": f.first, "second": f.second, "relation": f.relation, "features": _vec_list(f.features)}
        for f in formations
    ]


def dump_scenes(scenes: Iterable[Scene]) -> list[dict[str, Any]]:
    return [
        {
            "id": s.id,
            "canonical": s.canonical,
            "seed": s.seed,
            "objects": [
                {
                    "id": o.id,
                    "noun": o.noun,
                    "adjectives": dict(o.adjectives),
                    "position": _vec_list(o.position),
                    "entity": _vec_list(o.entity),
                }
                for o in s.objects
            ],
            "pairs": [
                {
                    "first": p.first,
                    "second": p.second,
                    **{axis.value: p.axes[axis] for axis in Axis},
                    "features": _vec_list(p.features),
                    "features_reversed": _vec_list(p.features_reversed),
                }
                for p in s.pairs
            ],
        }
        for s in scenes
    ]


def dump_queries(queries: Iterable[Query]) -> list[dict[str, Any]]:
    return [
        {
            "id": q.id,
            "scene": q.scene,
            "text": q.text,
            "form": q.form.value,
            "first": q.first,
            "relation": q.relation,
            "second": q.second,
            "asked": q.asked,
            "answer": sorted(q.answer),
        }
        for q in queries
    ]


def json_text(doc: Any) -> str:
    """Deterministic, compact-ish JSON: one record per line for lists."""
    if isinstance(doc, list):
        return "[\n" + ",\n".join(json.dumps(x, separators=(",", ":"), allow_nan=False) for x in doc) + "\n]\n"
    return json.dumps(doc, indent=2, sort_keys=True, allow_nan=False) + "\n"
