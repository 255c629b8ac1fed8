"""Do kitchens full of cupboards stay kitchens, and offices with a few cupboards stay offices?

    python tools/check_kitchen_cupboards.py --seeds 11 12 13 [--models FILE] [--kitchen-cupboards 10 12]

Takes the rooms of datasets the layout model generates from seeds never used for training (every room
is held out), drops the cupboards the rooms already hold, and spreads ``n`` cupboards along the walls
(0.3 m from the wall, base cabinets at 0.45 m and wall cabinets at 1.8 m, alternating; evenly spread, or
with ``--module-m W`` in one run of W-wide modules as a kitchen's cabinets stand), free-standing (in
no group): ``n`` drawn from ``--kitchen-cupboards`` per kitchen and from ``--office-cupboards`` per office.
Each cupboard is fed right after the room's object nearest to it, so the robot meets it where it
walks. Every room goes through the API (``SemanticMap`` with the model, one room polygon, the objects
in their order) and the tool prints how many kitchens come out ``kitchen`` and offices ``office``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from semantic_map import Detection, SemanticMap
from semantic_map.layout import generate_dataset
from semantic_map.records import LabelledPlace

Vec3 = tuple[float, float, float]


def wall_points(polygon: tuple[tuple[float, float], ...], n: int, rng: np.random.Generator,
                module_m: float | None) -> list[Vec3]:
    """``n`` points along the loop 0.3 m inside a rectangle's walls, from a random start: evenly spread
    (``module_m`` None), or as a run of cabinet modules ``module_m`` wide, a wall cabinet over each base one."""
    xs = [p[0] for p in polygon]
    ys = [p[1] for p in polygon]
    x0, x1, y0, y1 = min(xs) + 0.3, max(xs) - 0.3, min(ys) + 0.3, max(ys) - 0.3
    a, b = x1 - x0, y1 - y0
    perimeter = 2 * (a + b)
    start = float(rng.uniform(0.0, perimeter))
    out: list[Vec3] = []
    for i in range(n):
        step = perimeter / n if module_m is None else module_m / 2
        s = (start + (i if module_m is None else i // 2 * 2) * step) % perimeter
        if s < a:
            x, y = x0 + s, y0
        elif s < a + b:
            x, y = x1, y0 + s - a
        elif s < 2 * a + b:
            x, y = x1 - (s - a - b), y1
        else:
            x, y = x0, y1 - (s - 2 * a - b)
        out.append((round(x, 3), round(y, 3), 0.45 if i % 2 == 0 else 1.8))
    return out


def with_cupboards(place: LabelledPlace, n: int, rng: np.random.Generator,
                   module_m: float | None = None) -> list[tuple[str, Vec3]]:
    """The place's objects without its cupboards, and ``n`` cupboards spliced in after their nearest object."""
    objects = [(o.label, o.position) for o in place.objects if o.label != "cupboard"]
    assert place.polygon_xy is not None
    after: dict[int, list[tuple[str, Vec3]]] = {}
    for p in wall_points(place.polygon_xy, n, rng, module_m):
        k = min(range(len(objects)), key=lambda i: math.dist(objects[i][1], p))
        after.setdefault(k, []).append(("cupboard", p))
    out: list[tuple[str, Vec3]] = []
    for i, obj in enumerate(objects):
        out.append(obj)
        out.extend(after.get(i, []))
    return out


def typed(place: LabelledPlace, objects: list[tuple[str, Vec3]], models: str | None) -> str | None:
    assert place.polygon_xy is not None
    smap = SemanticMap(models, room_polygons=[place.polygon_xy])
    for label, position in objects:
        smap.add(Detection(label, position))
    places = smap.places
    return places[0].type if places else None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--models", type=Path, default=None, help="model file (default: the shipped one)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[11, 12, 13])
    parser.add_argument("--kitchen-cupboards", type=int, nargs=2, default=[10, 12], metavar=("MIN", "MAX"))
    parser.add_argument("--office-cupboards", type=int, nargs=2, default=[2, 4], metavar=("MIN", "MAX"))
    parser.add_argument("--module-m", type=float, default=None,
                        help="stack the cupboards in a run of modules this wide (default: spread evenly)")
    args = parser.parse_args()
    models = None if args.models is None else str(args.models)
    right = {"office": 0, "kitchen": 0}
    total = {"office": 0, "kitchen": 0}
    plain = {"office": 0, "kitchen": 0}
    for seed in args.seeds:
        rng = np.random.default_rng(seed)
        for room in generate_dataset(seed):
            place = room.place
            lo, hi = args.kitchen_cupboards if place.place_type == "kitchen" else args.office_cupboards
            n = int(rng.integers(lo, hi + 1))
            objects = with_cupboards(place, n, rng, args.module_m)
            got = typed(place, objects, models)
            bare = typed(place, [(o.label, o.position) for o in place.objects if o.label != "cupboard"], models)
            total[place.place_type] += 1
            right[place.place_type] += int(got == place.place_type)
            plain[place.place_type] += int(bare == place.place_type)
            if got != place.place_type:
                print(f"seed {seed} {place.place_id}: {n} cupboards -> {got}")
    for t in ("kitchen", "office"):
        print(f"{t}s typed {t}: {right[t]}/{total[t]} with cupboards along the walls, "
              f"{plain[t]}/{total[t]} without any cupboard")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
