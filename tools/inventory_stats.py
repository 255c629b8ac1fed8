#!/usr/bin/env python3
"""Mean object counts per room type of real room inventories (BEHAVIOR-1K), in home-vocabulary terms.

    python tools/inventory_stats.py INVENTORY_FILE [--types bed sofa ...]
    python tools/inventory_stats.py INVENTORY --compare datasets/homes      # ours / real side by side

Categories map to home types by the shipped ``behavior`` label map; see semantic_map/layout/inventories.py.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

from semantic_map.errors import SemanticMapError
from semantic_map.layout.home_report import TABLE_TYPES
from semantic_map.layout.inventories import load_inventories, mean_counts
from semantic_map.places_dataset import load_places
from semantic_map.vocabulary import load_home_vocabulary


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("inventories", type=Path, help="the BEHAVIOR-1K combined_room_object_list.json")
    ap.add_argument("--types", nargs="+", default=list(TABLE_TYPES), help="object types to list")
    ap.add_argument("--compare", type=Path, help="a home place dataset folder: print its means beside")
    args = ap.parse_args(argv)
    try:
        rooms = load_inventories(args.inventories)
        ours = {}
        if args.compare is not None:
            places = load_places(args.compare, load_home_vocabulary())
            ours = mean_counts([(p.place_type, Counter(o.label for o in p.objects)) for p in places])
    except SemanticMapError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    real = mean_counts([(r.place_type, r.counts) for r in rooms])
    n = Counter(r.place_type for r in rooms)
    types = [t for t in load_home_vocabulary().place_types if t in real]
    print("object type".ljust(16) + "".join(f"{t} ({n[t]})".rjust(18) for t in types))
    for ot in args.types:
        cells = []
        for t in types:
            r = real[t].get(ot, 0.0)
            cells.append((f"{ours.get(t, {}).get(ot, 0.0):.1f} / {r:.1f}" if ours else f"{r:.2f}").rjust(18))
        print(ot.ljust(16) + "".join(cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
