"""Tables with chairs: the meeting-space (conference table) and the dining-space (dining table).

A table stands free in the room (chairs on both long sides) or, when that does not fit, with a long side
against a wall (chairs on the other side). Each seat gets a chair and the seat's items (a place setting,
a notepad and a glass); the centre lane takes the shared items (a fruit bowl, a conference phone).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from .draft import MANDATORY, RoomDraft
from .furnish import wall_options
from .geometry import WALL_YAW, Box, Surface, box_at, keep_out

__all__ = ["SeatItems", "place_table"]

SEAT_PITCH_M = 0.6
SEAT_LANE_M = 0.3
SEAT_YAW_SCALE = 0.2  # place settings are laid out square to the table edge

# Called per seat with (draft, group, surface, side lane index, seat u, side sign); adds the seat's items.
SeatItems = Callable[[RoomDraft, int, Surface, int, float, int], None]


def _rot(yaw: float, u: float, v: float) -> tuple[float, float]:
    c, s = math.cos(yaw), math.sin(yaw)
    return c * u - s * v, s * u + c * v


def place_table(draft: RoomDraft, group: int, anchor: str, size: tuple[float, float, float], n_seats: int,
                seat_items: SeatItems, centre_items: list[str], near_xy: tuple[float, float] | None = None
                ) -> tuple[tuple[float, float], float, float] | None:
    """Place a table of ``size`` with up to ``n_seats`` chairs; returns (centre, yaw, length) or None."""
    P, rng, geo = draft.params, draft.rng, draft.geo
    L, D, H = size
    chair_w, chair_d, chair_h = draft.jitter_size("chair")
    half_chair = max(chair_w, chair_d) / 2
    pull = max(float(rng.uniform(*P.chair_pullout_m)), half_chair + 0.02)
    seat = pull + half_chair  # the strip the chairs stand in; chair_room_m of free floor behind it
    room = P.chair_room_m

    def boxes(cx: float, cy: float, yaw: float, sides: tuple[int, ...]) -> list[Box]:
        out = [box_at(cx, cy, 0.0, L, D, H + 0.45, yaw)]
        for s in sides:
            ox, oy = _rot(yaw, 0.0, s * (D / 2 + seat / 2))
            out.append(box_at(cx + ox, cy + oy, 0.0, L, seat, 1.0, yaw))
            rx, ry = _rot(yaw, 0.0, s * (D / 2 + seat + room / 2))
            out.append(keep_out(box_at(cx + rx, cy + ry, 0.0, L, room, 1.0, yaw)))
        return out

    # free-standing: chairs on both long sides
    cands: list[tuple[float, float, float, tuple[int, ...]]] = []
    for _ in range(96):
        yaw = float(rng.choice([0.0, math.pi / 2]))
        cands.append((float(rng.uniform(0, geo.width_m)), float(rng.uniform(0, geo.length_m)), yaw, (-1, 1)))
    if near_xy is not None:
        cands.sort(key=lambda c: math.dist(c[:2], near_xy))
    i = geo.first_free([boxes(*c) for c in cands], margin=0.1)
    chosen = cands[i] if i is not None else None
    if chosen is None:  # against a wall: the table's -v side at the wall, chairs on +v
        wall_cands = []
        for k, u in wall_options(draft, [0, 1, 2, 3], L / 2 + 0.05):
            cx, cy = geo.wall_point(k, u, 0.03 + D / 2)
            wall_cands.append((cx, cy, WALL_YAW[k], (1,)))
        i = geo.first_free([boxes(*c) for c in wall_cands], margin=0.05)
        chosen = wall_cands[i] if i is not None else None
    if chosen is None:
        return None
    cx, cy, yaw, sides = chosen
    for b in boxes(cx, cy, yaw, sides):
        geo.occupy(b)
    draft.add(anchor, group, (cx, cy), 0.0, (L, D, H), yaw, MANDATORY)

    # lanes: seat lanes on the seated sides, the rest is the centre lane
    edges = [-D / 2, D / 2]
    if -1 in sides:
        edges.insert(1, -D / 2 + SEAT_LANE_M)
    if 1 in sides:
        edges.insert(len(edges) - 1, D / 2 - SEAT_LANE_M)
    surface = Surface((cx, cy), yaw, L, D, H, lane_edges=edges)
    lane_of = {-1: 0, 1: len(surface.lanes) - 1}
    centre_lane = 1 if -1 in sides else 0
    per_side = [(s, n) for s, n in zip(sides, _split_seats(n_seats, len(sides), L), strict=True)]
    chairs = 0
    for s, n in per_side:
        for j in range(n):
            u = -L / 2 + L * (j + 0.5) / n
            ox, oy = _rot(yaw, u, s * (D / 2 + pull))
            chair_yaw = yaw if s < 0 else yaw + math.pi
            key = MANDATORY if chairs < 2 else draft.core_key()
            chairs += 1
            draft.add("chair", group, (cx + ox, cy + oy), 0.0, (chair_w, chair_d, chair_h), _wrap(chair_yaw), key)
            lane = surface.lanes[lane_of[s]][2]
            lane.take(u - SEAT_PITCH_M / 2 + 0.01, u + SEAT_PITCH_M / 2 - 0.01)
            seat_items(draft, group, surface, lane_of[s], u, s)
    concept = draft.group_concepts[group]
    for label in centre_items:
        size = draft.jitter_size(label)
        jy = draft.yaw_jitter()
        got = surface.place_item(size, jy, rng, lanes=[centre_lane])
        if got is not None:
            draft.add(label, group, surface.to_world(*got), H, size, _wrap(yaw + jy),
                      draft.optional_key(concept, label))
    return (cx, cy), yaw, L


def _split_seats(n: int, n_sides: int, L: float) -> list[int]:
    cap = max(1, int(L // SEAT_PITCH_M))
    if n_sides == 1:
        return [min(n, cap)]
    a = min((n + 1) // 2, cap)
    return [a, min(n - a, cap)]




def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def seat_item(draft: RoomDraft, group: int, surface: Surface, u: float, v: float, label: str,
              support: int | None = None, base: tuple[float, float, float] | None = None) -> int:
    """Add one seat item at surface-local (u, v) (room already reserved by the seat; small yaw jitter)."""
    w, d, h = draft.jitter_size(label, base)
    concept = draft.group_concepts[group]
    return draft.add(label, group, surface.to_world(u, v), surface.z_top, (w, d, h),
                     _wrap(surface.yaw + draft.yaw_jitter(SEAT_YAW_SCALE)), draft.optional_key(concept, label),
                     support)

