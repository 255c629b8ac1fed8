#!/usr/bin/env python3
"""How the home model types real rooms: the BEHAVIOR-1K room inventories fed through the concept and place
layers, per room type, as a detector with each label set would see them.

    python tools/eval_inventories.py INVENTORY_FILE --models home

Each inventory room of a home place type becomes a bag of home-vocabulary objects (its categories mapped by
the shipped ``behavior`` label map); for a detector view (``--view coco80``/``lvis``) only the types some
class of that label map names are kept — what a COCO-80 or an LVIS detector can report. The inventories
hold no positions, so every object is put at one point and the incremental clusterer groups them by its
concept rule alone (furniture first, then the rest, in the file's order); the groups' concepts then type
the room. This is evidence on real rooms, not a training set: nothing was tuned on it beyond the design of
the layout model from the inventories' counts.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter, defaultdict
from pathlib import Path

from semantic_map.concepts import load_model_set
from semantic_map.errors import SemanticMapError
from semantic_map.evaluation import confusion_matrix, format_confusion, per_type_accuracy
from semantic_map.layout.home_catalog import BIG
from semantic_map.layout.inventories import load_inventories
from semantic_map.mapping import IncrementalClusterer, MapParams, place_concept_counts
from semantic_map.ros.label_map import load_label_map

VIEWS = ("all", "coco80", "lvis")


def view_types(view: str, vocabulary: str) -> set[str] | None:
    if view == "all":
        return None
    return set(load_label_map(view, vocabulary=vocabulary).mapping().values())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("inventories", type=Path, help="the BEHAVIOR-1K combined_room_object_list.json")
    ap.add_argument("--models", default="home", help="a shipped model's name or a model file (default home)")
    ap.add_argument("--view", choices=VIEWS, nargs="+", default=list(VIEWS),
                    help="label sets to view the rooms through (default all three)")
    ap.add_argument("--json", type=Path, help="write the confusion matrices and accuracies here")
    args = ap.parse_args(argv)
    try:
        models = load_model_set(args.models)
        rooms = load_inventories(args.inventories)
    except SemanticMapError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    bundle = models.bundle()
    known = set(bundle.concepts.feature_names_)
    rule = bundle.place_rule
    params = MapParams(multiple_evidence=rule.multiple_evidence if rule is not None else "each")  # type: ignore[arg-type]
    out: dict[str, object] = {}
    for view in args.view:
        keep = view_types(view, models.vocabulary.name)
        truth, decisions = [], []
        for room in rooms:
            labels = [t for t, n in room.counts.items() for _ in range(n) if t in known and (keep is None or t in keep)]
            labels.sort(key=lambda t: t not in BIG)  # stable: furniture first
            clusterer = IncrementalClusterer(bundle.concepts, params)
            for i, t in enumerate(labels):
                clusterer.add(i, t, (0.0, 0.0, 0.0))
            members: dict[int, list[str]] = defaultdict(list)
            for i, g in clusterer.assignments().items():
                members[g].append(labels[i])
            gd = [bundle.concepts.decide(bundle.concepts.counts(ls)) for ls in members.values()]
            counts = place_concept_counts(gd, bundle.places.feature_names_, params, members.values(),
                                          getattr(rule, "telling", None))
            truth.append(room.place_type)
            decisions.append(bundle.decide_place(counts))
        confusion = confusion_matrix(truth, decisions, bundle.places.classes_)
        n = Counter(truth)
        print(format_confusion(confusion, f"INVENTORIES  {len(rooms)} real rooms, {view} view "
                               f"({', '.join(f'{t} {k}' for t, k in n.items())})"))
        out[view] = {"confusion": confusion, "accuracy": per_type_accuracy(confusion)}
    if args.json is not None:
        args.json.write_text(json.dumps(out, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
