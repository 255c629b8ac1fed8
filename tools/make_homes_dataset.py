#!/usr/bin/env python3
"""Generate the home place dataset (offices, kitchens, bedrooms, living rooms, bathrooms, dining rooms,
corridors) with its held-out split, and its README.

    python tools/make_homes_dataset.py --seed 2024 --out datasets/homes \\
        --inventories INVENTORY_FILE
    python tools/make_homes_dataset.py --check          # exit 1 if the committed place files differ

Same seed, same files, byte for byte. See semantic_map/layout/home.py and home_catalog.py for the model.
Without ``--inventories`` the README's table holds the generator's means only.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from semantic_map.atomic import atomic_write_text
from semantic_map.errors import SemanticMapError
from semantic_map.layout.home import DEFAULT_HOME_SEED, generate_homes
from semantic_map.layout.home_report import render_homes_readme
from semantic_map.places_dataset import place_to_json
from semantic_map.vocabulary import load_home_vocabulary


def dataset_files(seed: int, inventories: Path | None) -> dict[str, str]:
    vocab = load_home_vocabulary()
    places = generate_homes(seed)
    files = {f"{p.place_id}.json": place_to_json(p, vocab) for p in places}
    command = f"python tools/make_homes_dataset.py --seed {seed} --out datasets/homes"
    if inventories is not None:
        command += " --inventories " + inventories.name  # the BEHAVIOR-1K file, wherever it is kept
    files["README.md"] = render_homes_readme(places, seed, command, inventories)
    return files


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=DEFAULT_HOME_SEED, help=f"generator seed (default {DEFAULT_HOME_SEED})")
    ap.add_argument("--out", type=Path, default=Path("datasets/homes"), help="output folder")
    ap.add_argument("--inventories", type=Path, help="BEHAVIOR-1K room inventories file, for the README's table")
    ap.add_argument("--check", action="store_true", help="compare the place files with --out instead of writing")
    args = ap.parse_args(argv)
    try:
        files = dataset_files(args.seed, args.inventories)
    except SemanticMapError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.check:
        bad = [n for n, text in files.items() if n.endswith(".json")
               and (not (args.out / n).is_file() or (args.out / n).read_text(encoding="utf-8") != text)]
        print(f"{len(bad)} of {len(files) - 1} place files differ" + (f": {bad[:5]}" if bad else ""))
        return 1 if bad else 0
    args.out.mkdir(parents=True, exist_ok=True)
    for old in args.out.glob("*.json"):
        if old.name not in files:
            old.unlink()
    for name, text in files.items():
        atomic_write_text(args.out / name, text)
    print(f"wrote {len(files) - 1} place files and README.md to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
