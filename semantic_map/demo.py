"""``make demo``: train the office/kitchen models, print Tables I–IV beside the paper, write the figures.

Run from the repository root: ``python -m semantic_map.demo [--out DIR]``.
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
    print(f"demo outputs: model {model}, tables {out / 'tables.json'}, figures {out / 'figures'}/*.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
