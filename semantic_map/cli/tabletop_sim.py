"""``semantic-map simulate tabletop --seed N --out DIR``: regenerate the tabletop dataset in MuJoCo."""

from __future__ import annotations

import argparse
import json
import logging
import os
import time
from typing import Any

from ..errors import InputError
from ..extras import Extra

__all__ = ["register", "run_simulate_tabletop"]

log = logging.getLogger("semantic_map.cli")


def _non_negative(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {v}")
    return v


def _at_least_two(text: str) -> int:
    v = _non_negative(text)
    if v < 2:
        raise argparse.ArgumentTypeError(f"expected an integer >= 2 (one train and one test object per noun), got {v}")
    return v


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--seed", type=_non_negative, default=0, help="dataset seed (default 0: the committed dataset)")
    p.add_argument("--out", required=True, help="output directory (created; files are replaced atomically)")
    p.add_argument(
        "--workers",
        type=_non_negative,
        default=min(2, os.cpu_count() or 1),
        help="worker processes (results do not depend on it; default: min(2, CPUs))",
    )
    p.add_argument(
        "--objects-per-noun",
        type=_at_least_two,
        default=10,
        help="object instances per noun (sizes, materials, fills varied within each; default 10: the paper's 60)",
    )
    p.add_argument("--formations-per-relation", type=_non_negative, default=100, help="kept formations per relation")
    p.add_argument(
        "--generated-scenes", type=_non_negative, default=10, help="random test scenes after the canonical 5"
    )
    p.add_argument("--no-canonical", action="store_true", help="skip the five canonical scenes")
    p.add_argument("--queries-per-scene", type=_non_negative, default=20)
    p.add_argument(
        "--objects",
        type=lambda t: tuple(_non_negative(x) for x in t.split(",") if x),
        default=None,
        help="comma-separated object ids to measure (default: all of the catalogue); for quick runs",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.add_argument(
        "--regime",
        choices=("paper", "robot"),
        default="paper",
        help="'paper' (default): the whole dataset (objects, formations, the clean test scenes, queries); 'robot': "
        "only test scenes of the robot regime (--generated-scenes of them, fresh unseen objects, segmented by the "
        "perception pipeline) and their queries, written as robot_scenes.json, robot_queries.json and "
        "robot_manifest.json (score them with 'evaluate tabletop --robot-scenes DIR')",
    )


def run_simulate_robot_scenes(args: argparse.Namespace) -> int:
    """``simulate tabletop --regime robot``: robot-regime test scenes and their queries only."""
    from pathlib import Path

    from ..atomic import atomic_write_text
    from ..sim.tabletop.robot_scenes import generate_robot_scenes
    from ..tabletop_data import dump_queries, json_text
    from ..tabletop_data.percepts import dump_perceived_scenes

    n = args.generated_scenes
    if n < 1:
        raise InputError(f"--regime robot writes --generated-scenes scenes; give at least 1, got {n}")
    t0 = time.perf_counter()
    scenes, queries = generate_robot_scenes(args.seed, n, queries_per_scene=args.queries_per_scene)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "robot_scenes.json", json_text(dump_perceived_scenes(scenes)))
    atomic_write_text(out / "robot_queries.json", json_text(dump_queries(queries)))
    counts = {
        "scenes": len(scenes),
        "objects": sum(len(s.truth.objects) for s in scenes),
        "percepts": sum(len(s.percepts.objects) for s in scenes),
        "merged": sum(s.merged for s in scenes),
        "fragments": sum(s.fragments for s in scenes),
        "unmatched": sum(s.unmatched for s in scenes),
        "queries": len(queries),
    }
    manifest = {
        "format": "semantic_map.tabletop_robot_scenes/1",
        "regime": "robot",
        "seed": args.seed,
        "counts": counts,
    }
    atomic_write_text(out / "robot_manifest.json", json_text(manifest))
    print(json.dumps({"out": str(out), "seconds": round(time.perf_counter() - t0, 1), **counts}))
    return 0


def run_simulate_tabletop(args: argparse.Namespace) -> int:
    from ..sim.tabletop.dataset import DatasetSpec, generate_dataset

    if getattr(args, "regime", "paper") == "robot":
        return run_simulate_robot_scenes(args)

    spec = DatasetSpec(
        seed=args.seed,
        objects_per_noun=args.objects_per_noun,
        object_ids=args.objects,
        formations_per_relation=args.formations_per_relation,
        canonical=not args.no_canonical,
        generated_scenes=args.generated_scenes,
        queries_per_scene=args.queries_per_scene,
    )
    t0 = time.perf_counter()
    manifest: dict[str, Any] = generate_dataset(
        spec, args.out, workers=max(1, args.workers), progress=not args.no_progress
    )
    c = manifest["counts"]
    log.info("tabletop dataset written to %s in %.1f s", args.out, time.perf_counter() - t0)
    print(
        json.dumps(
            {
                "out": str(args.out),
                "seconds": round(time.perf_counter() - t0, 1),
                "objects": c["objects"],
                "formations": c["formations"],
                "scenes": c["scenes"],
                "queries": c["queries"],
            }
        )
    )
    return 0


def register(top: Any, groups: dict[str, Any]) -> None:
    """Add ``simulate tabletop`` to the ``simulate`` group."""
    p = groups["simulate"].add_parser(
        "tabletop",
        help="generate the tabletop dataset (objects, formations, scenes, queries) in MuJoCo",
        description="Simulate the tabletop objects (6 nouns x --objects-per-noun), behaviours, formations and "
        "test scenes; write the dataset.",
    )
    add_arguments(p)
    p.set_defaults(func=run_simulate_tabletop, extras=(Extra.SIM, Extra.PERCEPTION))
