"""Evaluate a model file on place layouts it has never seen: datasets generated from other seeds.

    python tools/eval_unseen_places.py --models place_models/office_kitchen.json --seeds 11 12 13

Prints, per seed, Table I correct, Table III correct (of classified, of all) and the places typed right
(every place counts, whatever its split). ``--save DIR`` also writes each dataset as place files.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from semantic_map.concepts import load_model_set
from semantic_map.evaluation import evaluate_places
from semantic_map.layout import generate_dataset
from semantic_map.places_dataset import save_place


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--models", type=Path, default=None, help="model file (default: the shipped one)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[11, 12, 13])
    parser.add_argument("--save", type=Path, help="write each generated dataset to DIR/seed_<s>/")
    args = parser.parse_args()
    models = load_model_set(args.models)
    typed = total = 0
    for seed in args.seeds:
        places = [room.place for room in generate_dataset(seed)]
        if args.save:
            for p in places:
                save_place(p, args.save / f"seed_{seed}" / f"{p.place_id}.json")
        rep = evaluate_places(places, models)
        n = rep.clustering["total"]
        c = rep.conceptualization["constrained"]
        ok = sum(v[0] for v in rep.places["constrained"].values())
        typed += ok
        total += len(places)
        print(
            f"seed {seed}: {len(places)} places, {n} objects; clustering correct {rep.clustering['correct'] / n:.1%}; "
            f"constrained correct {c['correct'] / (c['correct'] + c['incorrect']):.1%} of classified, "
            f"{c['correct'] / n:.1%} of all; places typed right {ok}/{len(places)}"
        )
    print(f"places typed right in all: {typed}/{total}")
    return 0 if typed == total else 1


if __name__ == "__main__":
    raise SystemExit(main())
