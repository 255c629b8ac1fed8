"""The README of ``datasets/homes``: what it holds, how it was made, and its mean object counts per room type
beside those of real rooms (the BEHAVIOR-1K inventories, when their file is given)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

from ..records import LabelledPlace
from ..vocabulary import load_home_vocabulary
from .inventories import load_inventories, mean_counts

__all__ = ["render_homes_readme"]

# Object types whose means the README's table compares (furniture and fixtures a room is known by).
TABLE_TYPES = (
    "bed", "pillow", "nightstand", "wardrobe", "dresser", "sofa", "armchair", "coffee_table", "tv", "bookcase",
    "shelf", "cabinet", "wall_cabinet", "base_cabinet", "countertop", "fridge", "oven", "stove", "sink",
    "dishwasher", "microwave", "dining_table", "chair", "office_chair", "desk", "monitor", "keyboard", "toilet",
    "mirror", "shower", "bathtub", "picture", "lamp", "floor_lamp", "pot_plant", "book", "plate", "mug",
)


def render_homes_readme(places: list[LabelledPlace], seed: int, command: str, inventories: Path | None) -> str:
    vocab = load_home_vocabulary()
    n_type = Counter(p.place_type for p in places)
    n_test = Counter(p.place_type for p in places if p.split == "test")
    ours = mean_counts([(p.place_type, Counter(o.label for o in p.objects)) for p in places])
    real: dict[str, dict[str, float]] = {}
    n_real: Counter[str] = Counter()
    if inventories is not None:
        rooms = load_inventories(inventories)
        real = mean_counts([(r.place_type, r.counts) for r in rooms])
        n_real = Counter(r.place_type for r in rooms)
    n_obj = sum(len(p.objects) for p in places)
    out = [
        "# Home place dataset",
        "",
        f"{len(places)} rooms of homes and offices, {n_obj} objects, in the format `semantic_map.place/1` with the "
        "home vocabulary's names (`semantic_map/data/home_vocabulary.json`), from the home layout model "
        "(`semantic_map/layout/home.py`, its room contents in `home_catalog.py`). Every fourth room of each type "
        f"is held out (`\"split\": \"test\"`). Seed {seed}; made by",
        "",
        f"    {command}",
        "",
        "| place type | rooms | held out | mean objects | mean groups |",
        "|---|---|---|---|---|",
    ]
    for t in vocab.place_types:
        ps = [p for p in places if p.place_type == t]
        if not ps:
            continue
        objs = sum(len(p.objects) for p in ps) / len(ps)
        groups = sum(len({o.group for o in p.objects if o.group is not None}) for p in ps) / len(ps)
        out.append(f"| {t} | {n_type[t]} | {n_test[t]} | {objs:.1f} | {groups:.1f} |")
    out += [
        "",
        "## Mean objects per room: this dataset beside real rooms",
        "",
        "Mean count per room of each object type, ours / real, where real is the mean over the rooms of that type in "
        "the BEHAVIOR-1K inventories (artist-made houses and offices; private and shared offices and meeting rooms "
        "count as offices, children's rooms as bedrooms), their categories mapped to home types by the shipped "
        "`behavior` label map. The inventories count everything in a room, including what a camera does not see (the "
        "plates stacked inside a kitchen's cabinets); the layout model holds what it sees. Computed by "
        "`python tools/inventory_stats.py INVENTORY_FILE` (the README's own table: the command above).",
        "",
    ]
    types = [t for t in vocab.place_types if t in ours]
    header = "| object type | " + " | ".join(
        f"{t} ({n_type[t]}" + (f" / {n_real[t]})" if real else ")") for t in types) + " |"
    out += [header, "|---|" + "---|" * len(types)]
    for ot in TABLE_TYPES:
        cells = []
        for t in types:
            a = ours.get(t, {}).get(ot, 0.0)
            cells.append(f"{a:.1f} / {real.get(t, {}).get(ot, 0.0):.1f}" if real else f"{a:.1f}")
        out.append(f"| {ot} | " + " | ".join(cells) + " |")
    out += [
        "",
        "## How the rooms are made",
        "",
        "Each room type has a recipe (`home_catalog.ROOMS`): the groups it holds, each with a probability and the "
        "object types that make it up (each present with its own probability and count range), free-standing "
        "objects, and clutter — portable objects of any room. Groups of other rooms' concepts appear at the rates "
        "the inventories show them (a desk in a fifth of the bedrooms, a breakfast table in a third of the "
        "kitchens), so the models are trained on rooms that vary as real ones do. A third of the rooms are labelled "
        "with generic names for cabinets and chairs (`cabinet`, `chair`), as detectors without the finer names "
        "report them. Kitchens hold their cabinets in counter runs: wall cabinets above base cabinets. Curtains "
        "belong to no group, in bathrooms too: window curtains hang in every room type and a detector's shower "
        "curtain is one more `curtain`, so a curtain says nothing of what a room is for.",
        "",
    ]
    return "\n".join(out)
