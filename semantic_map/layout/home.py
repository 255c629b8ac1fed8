"""The home layout model: rooms of every home type (and offices) furnished with groups of the home vocabulary.

One room: a rectangle of the type's size range; each group of :data:`home_catalog.ROOMS` that the draw
keeps stands around an anchor — furniture of a run concept (cabinets, shelving, a wardrobe and dresser) in a
row along one axis, ``RUN_SPACING_M`` apart, that of the other concepts around the first piece (chairs
around a table, a nightstand beside a bed) — and the small members stand on or beside a piece of the
group's furniture. Anchors keep ``GROUP_SEPARATION_M`` from one another where the room allows (a small
bathroom does not, and its groups then stand close, as real ones do). Free-standing objects and clutter
stand anywhere, away from the anchors when they can. Objects are listed in the order a robot sweeping the
room along its width sees them, each group's members together, its furniture before the small objects
(furniture is seen from farther away). Same seed, same room.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..records import LabelledObject, LabelledPlace
from ..vocabulary import PlacesVocabulary, load_home_vocabulary
from .home_catalog import BIG, CLUTTER, HEIGHT_M, ROOMS, RUN_CONCEPTS, GroupSpec

__all__ = ["DEFAULT_HOME_COUNTS", "DEFAULT_HOME_SEED", "generate_home_room", "generate_homes"]

DEFAULT_HOME_SEED = 2024
DEFAULT_HOME_COUNTS: Mapping[str, int] = {
    "office": 60, "kitchen": 60, "bedroom": 60, "living_room": 60, "bathroom": 60, "dining_room": 48, "corridor": 48,
}
# A room seen by a detector that has no word for the specific kind reports the generic one (LVIS and most
# open-vocabulary detectors say "cabinet" for wall and base units alike, COCO says "chair"): this share of
# rooms is labelled with the generic names.
GENERIC_NAMES: Mapping[str, str] = {"wall_cabinet": "cabinet", "base_cabinet": "cabinet", "office_chair": "chair"}
GENERIC_ROOM_SHARE = 0.35
GROUP_SEPARATION_M = 2.6
RUN_SPACING_M = 0.6
WALL_MARGIN_M = 0.35

Item = tuple[str, tuple[float, float, float], int | None, str | None]


def _count(rng: np.random.Generator, lo: int, hi: int) -> int:
    return int(rng.integers(lo, hi + 1))


def _draw_members(spec: GroupSpec, rng: np.random.Generator) -> list[str]:
    labels: list[str] = []
    for t, p, lo, hi in spec.members:
        if rng.random() < p:
            labels += [t] * _count(rng, lo, hi)
    need = spec.need or (spec.members[0][0],)
    if not any(t in labels for t in need):
        labels.insert(0, str(need[int(rng.integers(len(need)))]))
    return labels


def _anchor(rng: np.random.Generator, w: float, d: float, taken: list[tuple[float, float]]) -> tuple[float, float]:
    sep = GROUP_SEPARATION_M
    best, best_gap = (w / 2, d / 2), -1.0
    for trial in range(60):
        x = float(rng.uniform(WALL_MARGIN_M, max(WALL_MARGIN_M, w - WALL_MARGIN_M)))
        y = float(rng.uniform(WALL_MARGIN_M, max(WALL_MARGIN_M, d - WALL_MARGIN_M)))
        gap = min((math.hypot(x - a, y - b) for a, b in taken), default=math.inf)
        if gap >= sep * (0.97 ** (trial // 10)):
            return x, y
        if gap > best_gap:
            best, best_gap = (x, y), gap
    return best


def _clip(v: float, hi: float) -> float:
    return min(max(v, 0.05), hi - 0.05)


def _layout_group(concept: str, labels: list[str], anchor: tuple[float, float], w: float, d: float,
                  rng: np.random.Generator) -> list[tuple[str, tuple[float, float, float]]]:
    big = [t for t in labels if t in BIG]
    small = [t for t in labels if t not in BIG]
    ax, ay = anchor
    placed: list[tuple[str, tuple[float, float, float]]] = []
    if concept in RUN_CONCEPTS:
        heading = float(rng.choice([0.0, math.pi / 2]))
        ux, uy = math.cos(heading), math.sin(heading)
        # wall cabinets hang above the base cabinets: one row of floor units, one of wall units
        floor = [t for t in big if t != "wall_cabinet"]
        wall = [t for t in big if t == "wall_cabinet"]
        for row in (floor, wall):
            for j, t in enumerate(row):
                s = (j - (len(row) - 1) / 2) * RUN_SPACING_M
                placed.append((t, (_clip(ax + s * ux, w), _clip(ay + s * uy, d), HEIGHT_M.get(t, 0.4))))
    else:
        for j, t in enumerate(big):
            if j == 0:
                xy = (ax, ay)
            else:
                a = float(rng.uniform(0, 2 * math.pi))
                r = float(rng.uniform(0.55, 0.95))
                xy = (ax + r * math.cos(a), ay + r * math.sin(a))
            placed.append((t, (_clip(xy[0], w), _clip(xy[1], d), HEIGHT_M.get(t, 0.4))))
    hosts = [p for p in placed if p[1][2] < 1.2] or [("", (ax, ay, 0.37))]
    for t in small:
        _, (hx, hy, hz) = hosts[int(rng.integers(len(hosts)))]
        x, y = hx + float(rng.normal(0, 0.18)), hy + float(rng.normal(0, 0.18))
        placed.append((t, (_clip(x, w), _clip(y, d), round(hz * 2 + 0.05, 3) if hz < 0.6 else hz + 0.05)))
    # furniture is seen from farther away than what stands on it: a group's furniture first, then the rest
    n_big = len(placed) - len(small)
    order = [*rng.permutation(n_big), *(n_big + rng.permutation(len(small)))]
    return [placed[int(i)] for i in order]


def _free_position(rng: np.random.Generator, t: str, w: float, d: float,
                   anchors: list[tuple[float, float]]) -> tuple[float, float, float]:
    best, best_gap = (w / 2, d / 2), -1.0
    for _ in range(20):
        x, y = float(rng.uniform(0.1, w - 0.1)), float(rng.uniform(0.1, d - 0.1))
        gap = min((math.hypot(x - a, y - b) for a, b in anchors), default=math.inf)
        if gap >= 1.2:
            best = (x, y)
            break
        if gap > best_gap:
            best, best_gap = (x, y), gap
    return best[0], best[1], HEIGHT_M.get(t, 0.4)


def generate_home_room(place_type: str, seed: int | tuple[int, ...], place_id: str = "room",
                       split: str = "train", vocab: PlacesVocabulary | None = None) -> LabelledPlace:
    """One furnished room of ``place_type`` (a place type of the home vocabulary)."""
    vocab = vocab or load_home_vocabulary()
    vocab.check_place_type(place_type)
    spec = ROOMS[place_type]
    rng = np.random.default_rng(seed)
    w = float(rng.uniform(spec.size_m[0], spec.size_m[1]))
    d = float(rng.uniform(spec.size_m[2], spec.size_m[3]))
    chunks: list[tuple[float, list[Item]]] = []
    anchors: list[tuple[float, float]] = []
    gid = 0
    for g in spec.groups:
        if rng.random() >= g.p:
            continue
        for _ in range(_count(rng, g.lo, g.hi)):
            anchor = _anchor(rng, w, d, anchors)
            anchors.append(anchor)
            members = _layout_group(g.concept, _draw_members(g, rng), anchor, w, d, rng)
            chunks.append((anchor[0], [(t, xyz, gid, g.concept) for t, xyz in members]))
            gid += 1
    free: list[str] = []
    for t, p, lo, hi in spec.free:
        if rng.random() < p:
            free += [t] * _count(rng, lo, hi)
    free += [str(CLUTTER[int(i)]) for i in rng.integers(len(CLUTTER), size=int(rng.poisson(spec.clutter_mean)))]
    for t in free:
        xyz = _free_position(rng, t, w, d, anchors)
        chunks.append((xyz[0], [(t, xyz, None, None)]))
    chunks.sort(key=lambda c: c[0])
    generic = rng.random() < GENERIC_ROOM_SHARE
    objects: list[LabelledObject] = []
    for _, items in chunks:
        for t, (x, y, z), group, concept in items:
            t = GENERIC_NAMES.get(t, t) if generic else t
            objects.append(LabelledObject(id=len(objects), label=t, position=(round(x, 3), round(y, 3), round(z, 3)),
                                          group=group, concept=concept))
    polygon = ((0.0, 0.0), (round(w, 3), 0.0), (round(w, 3), round(d, 3)), (0.0, round(d, 3)))
    return LabelledPlace(place_id=place_id, place_type=place_type, split=split, objects=tuple(objects),
                         polygon_xy=polygon)


def generate_homes(seed: int = DEFAULT_HOME_SEED, counts: Mapping[str, int] = DEFAULT_HOME_COUNTS,
                   test_fraction: float = 0.25) -> list[LabelledPlace]:
    """The ``datasets/homes`` rooms: ``counts[type]`` rooms per type, every ``1/test_fraction``-th held out.

    Room k of type t is drawn from the seed ``(seed, index of t, k)``, so adding rooms keeps the others.
    """
    vocab = load_home_vocabulary()
    stride = max(1, round(1 / test_fraction)) if test_fraction > 0 else 0
    places = []
    for ti, t in enumerate(vocab.place_types):
        for k in range(counts.get(t, 0)):
            split = "test" if stride and k % stride == stride - 1 else "train"
            places.append(generate_home_room(t, (seed, ti, k), f"{t}_{k + 1:03d}", split, vocab))
    return places
