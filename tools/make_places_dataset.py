#!/usr/bin/env python3
"""Generate the place dataset (11 offices, 8 kitchens, 991 objects) and its README.

    python tools/make_places_dataset.py --seed 2007 --out datasets/places
    python tools/make_places_dataset.py --check          # exit 1 if the committed files differ

Same seed, same files, byte for byte. See semantic_map/layout/dataset.py for the method.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from semantic_map.atomic import atomic_write_text
from semantic_map.errors import SemanticMapError
from semantic_map.layout.dataset import DEFAULT_SEED, generate_dataset
from semantic_map.layout.params import LayoutParams
from semantic_map.layout.report import render_readme
from semantic_map.places_dataset import place_to_json
from semantic_map.progress import Progress


def dataset_files(seed: int) -> dict[str, str]:
    """File name -> text of every file of the dataset folder."""
    params = LayoutParams()
    with Progress(19, "rooms", unit="room") as bar:
        layouts = generate_dataset(seed, params=params, on_room=lambda _pid: bar.update(1))
    natural = sum(len(r.objects) for r in generate_dataset(seed, params=params, total_objects=None))
    places = [r.place for r in layouts]
    command = f"python tools/make_places_dataset.py --seed {seed} --out datasets/places"
    files = {f"{p.place_id}.json": place_to_json(p) for p in places}
    files["README.md"] = render_readme(places, seed, params, command, natural_objects=natural)
    return files


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED, help=f"generator seed (default {DEFAULT_SEED})")
    ap.add_argument("--out", type=Path, default=Path("datasets/places"), help="output folder")
    ap.add_argument("--check", action="store_true", help="compare with the files in --out instead of writing")
    args = ap.parse_args(argv)
    try:
        files = dataset_files(args.seed)
    except SemanticMapError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    out: Path = args.out
    if args.check:
        stale = [name for name, text in files.items()
                 if not (out / name).is_file() or (out / name).read_text(encoding="utf-8") != text]
        extra = sorted(p.name for p in out.glob("*.json") if p.name not in files) if out.is_dir() else []
        for name in stale:
            print(f"differs: {out / name}", file=sys.stderr)
        for name in extra:
            print(f"not generated: {out / name}", file=sys.stderr)
        return 1 if stale or extra else 0
    for name, text in files.items():
        atomic_write_text(out / name, text)
    extra = sorted(p.name for p in out.glob("*.json") if p.name not in files)
    for name in extra:
        print(f"warning: {out / name} is not part of this dataset; remove it", file=sys.stderr)
    print(f"wrote {len(files)} files to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
