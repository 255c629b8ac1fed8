"""Furnishing helpers shared by offices and kitchens: doors, spots along walls, free-standing objects."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from ..errors import SemanticMapError
from .catalog import FREE_STANDING_WEIGHT, SIZE_M
from .draft import RoomDraft
from .geometry import WALL_YAW, Box, keep_out
from .records import Door

__all__ = [
    "DOOR_HEIGHT_M",
    "PlacementError",
    "add_free_standing",
    "find_spot",
    "place_doors",
    "place_wall_object",
    "wall_box",
]

DOOR_HEIGHT_M = 2.1
CEILING_M = 2.6
TRIES = 64
CHUNK = 8


class PlacementError(SemanticMapError):
    """A required piece did not fit (the room builder retries with a fresh draw)."""


def wall_box(draft: RoomDraft, k: int, u: float, w: float, dist0: float, dist1: float, z0: float, z1: float) -> Box:
    """The box spanning [u - w/2, u + w/2] along wall k, [dist0, dist1] into the room, [z0, z1] up."""
    x0, y0 = draft.geo.wall_point(k, u - w / 2, dist0)
    x1, y1 = draft.geo.wall_point(k, u + w / 2, dist1)
    return (min(x0, x1), min(y0, y1), z0, max(x0, x1), max(y0, y1), z1)


def find_spot(draft: RoomDraft, options: Sequence[tuple[int, float]], boxes: Callable[[int, float], list[Box]],
              margin: float = 0.0, near_xy: tuple[float, float] | None = None) -> tuple[int, float] | None:
    """First (wall, u) option whose boxes are all free; with ``near_xy`` the options nearest it go first."""
    opts = list(options)
    if near_xy is not None:
        geo = draft.geo
        opts.sort(key=lambda o: math.dist(geo.wall_point(o[0], o[1], 0.3), near_xy))
    for start in range(0, len(opts), CHUNK):  # the first free option in order, tested a chunk at a time
        chunk = opts[start:start + CHUNK]
        i = draft.geo.first_free([boxes(k, u) for k, u in chunk], margin)
        if i is not None:
            return chunk[i]
    return None


def wall_options(draft: RoomDraft, walls: Sequence[int], half_width: float, n: int = TRIES) -> list[tuple[int, float]]:
    """n random (wall, u) pairs with u at least ``half_width`` from the wall's ends."""
    ks = draft.rng.integers(len(walls), size=n)
    fs = draft.rng.random(n)
    out = []
    for i, f in zip(ks, fs, strict=True):
        k = int(walls[int(i)])
        L = draft.geo.wall_length(k)
        if L > 2 * half_width:
            out.append((k, half_width + float(f) * (L - 2 * half_width)))
    return out


def place_doors(draft: RoomDraft) -> None:
    """Doors on random walls, each with its opening and a swing/walk clearance kept free."""
    P = draft.params
    w = P.door_width_m
    for _ in range(draft.plan.n_doors):
        def boxes(k: int, u: float) -> list[Box]:
            return [keep_out(wall_box(draft, k, u, w + 0.2, 0.0, P.door_clearance_m, 0.0, DOOR_HEIGHT_M + 0.1))]

        spot = find_spot(draft, wall_options(draft, [0, 1, 2, 3], w / 2 + 0.25), boxes)
        if spot is None:
            if not draft.doors:
                raise PlacementError("no wall can take a door")
            continue
        k, u = spot
        draft.geo.occupy(boxes(k, u)[0])
        nx, ny = np.subtract(draft.geo.wall_point(k, u, 1.0), draft.geo.wall_point(k, u, 0.0))
        draft.doors.append(Door(draft.geo.wall_point(k, u, 0.0), k, w, math.atan2(float(ny), float(nx))))


def door_walls(draft: RoomDraft) -> set[int]:
    return {d.wall for d in draft.doors}


