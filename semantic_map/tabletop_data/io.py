"""JSON in and out of ``datasets/tabletop``: record readers with format checks, the loader and the writers."""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from ..bounds import position_m
from ..errors import DataFormatError, InputError
from ..jsonio import load_json_file
from ..vocabulary import load_tabletop_vocabulary
from .records import (
    AXIS_RELATIONS,
    NEITHER,
    Axis,
    Formation,
    FrozenMap,
    Query,
    QueryForm,
    Scene,
    SceneObject,
    ScenePair,
    TabletopDataset,
    TabletopObject,
    adjective_key,
    relation_axis,
)

__all__ = [
    "DATASET_FORMAT",
    "FLOAT_DECIMALS",
    "default_dataset_dir",
    "default_training_dir",
    "dump_formations",
    "dump_objects",
    "dump_queries",
    "dump_scenes",
    "formations_from_json",
    "json_text",
    "load_tabletop_dataset",
    "objects_from_json",
    "queries_from_json",
    "scenes_from_json",
]

#: Version 2: every formation carries its physical truth on all three axes (``vertical``, ``lateral``,
#: ``depth``) beside its designed ``relation``. Version-1 files (designed relation only) are refused:
#: regenerate them with ``semantic-map simulate tabletop``.
DATASET_FORMAT = "semantic_map.tabletop_dataset/2"
FLOAT_DECIMALS = 6  # numbers in the files are rounded to this many decimals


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


def _axes(raw: Any, path: str, where: str) -> FrozenMap:
    """The three axis fields of a pair or formation record."""
    axes: dict[Axis, str] = {}
    for axis, allowed in AXIS_RELATIONS.items():
        v = _get(raw, axis.value, path, where)
        if v not in (*allowed, NEITHER):
            raise DataFormatError(path, f"{where}.{axis.value}", f"expected one of {(*allowed, NEITHER)}, got {v!r}")
        axes[axis] = str(v)
    return FrozenMap(axes)


def formations_from_json(doc: Any, path: str = "formations.json") -> tuple[Formation, ...]:
    vocab = load_tabletop_vocabulary()
    if not isinstance(doc, list):
        raise DataFormatError(path, "<document>", "expected a list of formations")
    out = []
    for k, raw in enumerate(doc):
        w = f"[{k}]"
        relation = _relation(_get(raw, "relation", path, w), path, f"{w}.relation")
        axes = _axes(raw, path, w)
        on_axis = relation_axis(relation)
        if axes[on_axis] != relation:
            raise DataFormatError(
                path,
                f"{w}.{on_axis.value}",
                f"the formation is labelled {relation!r}, so its {on_axis.value} axis must hold it, got "
                f"{axes[on_axis]!r}; regenerate the dataset",
            )
        out.append(
            Formation(
                first=int(_get(raw, "first", path, w)),
                second=int(_get(raw, "second", path, w)),
                relation=relation,
                features=_frozen_vector(_get(raw, "features", path, w), vocab.spatial_length, path, f"{w}.features"),
                axes=axes,
            )
        )
    return tuple(out)


def scenes_from_json(doc: Any, path: str = "scenes.json") -> tuple[Scene, ...]:
    vocab = load_tabletop_vocabulary()
    if not isinstance(doc, list):
        raise DataFormatError(path, "<document>", "expected a list of scenes")
    scenes = []
    for k, raw in enumerate(doc):
        w = f"[{k}]"
        objs: list[SceneObject] = []
        for m, o in enumerate(_get(raw, "objects", path, w)):
            wo = f"{w}.objects[{m}]"
            pos = _frozen_vector(_get(o, "position", path, wo), 3, path, f"{wo}.position")
            try:
                position_m(pos, "the position")
            except InputError as exc:
                raise DataFormatError(path, f"{wo}.position", str(exc)) from exc
            oid = int(_get(o, "id", path, wo))
            if any(prev.id == oid for prev in objs):
                raise DataFormatError(path, f"{wo}.id", f"duplicate object id {oid}; ids are unique within a scene")
            objs.append(
                SceneObject(
                    id=oid,
                    noun=_noun(_get(o, "noun", path, wo), path, f"{wo}.noun"),
                    adjectives=_adjectives(_get(o, "adjectives", path, wo), path, f"{wo}.adjectives"),
                    position=(float(pos[0]), float(pos[1]), float(pos[2])),
                    entity=_frozen_vector(_get(o, "entity", path, wo), vocab.entity_length, path, f"{wo}.entity"),
                )
            )
        pairs = []
        for m, p in enumerate(_get(raw, "pairs", path, w)):
            wp = f"{w}.pairs[{m}]"
            pairs.append(
                ScenePair(
                    first=int(_get(p, "first", path, wp)),
                    second=int(_get(p, "second", path, wp)),
                    axes=_axes(p, path, wp),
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
    return load_json_file(path, what="dataset file")


def default_dataset_dir() -> Path:
    """``datasets/tabletop`` of the source tree this package was imported from."""
    return Path(__file__).resolve().parent.parent.parent / "datasets" / "tabletop"


def default_training_dir() -> Path:
    """``datasets/tabletop_large`` of the source tree (50 objects per noun: the default model's training data);
    ``datasets/tabletop`` where that is absent."""
    large = default_dataset_dir().parent / "tabletop_large"
    return large if (large / "manifest.json").is_file() else default_dataset_dir()


def load_tabletop_dataset(directory: str | Path | None = None) -> TabletopDataset:
    """Load ``objects.json``, ``formations.json``, ``scenes.json``, ``queries.json`` and ``manifest.json``."""
    d = Path(directory) if directory is not None else default_dataset_dir()
    if not d.is_dir():
        raise FileNotFoundError(2, "No such dataset directory", str(d))
    manifest = _read_json(d / "manifest.json")
    if not isinstance(manifest, dict) or manifest.get("format") != DATASET_FORMAT:
        got = manifest.get("format") if isinstance(manifest, dict) else manifest
        raise DataFormatError(
            str(d / "manifest.json"),
            "format",
            f"expected {DATASET_FORMAT!r}, got {got!r}; regenerate the dataset with "
            f"'semantic-map simulate tabletop --seed 0 --out {d}'",
        )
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
        {
            "first": f.first,
            "second": f.second,
            "relation": f.relation,
            **{axis.value: f.axes[axis] for axis in Axis},
            "features": _vec_list(f.features),
        }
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


def json_text(doc: Any, sort_keys: bool = False) -> str:
    """Deterministic, compact-ish JSON: one record per line for lists (``sort_keys``: each record's keys sorted)."""
    if isinstance(doc, list):
        rows = (json.dumps(x, separators=(",", ":"), sort_keys=sort_keys, allow_nan=False) for x in doc)
        return "[\n" + ",\n".join(rows) + "\n]\n"
    return json.dumps(doc, indent=2, sort_keys=True, allow_nan=False) + "\n"
