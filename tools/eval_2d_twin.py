"""The small apartment recorded twice — as 2D boxes + depth image + CameraInfo, and as Detection3DArray — and
both bags replayed: the places and their types, and the fused object counts, side by side.

    PYTHONPATH=. .venv/bin/python tools/eval_2d_twin.py --seeds 3 5 7 [--keep DIR]

Per seed: ``semantic-map simulate apartment --seed S --small --detections 2d|3d`` (bags kept in ``--keep``
and reused when there), then ``replay(bag, label_map="vocabulary", min_score=0.6)`` — what
``semantic-map replay run.mcap --label-map vocabulary --min-score 0.6`` does. Prints the rooms of each
recording, whether they are equal, and the 2D count against the 3D one (the target: within 10 %).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path


def record(seed: int, detections: str, folder: Path) -> Path:
    bag = folder / f"apartment_{seed}_{detections}.mcap"
    if not bag.exists():
        env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
        cmd = [sys.executable, "-m", "semantic_map", "simulate", "apartment", "--seed", str(seed), "--small",
               "--detections", detections, "--out", str(bag), "--quiet"]  # fmt: skip
        subprocess.run(cmd, check=True, env=env, capture_output=True, text=True)
    return bag


def replayed(bag: Path) -> tuple[int, list[str | None]]:
    from semantic_map.ros import replay

    smap = replay(bag, label_map="vocabulary", min_score=0.6)
    return len(smap.objects), [p.type for p in smap.places]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, nargs="+", default=[3, 5])
    ap.add_argument("--keep", help="keep the bags in this folder (and reuse those already there)")
    args = ap.parse_args(argv)
    folder = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="eval_2d_twin_"))
    folder.mkdir(parents=True, exist_ok=True)
    worst = 0.0
    for seed in args.seeds:
        n2, rooms2 = replayed(record(seed, "2d", folder))
        n3, rooms3 = replayed(record(seed, "3d", folder))
        gap = 100.0 * (n2 - n3) / n3
        worst = max(worst, abs(gap))
        print(f"seed {seed}: rooms 2D {rooms2}, 3D {rooms3} ({'equal' if rooms2 == rooms3 else 'DIFFERENT'}); "
              f"fused objects 2D {n2}, 3D {n3} ({gap:+.1f} %)", flush=True)  # fmt: skip
    print(f"largest count gap {worst:.1f} % (target <= 10 %)")
    if not args.keep:
        import shutil

        shutil.rmtree(folder)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