def place_wall_object(draft: RoomDraft, label: str, group: int | None, key: float, z_centre: tuple[float, float],
                      walls: Sequence[int] = (0, 1, 2, 3), near_xy: tuple[float, float] | None = None,
                      size: tuple[float, float, float] | None = None) -> int | None:
    """Hang ``label`` on a free stretch of wall at a centre height drawn from ``z_centre``; its index or None."""
    w, d, h = size if size is not None else draft.jitter_size(label)
    zc = float(draft.rng.uniform(*z_centre))
    zc = min(max(zc, h / 2 + 0.05), CEILING_M - h / 2 - 0.05)

    def boxes(k: int, u: float) -> list[Box]:
        return [wall_box(draft, k, u, w + 0.1, 0.0, d + 0.02, zc - h / 2 - 0.05, zc + h / 2 + 0.05)]

    spot = find_spot(draft, wall_options(draft, walls, w / 2 + 0.1), boxes, near_xy=near_xy)
    if spot is None:
        return None
    k, u = spot
    draft.geo.occupy(boxes(k, u)[0])
    xy = draft.geo.wall_point(k, u, 0.005 + d / 2)
    return draft.add(label, group, xy, zc - h / 2, (w, d, h), WALL_YAW[k], key)


def place_floor_object(draft: RoomDraft, label: str, group: int | None, key: float, *, front_clearance: float = 0.3,
                       near_xy: tuple[float, float] | None = None, corner: bool = False) -> int | None:
    """Stand ``label`` on the floor against a free stretch of wall; its index or None."""
    w, d, h = draft.jitter_size(label)
    gap = 0.03

    def boxes(k: int, u: float) -> list[Box]:
        return [wall_box(draft, k, u, w, 0.0, gap + d, 0.0, h),
                keep_out(wall_box(draft, k, u, w, gap + d, gap + d + front_clearance, 0.0, min(h, 1.0)))]

    opts = wall_options(draft, [0, 1, 2, 3], w / 2 + 0.02)
    if corner:
        opts = [(k, w / 2 + 0.05 if u < draft.geo.wall_length(k) / 2 else draft.geo.wall_length(k) - w / 2 - 0.05)
                for k, u in opts[:16]] + opts
    spot = find_spot(draft, opts, boxes, near_xy=near_xy)
    if spot is None:
        return None
    k, u = spot
    b = boxes(k, u)
    draft.geo.occupy(b[0])
    draft.geo.occupy(b[1])
    return draft.add(label, group, draft.geo.wall_point(k, u, gap + d / 2), 0.0, (w, d, h), WALL_YAW[k], key)


def _place_free(draft: RoomDraft, label: str, key: float) -> int | None:
    P = draft.params
    door = draft.doors[0].position_xy if draft.doors else None
    if label in ("clock", "wall_calendar", "poster"):
        return place_wall_object(draft, label, None, key, P.wall_item_height_m)
    if label == "radiator":
        return place_wall_object(draft, label, None, key, (0.38, 0.42))
    if label == "fire_extinguisher":
        return place_wall_object(draft, label, None, key, (0.85, 1.0), near_xy=door)
    if label == "coat_rack":
        return place_floor_object(draft, label, None, key, near_xy=door, front_clearance=0.3)
    if label == "pot_plant":
        return place_floor_object(draft, label, None, key, corner=True, front_clearance=0.1)
    if label == "printer":
        return place_floor_object(draft, label, None, key, front_clearance=0.7)
    return place_floor_object(draft, label, None, key, front_clearance=0.2)  # trash_can, bag


def add_free_standing(draft: RoomDraft, already_free: int = 0) -> None:
    """Free-standing objects: a pool of candidates, ``free_standing_fraction`` of the room expected to stand.

    The count is Poisson with mean f / (1 - f) times the grouped objects drawn so far (minus
    ``already_free``, e.g. the fridge); the pool is ordered by weighted sampling without replacement
    (``catalog.FREE_STANDING_WEIGHT``, a second copy of a type at half weight), placed in that order, and
    the first ``n`` get keys below 1.
    """
    P, rng = draft.params, draft.rng
    weights = FREE_STANDING_WEIGHT[draft.plan.place_type]
    pool: list[tuple[str, float]] = []
    for label, w in weights.items():
        pool.append((label, w))
        if label in ("radiator", "poster", "pot_plant", "trash_can", "bag"):
            pool.append((label, w / 2))
    grouped = sum(1 for c in draft.candidates if c.group is not None and c.key < 1.0)
    f = P.free_standing_fraction
    n = max(0, int(rng.poisson(f / (1 - f) * grouped)) - already_free)
    u = rng.random(len(pool))
    order = np.argsort(-(u ** (1.0 / np.array([w for _, w in pool]))), kind="stable")
    rank = 0
    for i in order:
        label = pool[int(i)][0]
        assert label in SIZE_M
        key = (rank + 0.5) / n if n > 0 else 1.0 + rank
        if _place_free(draft, label, key) is not None:
            rank += 1
