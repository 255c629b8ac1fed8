"""Cross-validate κ of the concept layer over whole places (GridSearchCV, GroupKFold on the place ids).

    python tools/select_kappa.py --data datasets/places
    python tools/select_kappa.py --seed 11 --kappa 0.3 0.4 0.5 --splits 3

Trains on the places of the train split (every other parameter at TrainParams' defaults) and prints, per κ,
the mean held-out object-weighted ``correct`` and ``classified`` shares of both variants (see
semantic_map.concepts.tuning), the classified gap "constrained − distinctiveness-only", and the κ the
constrained model's search picks. ``--seed S`` uses the generated dataset of seed S instead of ``--data``.
Nothing is written.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from semantic_map.concepts.tuning import KAPPA_GRID, search_kappa
from semantic_map.layout import generate_dataset
from semantic_map.places_dataset import load_places


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", type=Path, default=Path("datasets/places"), help="place files (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=None, help="a generated dataset instead of --data")
    parser.add_argument("--kappa", type=float, nargs="+", default=list(KAPPA_GRID))
    parser.add_argument("--splits", type=int, default=5, help="GroupKFold folds (default: %(default)s)")
    args = parser.parse_args()
    places = [room.place for room in generate_dataset(args.seed)] if args.seed is not None else load_places(args.data)
    search = search_kappa(places, kappas=args.kappa, n_splits=args.splits)
    source = f"seed {args.seed}" if args.seed is not None else str(args.data)
    print(f"{source}: GroupKFold({search.n_splits}) over the train places; held-out object-weighted shares")
    print("kappa   correct C  correct D   classified C  classified D   gap C-D")
    for r in search.rows():
        print(
            f"{r['kappa']:5.2f}   {r['correct_constrained']:9.4f}  {r['correct_distinctiveness']:9.4f}"
            f"   {r['classified_constrained']:12.4f}  {r['classified_distinctiveness']:12.4f}"
            f"   {r['classified_gap']:+.4f}"
        )
    print(f"chosen kappa (constrained, refit on correct): {search.chosen:g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
