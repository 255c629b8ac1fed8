"""``make demo``: the whole story on a fresh machine.

1. Train the office/kitchen models on ``datasets/places`` and print Tables I–IV beside the paper's figures
   (with a top-down figure per place, like Fig. 3/4 of seed 001).
2. Simulate a MuJoCo apartment (a corridor, offices and kitchens), record the robot's detections and TF into
   an mcap bag, replay the bag into a semantic map, write the map JSON, a top-down PNG and a marker bag, and
   print each room's true type beside the classified one, with the group concepts.

Run from the repository root: ``python -m semantic_map.demo [--out DIR] [--seed N] [--skip-apartment]``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .cli import main as cli_main


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m semantic_map.demo", description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("out/demo"), help="output folder (default %(default)s)")
    parser.add_argument("--data", type=Path, default=Path("datasets/places"), help="place dataset folder")
    parser.add_argument("--seed", type=int, default=None, help="apartment seed (default: the demo's own)")
    parser.add_argument("--skip-apartment", action="store_true", help="only the office/kitchen tables")
    args = parser.parse_args(argv)
    out: Path = args.out
    model = out / "office_kitchen.json"
    steps = [
        ["train", "places", "--data", str(args.data), "--out", str(model)],
        [
            "evaluate", "places", "--data", str(args.data), "--models", str(model),
            "--json", str(out / "tables.json"), "--figures", str(out / "figures"),
        ],
    ]
    for step in steps:
        print("$ semantic-map " + " ".join(step), flush=True)
        code = cli_main(step)
        if code != 0:
            return code
        print()
    print(f"office/kitchen outputs: model {model}, tables {out / 'tables.json'}, figures {out / 'figures'}/*.png")
    if args.skip_apartment:
        return 0
    from .sim.apartment.demo import DEMO_SEED, run_apartment_demo

    seed = DEMO_SEED if args.seed is None else args.seed
    print(f"\n$ semantic-map simulate apartment --seed {seed} ... && semantic-map replay ...", flush=True)
    print(run_apartment_demo(out / "apartment", seed=seed, models=model))
    return 0


if __name__ == "__main__":
    sys.exit(main())
