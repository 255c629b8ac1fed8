"""Generate ``datasets/tabletop``: objects, formations, scenes, queries and the manifest with the counts.

Every task (one object's trials, one formation attempt, one scene) is a pure function of its arguments and
seeds, so the files are identical for the same :class:`DatasetSpec` whatever ``workers`` is. Workers are
spawned processes (each with its own EGL context).
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing as mp
import sys
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from ...atomic import atomic_write_text
from ...errors import InputError, SimulationError
from ...progress import Progress
from ...tabletop_data import (
    DATASET_FORMAT,
    Axis,
    Formation,
    FrozenMap,
    Query,
    Scene,
    TabletopObject,
    dump_formations,
    dump_objects,
    dump_queries,
    dump_scenes,
    json_text,
)
from ...vocabulary import load_tabletop_vocabulary
from .formations import FormationAttempt, FormationConfig, run_formation_attempt
from .generate import scene_seed
from .objects import OBJECTS_PER_NOUN, ObjectSpec, adjectives_of, build_catalogue
from .queries import scene_queries
from .scenes import CANONICAL_SCENES, SceneConfig, canonical_scene, random_scene
from .trials import ObjectMeasurement, TrialConfig, measure_object

__all__ = ["DatasetSpec", "counts_markdown", "generate_dataset"]

log = logging.getLogger("semantic_map.sim.tabletop")

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class DatasetSpec:
    """What to generate. The defaults make the committed dataset (``seed=0``)."""

    seed: int = 0
    objects_per_noun: int = OBJECTS_PER_NOUN  # the catalogue's size per noun (10: the paper's 60 objects)
    object_ids: tuple[int, ...] | None = None  # a subset of the catalogue (None: all)
    formations_per_relation: int = 100
    canonical: bool = True
    generated_scenes: int = 10
    min_objects: int = 3
    max_objects: int = 6
    queries_per_scene: int = 20
    max_attempts_per_relation: int = 2000
    trial: TrialConfig = field(default_factory=TrialConfig)
    formation: FormationConfig = field(default_factory=FormationConfig)
    scene: SceneConfig = field(default_factory=SceneConfig)


# ------------------------------------------------------------------------------------------ tasks (top level)


def _object_task(args: tuple[ObjectSpec, int, TrialConfig]) -> ObjectMeasurement:
    spec, seed, trial = args
    return measure_object(spec, seed, trial)


def _formation_task(args: tuple[str, int, list[ObjectSpec], int, TrialConfig, FormationConfig]) -> FormationAttempt:
    relation, index, train, seed, trial, fc = args
    return run_formation_attempt(relation, index, train, seed, trial, fc)


def _scene_task(args: tuple[str, int, Sequence[ObjectSpec], int, DatasetSpec]) -> Scene:
    kind, k, test, seed, spec = args
    if kind == "canonical":
        return canonical_scene(k, test, seed, spec.scene)
    return random_scene(
        f"scene_{seed}_{k:03d}", test, scene_seed(seed, k), spec.min_objects, spec.max_objects, spec.scene
    )


class _Serial:
    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> Iterable[R]:
        return map(fn, items)

    def shutdown(self) -> None:
        pass


def _noop(_: int) -> None:
    return None


@contextlib.contextmanager
def _cli_main_hidden() -> Iterator[None]:
    """Spawned workers re-run the parent's ``__main__``; ``python -m semantic_map`` would run the CLI again
    in every worker, so hide that main module while the workers start."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    if main is None or spec is None or not str(spec.name).startswith("semantic_map"):
        yield
        return
    saved_file = getattr(main, "__file__", None)
    main.__spec__ = None
    if saved_file is not None:
        del main.__file__
    try:
        yield
    finally:
        main.__spec__ = spec
        if saved_file is not None:
            main.__file__ = saved_file


def _executor(workers: int) -> Executor | _Serial:
    if workers <= 1:
        return _Serial()
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"))
    with _cli_main_hidden():
        list(pool.map(_noop, range(workers)))  # start every worker now
    return pool


# ------------------------------------------------------------------------------------------ generation


