"""Group concepts: several objects of one type standing together (bottle-group ... book-group).

A group of n (``LayoutParams.group_size``) objects stands in a row, centres ``group_spacing_m`` apart (wide
objects such as posters ``group_min_gap_m`` apart edge to edge), on a spot drawn by
``catalog.GROUP_SPOT_WEIGHT``: a free stretch of counter, the top of the wall cabinets, a wall shelf or a
sideboard (made when needed), the floor along a wall, or the wall itself. Of several tried spots the first
at least ``group_clearance_m`` from every other group's objects is taken, else the farthest. Room is kept
for one object more than drawn, so the dataset can add one; the first two are always kept.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..vocabulary import load_places_vocabulary
from .catalog import GROUP_SPOT_WEIGHT
from .draft import MANDATORY, RoomDraft
from .furnish import find_spot, wall_box, wall_options
from .geometry import WALL_YAW, Box, Surface, footprint_half_extents, keep_out

__all__ = ["place_group_concept"]

TRIALS = 16
Pose = tuple[tuple[float, float], float, float]  # (xy, bottom z, yaw)


@dataclass
class _Trial:
    poses: list[Pose]
    commit: Callable[[], None]
    jitter_yaw: bool = True


def _row(n: int, spacing: float) -> list[float]:
    return [(j - (n - 1) / 2) * spacing for j in range(n)]


def _on_surfaces(draft: RoomDraft, surfaces: list[Surface], n: int, spacing: float, w: float, d: float,
                 h: float) -> _Trial | None:
    surfaces = [s for s in surfaces if s.headroom_m >= h]
    if not surfaces:
        return None
    for i in draft.rng.permutation(len(surfaces)):
        surf = surfaces[int(i)]
        got = surf.find_row(n, spacing, w, d, draft.rng)
        if got is None:
            continue
        lane, us, v = got
        poses = [(surf.to_world(u, v), surf.z_top, surf.yaw) for u in us]

        def commit(surf: Surface = surf, lane: int = lane, us: list[float] = us) -> None:
            surf.take_row(lane, us, w)

        return _Trial(poses, commit)
    return None


def _along_wall(draft: RoomDraft, n: int, spacing: float, w: float, d: float, z0: float, h: float,
                front: float) -> tuple[int, float, list[float], Callable[[int, float], list[Box]]] | None:
    offs = _row(n, spacing)
    span = (n - 1) * spacing + w

    def boxes(k: int, uc: float) -> list[Box]:
        out = [wall_box(draft, k, uc + o, w + 0.02, 0.0, 0.03 + d, z0, z0 + h) for o in offs]
        if front > 0:
            out.append(keep_out(wall_box(draft, k, uc, span, 0.03 + d, 0.03 + d + front, z0, z0 + min(h, 1.0))))
        return out

    spot = find_spot(draft, wall_options(draft, [0, 1, 2, 3], span / 2 + 0.03), boxes)
    if spot is None:
        return None
    return spot[0], spot[1], offs, boxes


def _floor_or_wall(draft: RoomDraft, kind: str, n: int, spacing: float, w: float, d: float, h: float
                   ) -> _Trial | None:
    P = draft.params
    if kind == "wall":
        zc = float(draft.rng.uniform(*P.wall_item_height_m))
        z0, front, dist = max(zc - h / 2, 0.9), 0.0, 0.005 + d / 2
    else:
        z0, front, dist = 0.0, 0.25, 0.03 + d / 2
    got = _along_wall(draft, n, spacing, w, d, z0, h, front)
    if got is None:
        return None
    k, uc, offs, boxes = got
    poses = [(draft.geo.wall_point(k, uc + o, dist), z0, WALL_YAW[k]) for o in offs]

    def commit() -> None:
        for b in boxes(k, uc):
            draft.geo.occupy(b)

    return _Trial(poses, commit, jitter_yaw=kind != "wall")


def _new_furniture(draft: RoomDraft, kind: str, spots: dict[str, list[Surface]], n: int, spacing: float, w: float,
                   d: float, h: float) -> _Trial | None:
    """A new wall shelf (1.25-1.65 m) or sideboard (0.9 m high) against a free wall, the row on it."""
    rng = draft.rng
    span = (n - 1) * spacing + w
    length = max(0.6 if kind == "shelf" else 0.8, span + 0.15)
    depth = max(0.25, d + 0.03) if kind == "shelf" else max(0.45, d + 0.03)
    z_top = float(rng.uniform(1.25, 1.65)) if kind == "shelf" else 0.9
    z0 = z_top - 0.03 if kind == "shelf" else 0.0

    def boxes(k: int, uc: float) -> list[Box]:
        out = [wall_box(draft, k, uc, length, 0.0, depth + 0.02, z0, z_top + h + 0.08)]
        if kind == "sideboard":
            out.append(keep_out(wall_box(draft, k, uc, length, depth + 0.02, depth + 0.52, 0.0, 0.9)))
        return out

    spot = find_spot(draft, wall_options(draft, [0, 1, 2, 3], length / 2 + 0.02), boxes)
    if spot is None:
        return None
    k, uc = spot
    shift = float(rng.uniform(-(length - span) / 2 + 0.02, (length - span) / 2 - 0.02)) if length - span > 0.04 else 0.0
    surf = Surface(draft.geo.wall_point(k, uc, depth / 2), WALL_YAW[k], length, depth, z_top,
                   n_lanes=1 if kind == "shelf" else 2, headroom_m=h + 0.05)
    lane = 0 if kind == "shelf" else len(surf.lanes) - 1 if d <= depth / 2 else 0
    if d > surf.lanes[lane][1] - surf.lanes[lane][0]:
        surf = Surface(surf.centre_xy, surf.yaw, length, depth, z_top, n_lanes=1, headroom_m=h + 0.05)
        lane = 0
    v = (surf.lanes[lane][0] + surf.lanes[lane][1]) / 2
    us = [shift + o for o in _row(n, spacing)]
    poses = [(surf.to_world(u, v), z_top, surf.yaw) for u in us]

    def commit() -> None:
        for b in boxes(k, uc):
            draft.geo.occupy(b)
        name = "wall_shelf" if kind == "shelf" else "sideboard"
        draft.add_fixture(name, surf.centre_xy, z0, (length, depth, z_top - z0), surf.yaw, occupy=False)
        surf.take_row(lane, us, w)
        spots[kind].append(surf)

    return _Trial(poses, commit)


def _trial(draft: RoomDraft, kind: str, spots: dict[str, list[Surface]], n: int, spacing: float,
           size: tuple[float, float, float]) -> _Trial | None:
    w, d, h = size
    if kind in ("floor", "wall"):
        return _floor_or_wall(draft, kind, n, spacing, w, d, h)
    if kind in ("shelf", "sideboard"):
        existing = _on_surfaces(draft, spots[kind], n, spacing, w, d, h) if draft.rng.random() < 0.5 else None
        return existing or _new_furniture(draft, kind, spots, n, spacing, w, d, h)
    return _on_surfaces(draft, spots.get(kind, []), n, spacing, w, d, h)


def place_group_concept(draft: RoomDraft, concept: str, spots: dict[str, list[Surface]]) -> bool:
    """Place one group of ``concept`` (a kitchen group concept); False if no spot takes it."""
    P, rng = draft.params, draft.rng
    label = load_places_vocabulary().core[concept][0]
    lo, hi = P.group_size
    n = int(rng.integers(lo, hi + 1))
    n_slots = min(hi, n + 1)
    sizes = [draft.jitter_size(label) for _ in range(n_slots)]
    yaws = [draft.yaw_jitter() for _ in range(n_slots)]
    ext = [footprint_half_extents(sz[0], sz[1], jy) for sz, jy in zip(sizes, yaws, strict=True)]
    box = (2 * max(e[0] for e in ext), 2 * max(e[1] for e in ext), max(sz[2] for sz in sizes))
    spacing = max(float(rng.uniform(*P.group_spacing_m)), box[0] + P.group_min_gap_m)
    kinds = list(GROUP_SPOT_WEIGHT[concept])
    weights = np.array([GROUP_SPOT_WEIGHT[concept][k] for k in kinds])
    others = draft.grouped_positions()
    best: tuple[float, _Trial] | None = None
    for count in sorted({n_slots, n, lo}, reverse=True):  # fewer objects when a crowded room has no room
        for _ in range(TRIALS):
            kind = kinds[int(rng.choice(len(kinds), p=weights / weights.sum()))]
            trial = _trial(draft, kind, spots, count, spacing, box)
            if trial is None:
                continue
            pts = np.array([p[0] for p in trial.poses])
            score = (float(np.min(np.linalg.norm(others[:, None, :] - pts[None], axis=2))) if len(others)
                     else math.inf)
            if best is None or score > best[0]:
                best = (score, trial)
            if score >= P.group_clearance_m:
                break
        if best is not None:
            n = min(n, count)
            break
    if best is None:
        return False
    trial = best[1]
    trial.commit()
    group = draft.new_group(concept)
    for j, (xy, z0, yaw) in enumerate(trial.poses):
        key = MANDATORY if j < 2 else (j + 0.5) / n
        draft.add(label, group, xy, z0, sizes[j], yaw + (yaws[j] if trial.jitter_yaw else 0.0), key)
    return True
