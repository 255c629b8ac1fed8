"""Write the robot-regime calibration percepts: robot-regime scenes of the *training* objects on calibration
seeds (never test seeds), their one-object percepts with the noun and adjectives of their object.

.venv/bin/python tools/make_robot_calibration.py --out datasets/tabletop/robot_calibration.json --jobs 2

(defaults: the training objects of the default model's training dataset, ``datasets/tabletop_large``, 225
objects; calibration seeds 5001-5030, 5 scenes each; about 7 minutes on one core; ``--jobs N`` simulates N seeds
at a time, the file the same). The objects are rebuilt from the dataset's catalogue (its manifest's ``seed`` and
``objects_per_noun``), so each percept records the training object it shows and the temperatures can be fitted on
objects the detectors were fitted without. Every pair of one-object percepts of a scene is written as a
calibration pair with its objects' truth (the horizontal relation laws are refitted on them).
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from pathlib import Path
from typing import Any


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(5001, 5031)))
    parser.add_argument("--scenes", type=int, default=5, help="scenes per seed")
    parser.add_argument(
        "--train",
        type=Path,
        default=None,
        help="the training dataset whose training objects the scenes show (default: the default model's, "
        "datasets/tabletop_large)",
    )
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--jobs", type=int, default=1, help="seeds simulated at a time (processes)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        print(f"error: --jobs must be >= 1, got {args.jobs}", file=sys.stderr)
        return 2
    from semantic_map.atomic import atomic_write_text
    from semantic_map.sim.tabletop.objects import OBJECTS_PER_NOUN, build_catalogue
    from semantic_map.tabletop_data import default_training_dir, load_tabletop_dataset
    from semantic_map.web.robot_calibration import (
        CalibrationPair,
        CalibrationPercept,
        calibration_pairs,
        calibration_percepts,
        calibration_text,
        dump_calibration,
    )

    directory = args.train if args.train is not None else default_training_dir()
    dataset = load_tabletop_dataset(directory)
    seed = int(dataset.manifest.get("seed", 0))
    per_noun = int(dataset.manifest.get("parameters", {}).get("objects_per_noun", OBJECTS_PER_NOUN))
    train = tuple(s for s in build_catalogue(seed, objects_per_noun=per_noun) if s.split == "train")
    if {s.id: s.noun for s in train} != {o.id: o.noun for o in dataset.split("train")}:
        print(
            f"error: the catalogue of seed {seed} with {per_noun} objects per noun is not the training split of "
            f"{directory}; pass the dataset the catalogue was generated for",
            file=sys.stderr,
        )
        return 2
    percepts: list[CalibrationPercept] = []
    pairs: list[CalibrationPair] = []
    jobs = [(s, args.scenes, train) for s in args.seeds]
    with ProcessPoolExecutor(args.jobs) if args.jobs > 1 else nullcontext() as pool:
        runs = pool.map(_scenes_of_seed, jobs) if pool is not None else map(_scenes_of_seed, jobs)
        for s, scenes in zip(args.seeds, runs, strict=True):
            pairs += calibration_pairs(scenes, start=len(percepts))
            percepts += calibration_percepts(scenes)
            print(json.dumps({"seed": s, "percepts": len(percepts), "pairs": len(pairs)}), flush=True)
    atomic_write_text(args.out, calibration_text(dump_calibration(percepts, args.seeds, pairs)))
    return 0


def _scenes_of_seed(job: tuple[int, int, Any]) -> Any:
    """The robot-regime scenes of one calibration seed (no queries)."""
    from semantic_map.sim.tabletop.robot_scenes import generate_robot_scenes

    seed, n_scenes, objects = job
    scenes, _ = generate_robot_scenes(seed, n_scenes, objects=objects, queries_per_scene=0)
    return scenes


if __name__ == "__main__":
    sys.exit(main())