def generate_dataset(spec: DatasetSpec, out_dir: str | Path, workers: int = 1, progress: bool = True) -> dict[str, Any]:
    """Run every trial, write the five files into ``out_dir`` and return the manifest."""
    vocab = load_tabletop_vocabulary()
    catalogue = build_catalogue(spec.seed, objects_per_noun=spec.objects_per_noun)
    chosen = catalogue if spec.object_ids is None else tuple(s for s in catalogue if s.id in set(spec.object_ids))
    if spec.object_ids is not None and len(chosen) != len(set(spec.object_ids)):
        raise InputError(f"object ids must lie in 0..{len(catalogue) - 1}, got {sorted(spec.object_ids)}")
    train = [s for s in chosen if s.split == "train"]
    test = [s for s in chosen if s.split == "test"]
    if spec.formations_per_relation > 0 and len(train) < 2:
        raise InputError("formations need at least two training objects among the chosen objects")
    pool = _executor(workers)
    try:
        with Progress(len(chosen), "objects", unit="obj", enabled=progress) as bar:
            measured: list[ObjectMeasurement] = []
            for m in pool.map(_object_task, [(s, spec.seed, spec.trial) for s in chosen]):
                measured.append(m)
                bar.update(1)
        objects = tuple(
            TabletopObject(
                s.id,
                s.noun,
                FrozenMap(adjectives_of(s)),
                s.split,
                m.entity,
                FrozenMap({v: m.effects[v] for v in vocab.verbs}),
            )
            for s, m in zip(chosen, measured, strict=True)
        )
        formations, attempts = _formations(spec, train, pool, workers, progress)
        scenes = _scenes(spec, test, pool, progress)
    finally:
        pool.shutdown()
    queries: list[Query] = []
    for s in scenes:
        if s.canonical:
            k = int(s.id.split("_")[-1])
            rng = np.random.default_rng([spec.seed, 0xCA9E, k])
        else:
            rng = np.random.default_rng([s.seed, 0x9E])
        queries += scene_queries(s, spec.queries_per_scene, rng)
    manifest = _manifest(spec, catalogue, chosen, objects, attempts, formations, scenes, queries)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "objects.json", json_text(dump_objects(objects)))
    atomic_write_text(out / "formations.json", json_text(dump_formations(formations)))
    atomic_write_text(out / "scenes.json", json_text(dump_scenes(scenes)))
    atomic_write_text(out / "queries.json", json_text(dump_queries(queries)))
    atomic_write_text(out / "manifest.json", json_text(manifest))
    return manifest


def _formations(
    spec: DatasetSpec, train: list[ObjectSpec], pool: Executor | _Serial, workers: int, progress: bool
) -> tuple[tuple[Formation, ...], list[FormationAttempt]]:
    vocab = load_tabletop_vocabulary()
    need = spec.formations_per_relation
    batch = max(4, 4 * workers)
    kept_all: list[Formation] = []
    attempts_all: list[FormationAttempt] = []
    with Progress(need * len(vocab.spatial_relations), "formations", unit="kept", enabled=progress) as bar:
        for rel in vocab.spatial_relations:
            attempts: list[FormationAttempt] = []
            kept = 0
            j = 0
            while kept < need:
                if j >= spec.max_attempts_per_relation:
                    raise SimulationError(
                        f"only {kept} of {need} '{rel}' formations stood after {j} attempts; "
                        "lower formations_per_relation or check the placement parameters"
                    )
                args = [(rel, j + b, train, spec.seed, spec.trial, spec.formation) for b in range(batch)]
                for a in pool.map(_formation_task, args):
                    if kept >= need:
                        break  # attempts after the last needed one are not part of the dataset
                    attempts.append(a)
                    if a.kept:
                        kept += 1
                        bar.update(1)
                j += batch
            attempts_all += attempts
            kept_all += [
                Formation(a.first, a.second, a.relation, _frozen(a.features), a.axes)
                for a in attempts
                if a.kept and a.features is not None and a.axes is not None
            ]
    return tuple(kept_all), attempts_all


def _scenes(spec: DatasetSpec, test: list[ObjectSpec], pool: Executor | _Serial, progress: bool) -> tuple[Scene, ...]:
    tasks: list[tuple[str, int, Sequence[ObjectSpec], int, DatasetSpec]] = []
    if spec.canonical:
        tasks += [("canonical", k, test, spec.seed, spec) for k in range(len(CANONICAL_SCENES))]
    tasks += [("generated", k, test, spec.seed, spec) for k in range(spec.generated_scenes)]
    out: list[Scene] = []
    with Progress(len(tasks), "scenes", unit="scene", enabled=progress) as bar:
        for s in pool.map(_scene_task, tasks):
            out.append(s)
            bar.update(1)
    return tuple(out)


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64).copy()
    a.flags.writeable = False
    return a


