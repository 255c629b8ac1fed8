"""Write the robot-regime calibration percepts: robot-regime scenes of the *training* objects on calibration
seeds (never test seeds), their one-object percepts with the noun and adjectives of their object.

.venv/bin/python tools/make_robot_calibration.py --out datasets/tabletop/robot_calibration.json

(defaults: calibration seeds 5001-5030, 5 scenes each; about 6 minutes on one core). Each percept records the
training object it shows, so that the temperatures can be fitted on objects the detectors were fitted without.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(5001, 5031)))
    parser.add_argument("--scenes", type=int, default=5, help="scenes per seed")
    parser.add_argument("--catalogue-seed", type=int, default=0, help="the training catalogue (default 0)")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    from semantic_map.atomic import atomic_write_text
    from semantic_map.sim.tabletop.objects import build_catalogue
    from semantic_map.sim.tabletop.robot_scenes import generate_robot_scenes
    from semantic_map.web.robot_calibration import (
        CalibrationPercept,
        calibration_percepts,
        calibration_text,
        dump_calibration,
    )

    train = tuple(s for s in build_catalogue(args.catalogue_seed) if s.split == "train")
    percepts: list[CalibrationPercept] = []
    for seed in args.seeds:
        scenes, _ = generate_robot_scenes(seed, args.scenes, objects=train, queries_per_scene=0)
        percepts += calibration_percepts(scenes)
        print(json.dumps({"seed": seed, "percepts": len(percepts)}), flush=True)
    atomic_write_text(args.out, calibration_text(dump_calibration(percepts, args.seeds)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