def _manifest(
    spec: DatasetSpec,
    catalogue: Sequence[ObjectSpec],
    chosen: Sequence[ObjectSpec],
    objects: Sequence[TabletopObject],
    attempts: Sequence[FormationAttempt],
    formations: Sequence[Formation],
    scenes: Sequence[Scene],
    queries: Sequence[Query],
) -> dict[str, Any]:
    vocab = load_tabletop_vocabulary()
    noun = {s.id: s.noun for s in catalogue}
    adjective_counts = {}
    for pair in vocab.adjective_pairs:
        key = f"{pair[0]}|{pair[1]}"
        c = Counter(o.adjectives[key] for o in objects)
        adjective_counts[key] = {pair[0]: c[pair[0]], pair[1]: c[pair[1]]}
    per_relation: dict[str, dict[str, int]] = {}
    per_pair: dict[str, dict[str, dict[str, int]]] = {}
    reasons: dict[str, dict[str, int]] = {}
    axis_states: dict[str, dict[str, dict[str, int]]] = {}
    for rel in vocab.spatial_relations:
        ra = [a for a in attempts if a.relation == rel]
        per_relation[rel] = {"kept": sum(a.kept for a in ra), "discarded": sum(not a.kept for a in ra)}
        reasons[rel] = dict(sorted(Counter(a.reason for a in ra if not a.kept).items()))
        table: dict[str, dict[str, int]] = {}
        for a in ra:
            k = f"{noun[a.first]}|{noun[a.second]}"
            entry = table.setdefault(k, {"kept": 0, "discarded": 0})
            entry["kept" if a.kept else "discarded"] += 1
        per_pair[rel] = dict(sorted(table.items()))
        fr = [f for f in formations if f.relation == rel]
        axis_states[rel] = {axis.value: dict(sorted(Counter(f.axes[axis] for f in fr).items())) for axis in Axis}
    relations = sum(len(s.pairs) for s in scenes)
    return {
        "format": DATASET_FORMAT,
        "seed": spec.seed,
        "generator": "semantic_map.sim.tabletop.dataset.generate_dataset",
        "parameters": {
            "objects_per_noun": spec.objects_per_noun,
            "formations_per_relation": spec.formations_per_relation,
            "canonical": spec.canonical,
            "generated_scenes": spec.generated_scenes,
            "min_objects": spec.min_objects,
            "max_objects": spec.max_objects,
            "queries_per_scene": spec.queries_per_scene,
            "trial": _plain(asdict(spec.trial)),
            "formation": _plain(asdict(spec.formation)),
            "scene": _plain({k: v for k, v in asdict(spec.scene).items() if k != "trial"}),
        },
        "catalogue": [_plain(asdict(s)) for s in chosen],
        "counts": {
            "objects": len(objects),
            "objects_per_noun": {n: sum(o.noun == n for o in objects) for n in vocab.nouns},
            "split": {sp: sum(o.split == sp for o in objects) for sp in ("train", "test")},
            "adjectives": adjective_counts,
            "formations": {"kept": len(formations), "attempts": len(attempts)},
            "formations_per_relation": per_relation,
            "formation_discard_reasons": reasons,
            "formations_per_relation_and_noun_pair": per_pair,
            "formation_axis_states": axis_states,
            "scenes": len(scenes),
            "canonical_scenes": sum(s.canonical for s in scenes),
            "scene_pairs": relations,
            "canonical_pairs": sum(len(s.pairs) for s in scenes if s.canonical),
            "queries": len(queries),
            "canonical_queries": sum(q.scene.startswith("canonical_") for q in queries),
            "queries_no_such_object": sum(not q.answer for q in queries),
        },
    }


def _plain(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, float):
        return round(x, 9)
    return x


def counts_markdown(manifest: dict[str, Any]) -> str:
    """The counts of a manifest as the Markdown of the dataset README's "Counts" section."""
    c = manifest["counts"]
    vocab = load_tabletop_vocabulary()
    lines = [
        f"Seed {manifest['seed']}. {c['objects']} objects ({c['split']['train']} train, {c['split']['test']} test).",
        "",
        "| noun | objects |",
        "|---|---|",
        *[f"| {n} | {c['objects_per_noun'][n]} |" for n in vocab.nouns],
        "",
        "| adjective pair | counts |",
        "|---|---|",
        *[
            f"| {k.replace('|', chr(92) + '|')} | "
            + ", ".join(f"{a} {v}" for a, v in c["adjectives"][k].items())
            + " |"
            for k in c["adjectives"]
        ],
        "",
        f"Formations: {c['formations']['kept']} kept of {c['formations']['attempts']} attempts.",
        "",
        "| relation | kept | discarded | why discarded |",
        "|---|---|---|---|",
    ]
    for r in vocab.spatial_relations:
        pr = c["formations_per_relation"][r]
        why = ", ".join(f"{k} {v}" for k, v in c["formation_discard_reasons"][r].items()) or "-"
        lines.append(f"| {r} | {pr['kept']} | {pr['discarded']} | {why} |")
    lines += [
        "",
        "True state of the kept formations on each axis (designed relation down):",
        "",
        "| relation | vertical | lateral | depth |",
        "|---|---|---|---|",
    ]
    for r in vocab.spatial_relations:
        states = c["formation_axis_states"][r]
        cells = [", ".join(f"{k} {v}" for k, v in states[a.value].items()) for a in Axis]
        lines.append(f"| {r} | " + " | ".join(cells) + " |")
    lines += ["", "Kept / discarded per relation and noun pair (first noun down, second noun across):", ""]
    for r in vocab.spatial_relations:
        table = c["formations_per_relation_and_noun_pair"][r]
        lines += [
            f"*{r}*",
            "",
            "| first \\ second | " + " | ".join(vocab.nouns) + " |",
            "|---" * (len(vocab.nouns) + 1) + "|",
        ]
        for a in vocab.nouns:
            cells = []
            for b in vocab.nouns:
                e = table.get(f"{a}|{b}")
                cells.append(f"{e['kept']}/{e['discarded']}" if e else "")
            lines.append(f"| {a} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        f"Scenes: {c['scenes']} ({c['canonical_scenes']} canonical with {c['canonical_pairs']} pairs; "
        f"{c['scene_pairs']} pairs in all). Queries: {c['queries']} ({c['canonical_queries']} on the canonical "
        f'scenes; {c["queries_no_such_object"]} answered "no such object").',
    ]
    return "\n".join(lines) + "\n"
