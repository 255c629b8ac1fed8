"""Offices: desks in rows and back-to-back islands (work-spaces), storage runs, a meeting table.

A work-space is a desk with its office chair, monitor, keyboard and mouse and a draw of the optional desk
items. Desks of one row touch or nearly touch (``desk_gap_m``), so neighbouring work-spaces sit 1.4-2 m
apart and back-to-back islands put four desks within two metres: a nearest-neighbour clusterer will fuse
some of them, as the paper reports. A storage-space is a run of cupboard / bookcase / filing cabinet
against a wall with binders, books and boxes on the bookcase shelves, a wall shelf and the cabinet tops.
"""

from __future__ import annotations

import math
from collections import Counter

from .catalog import COUNT_RANGE, SIZE_M
from .draft import MANDATORY, RoomDraft
from .furnish import (
    PlacementError,
    add_free_standing,
    find_spot,
    place_doors,
    place_wall_object,
    wall_box,
    wall_options,
)
from .geometry import WALL_YAW, Box, Surface, box_at, footprint_half_extents, keep_out
from .records import RoomKind
from .tables import place_table, seat_item

__all__ = ["furnish_office"]

DESK_HEADROOM_M = 0.5
BOOKCASE_LEVELS_M = (0.05, 0.42, 0.79, 1.16, 1.53)
BOOKCASE_LEVEL_ROOM_M = 0.35  # free height on each bookcase shelf
TOP_ROOM_M = 0.3  # kept free on top of cupboards and filing cabinets
DESK_ITEMS = ("monitor", "desktop_computer", "laptop", "desk_lamp", "desk_phone", "pen_holder", "stapler",
              "notebook", "paper_tray", "headphones", "document_folder", "mug", "book")


def _rot(yaw: float, u: float, v: float) -> tuple[float, float]:
    c, s = math.cos(yaw), math.sin(yaw)
    return c * u - s * v, s * u + c * v




# --- work-spaces -------------------------------------------------------------------------------------

def _desk_geometry(draft: RoomDraft) -> tuple[float, float, float, float]:
    """(desk width, desk depth, chair pull-out, depth of the strip the chair stands in)."""
    P, rng = draft.params, draft.rng
    w, d = float(rng.uniform(*P.desk_width_m)), float(rng.uniform(*P.desk_depth_m))
    half_chair = footprint_half_extents(*SIZE_M["office_chair"][:2], 0.15)[1] * (1 + P.size_jitter)
    pull = max(float(rng.uniform(*P.chair_pullout_m)), half_chair + 0.02)
    return w, d, pull, pull + half_chair


def _row_offsets(draft: RoomDraft, n: int, w: float) -> tuple[list[float], float]:
    gaps = [float(draft.rng.uniform(*draft.params.desk_gap_m)) for _ in range(n - 1)]
    centres, x = [], 0.0
    for i in range(n):
        centres.append(x + w / 2)
        x += w + (gaps[i] if i < n - 1 else 0.0)
    return [c - x / 2 for c in centres], x


def _try_row(draft: RoomDraft, n: int) -> list[tuple[tuple[float, float], float, float, float, float]]:
    """A row of n desks against a wall; returns [(centre, yaw, w, d, pull)] or [] when it does not fit."""
    w, d, pull, seat = _desk_geometry(draft)
    room = draft.params.chair_room_m
    offsets, total = _row_offsets(draft, n, w)
    H = draft.params.desk_height_m
    door_walls = {dr.wall for dr in draft.doors}
    walls = [k for k in range(4) if k not in door_walls] or [0, 1, 2, 3]

    def boxes(k: int, uc: float) -> list[Box]:
        out = []
        for o in offsets:
            out.append(wall_box(draft, k, uc + o, w, 0.02, 0.02 + d, 0.0, H + DESK_HEADROOM_M))
            out.append(wall_box(draft, k, uc + o, w, 0.02 + d, 0.02 + d + seat, 0.0, 1.1))
            out.append(keep_out(wall_box(draft, k, uc + o, w, 0.02 + d + seat, 0.02 + d + seat + room,
                                         0.0, 1.1)))
        return out

    opts = wall_options(draft, walls, total / 2 + 0.02) + wall_options(draft, [0, 1, 2, 3], total / 2 + 0.02)
    spot = find_spot(draft, opts, boxes)
    if spot is None:
        return []
    k, uc = spot
    for b in boxes(k, uc):
        draft.geo.occupy(b)
    return [(draft.geo.wall_point(k, uc + o, 0.02 + d / 2), WALL_YAW[k], w, d, pull) for o in offsets]


def _try_island(draft: RoomDraft, per_row: int) -> list[tuple[tuple[float, float], float, float, float, float]]:
    """A back-to-back island of 2 x per_row desks standing free in the room."""
    P, rng, geo = draft.params, draft.rng, draft.geo
    w, d, pull, seat = _desk_geometry(draft)
    room = P.chair_room_m
    offsets, _ = _row_offsets(draft, per_row, w)
    back = float(rng.uniform(*P.island_back_gap_m))
    H = P.desk_height_m
    long_yaw = math.pi / 2 if geo.length_m >= geo.width_m else 0.0
    desks_local = [(o, s * (back / 2 + d / 2), s) for s in (-1, 1) for o in offsets]

    def boxes(cx: float, cy: float, yaw: float) -> list[Box]:
        out = []
        for u, v, s in desks_local:
            dx, dy = _rot(yaw, u, v)
            out.append(box_at(cx + dx, cy + dy, 0.0, w, d, H + DESK_HEADROOM_M, yaw))
            zx, zy = _rot(yaw, u, s * (back / 2 + d + seat / 2))
            out.append(box_at(cx + zx, cy + zy, 0.0, w, seat, 1.1, yaw))
            rx, ry = _rot(yaw, u, s * (back / 2 + d + seat + room / 2))
            out.append(keep_out(box_at(cx + rx, cy + ry, 0.0, w, room, 1.1, yaw)))
        return out

    cands = []
    for _ in range(96):
        yaw = long_yaw if rng.random() < 0.8 else long_yaw - math.pi / 2
        cands.append((float(rng.uniform(0, geo.width_m)), float(rng.uniform(0, geo.length_m)), yaw))
    i = geo.first_free([boxes(*c) for c in cands], margin=0.2)
    if i is None:
        return []
    cx, cy, yaw = cands[i]
    for b in boxes(cx, cy, yaw):
        geo.occupy(b)
    out = []
    for u, v, s in desks_local:
        dx, dy = _rot(yaw, u, v)
        out.append(((cx + dx, cy + dy), yaw if s > 0 else yaw + math.pi, w, d, pull))
    return out


def _furnish_desk(draft: RoomDraft, group: int, xy: tuple[float, float], yaw: float, w: float, d: float,
                  pull: float) -> None:
    """The desk, its chair and what stands on it (front of the desk, where the chair is, is local +y)."""
    rng, P = draft.rng, draft.params
    H = P.desk_height_m
    yaw = (yaw + math.pi) % (2 * math.pi) - math.pi
    draft.add("desk", group, xy, 0.0, (w, d, H), yaw, MANDATORY)
    top = Surface(xy, yaw, w, d, H, n_lanes=2)  # lane 0 back, lane 1 front

    def put(label: str, u: float | None, lane: int | None, key: float, support: int | None = None,
            base: tuple[float, float, float] | None = None, turn: float = 0.0) -> int | None:
        size = draft.jitter_size(label, base)
        jy = draft.yaw_jitter(0.5)
        eu, ev = footprint_half_extents(size[0], size[1], turn + jy)
        if u is None:
            got = top.place(2 * eu, 2 * ev, rng, lanes=None if lane is None else [lane])
            if got is None:
                return None
            uu, vv = got
        else:
            v = top.place_at(u, 2 * eu, 2 * ev, lane if lane is not None else 0, gap=0.01)
            if v is None:
                return None
            uu, vv = u, v
        return draft.add(label, group, top.to_world(uu, vv), H, size, yaw + turn + jy, key, support)

    uc = float(rng.uniform(-0.12, 0.12)) * w
    put("monitor", uc, 0, draft.core_key())
    kb = put("keyboard", uc, 1, draft.core_key())
    pad_w = SIZE_M["mousepad"][0] * (1 + P.size_jitter)
    u_mouse = uc + SIZE_M["keyboard"][0] * (1 + P.size_jitter) / 2 + 0.04 + pad_w / 2
    if kb is not None:
        pad = put("mousepad", u_mouse, 1, draft.optional_key("work-space", "mousepad"))
        if pad is not None:
            draft.add("mouse", group, draft.candidates[pad].xy, H, draft.jitter_size("mouse"),
                      yaw + draft.yaw_jitter(), draft.core_key(), support=pad)
    keys = {label: draft.optional_key("work-space", label) for label in DESK_ITEMS}
    for label in sorted(DESK_ITEMS, key=lambda lab: keys[lab]):  # the likeliest first: they get the room
        key = keys[label]
        if label == "desktop_computer":  # a tower standing sideways at the back
            put(label, None, 0, key, turn=math.pi / 2)
        elif label == "monitor":  # a second screen beside the first
            put(label, None, 0, key)
        elif label in ("book", "mug", "document_folder"):  # books and folders lie in a stack
            lo, hi = COUNT_RANGE["work-space"][label]
            base = (0.17, 0.24, 0.03) if label == "book" else None
            below = put(label, None, None, key, base=base)
            for j in range(1, int(rng.integers(lo, hi + 1))):
                if below is None:
                    break
                if label == "mug":
                    below = put(label, None, None, key + 0.01 * j)
                    continue
                c = draft.candidates[below]
                h = draft.jitter_size(label, base)[2]
                below = draft.add(label, group, c.xy, H, (c.size[0], c.size[1], h), c.yaw, key + 0.01 * j,
                                  support=below)
        else:
            put(label, None, None, key)
    cu = float(rng.uniform(-0.15, 0.15)) * w
    dx, dy = _rot(yaw, cu, d / 2 + pull)
    draft.add("office_chair", group, (xy[0] + dx, xy[1] + dy), 0.0, draft.jitter_size("office_chair"),
              yaw + math.pi + draft.yaw_jitter(0.75), draft.core_key())


def _place_work_spaces(draft: RoomDraft, n: int) -> int:
    P, rng = draft.params, draft.rng
    placed, failures = 0, 0
    while placed < n and failures < 6:
        left = n - placed
        desks: list[tuple[tuple[float, float], float, float, float, float]] = []
        if draft.plan.kind is RoomKind.OPEN_PLAN and left >= 2 and rng.random() < P.island_probability:
            per_row = min(left // 2, int(rng.integers(1, 4)))
            desks = _try_island(draft, per_row)
        if not desks:
            k = min(left, int(rng.integers(1, 4)))
            while k > 0 and not desks:
                desks = _try_row(draft, k)
                k -= 1
        if not desks:
            failures += 1
            continue
        for xy, yaw, w, d, pull in desks:
            _furnish_desk(draft, draft.new_group("work-space"), xy, yaw, w, d, pull)
        placed += len(desks)
    return placed


# --- storage-spaces -----------------------------------------------------------------------------------

def _place_storage(draft: RoomDraft) -> bool:
    rng = draft.rng
    r = rng.random()
    pieces = ["cupboard", "bookcase"] if r < 0.5 else (["bookcase"] if r < 0.8 else ["cupboard"])
    pieces = [pieces[int(i)] for i in rng.permutation(len(pieces))]
    pieces.insert(int(rng.integers(0, len(pieces) + 1)), "filing_cabinet")
    sizes = [draft.jitter_size(p) for p in pieces]
    gaps = [float(rng.uniform(0.0, 0.05)) for _ in pieces]
    total = sum(s[0] for s in sizes) + sum(gaps[:-1])
    depth = max(s[1] for s in sizes)
    offsets, x = [], -total / 2
    for s, g in zip(sizes, gaps, strict=True):
        offsets.append(x + s[0] / 2)
        x += s[0] + g

    def boxes(k: int, uc: float) -> list[Box]:
        out = [wall_box(draft, k, uc + o, s[0], 0.02, 0.02 + s[1], 0.0, s[2] + TOP_ROOM_M)
               for o, s in zip(offsets, sizes, strict=True)]
        out.append(keep_out(wall_box(draft, k, uc, total, 0.02 + depth, 0.62 + depth, 0.0, 1.0)))
        return out

    spot = find_spot(draft, wall_options(draft, [0, 1, 2, 3], total / 2 + 0.02), boxes)
    if spot is None:
        return False
    k, uc = spot
    for b in boxes(k, uc):
        draft.geo.occupy(b)
    group = draft.new_group("storage-space")
    yaw = WALL_YAW[k]
    surfaces: list[tuple[Surface, bool]] = []  # (surface, takes small items too)
    anchor_done = False
    for piece, o, size in zip(pieces, offsets, sizes, strict=True):
        xy = draft.geo.wall_point(k, uc + o, 0.02 + size[1] / 2)
        if piece == "filing_cabinet":
            key = draft.optional_key("storage-space", piece)
        else:
            key = draft.core_key() if anchor_done else MANDATORY
            anchor_done = True
        draft.add(piece, group, xy, 0.0, size, yaw, key)
        if piece == "bookcase":
            for z in BOOKCASE_LEVELS_M:
                surfaces.append((Surface(xy, yaw, size[0] - 0.04, size[1] - 0.03, z,
                                         headroom_m=BOOKCASE_LEVEL_ROOM_M), True))
        else:
            surfaces.append((Surface(xy, yaw, size[0], size[1], size[2], headroom_m=TOP_ROOM_M),
                             piece == "filing_cabinet"))
    shelf_key = draft.optional_key("storage-space", "shelf")
    centre = draft.geo.wall_point(k, uc, 0.3)
    s_idx = place_wall_object(draft, "shelf", group, shelf_key, (1.35, 1.7), near_xy=centre,
                              size=(*draft.jitter_size("shelf")[:2], 0.4))
    if s_idx is not None:  # the reserved box includes 0.37 m of room above the board
        c = draft.candidates[s_idx]
        board = (c.size[0], c.size[1], 0.03)
        draft.candidates[s_idx].size = board
        surfaces.append((Surface(c.xy, c.yaw, board[0], board[1], c.z_base + 0.03, headroom_m=0.37), True))
    _fill_storage(draft, group, surfaces)
    return True


def _fill_storage(draft: RoomDraft, group: int, surfaces: list[tuple[Surface, bool]]) -> None:
    """Binders and books stand in rows on the shelves, boxes and folders lie in stacks; likeliest first."""
    rng = draft.rng
    items = [("binder", None), ("binder", None), ("book", None), ("book", None), ("storage_box", None),
             ("box", None), ("document_folder", (0.32, 0.24, 0.035))]
    keys = [draft.optional_key("storage-space", label) for label, _ in items]
    for i in sorted(range(len(items)), key=lambda i: keys[i]):
        label, base = items[i]
        lo, hi = COUNT_RANGE["storage-space"][label]
        n = int(rng.integers(lo, hi + 1))
        key0 = keys[i]
        sizes = [draft.jitter_size(label, base) for _ in range(n)]
        choices = [s for s, small in surfaces if small or label in ("storage_box", "box")]
        if not choices:
            continue
        surf = choices[int(rng.integers(len(choices)))]
        if label in ("binder", "book"):  # standing side by side, spines out
            if max(sz[2] for sz in sizes) > surf.headroom_m:
                continue
            w, d = max(sz[0] for sz in sizes), max(sz[1] for sz in sizes)
            got = surf.place_row(n, w + 0.004, w, d, rng)
            if got is None:
                continue
            us, v = got
            for j, u in enumerate(us):
                draft.add(label, group, surf.to_world(u, v), surf.z_top, sizes[j], surf.yaw, key0 + 0.01 * j)
        else:  # a stack of equal footprints
            jy = draft.yaw_jitter(0.2)
            if sizes[0][2] > surf.headroom_m:
                continue
            got1 = surf.place_item(sizes[0], jy, rng)
            if got1 is None:
                continue
            below, height = None, 0.0
            for j in range(n):
                size = (sizes[0][0], sizes[0][1], sizes[j][2])
                height += size[2]
                if height > surf.headroom_m:
                    break
                below = draft.add(label, group, surf.to_world(*got1), surf.z_top, size, surf.yaw + jy,
                                  key0 + 0.01 * j, support=below)


# --- meeting-space ------------------------------------------------------------------------------------

def _meeting_seat(draft: RoomDraft, group: int, surface: Surface, lane: int, u: float, s: int) -> None:
    v = s * (surface.depth / 2 - 0.15)
    seat_item(draft, group, surface, u, v, "notepad")
    seat_item(draft, group, surface, u + 0.18, v - s * 0.08, "drinking_glass")
    seat_item(draft, group, surface, u - 0.2, v - s * 0.08, "bottle")


def _place_meeting(draft: RoomDraft) -> bool:
    P, rng = draft.params, draft.rng
    lo, hi = P.meeting_chairs
    small = draft.plan.kind is RoomKind.SINGLE_OFFICE
    if small:
        hi = min(hi, 4)
    n = int(rng.integers(lo, max(lo, hi) + 1))
    per_side = math.ceil(n / 2)
    L = max(0.9 if small else 1.2, 0.62 * per_side + 0.25)
    D = float(rng.uniform(0.8, 0.9)) if small else float(rng.uniform(1.0, 1.1))
    group = draft.new_group("meeting-space")
    got = place_table(draft, group, "conference_table", (L, D, 0.74), n, _meeting_seat,
                      ["conference_phone", "projector", "water_jug"])
    if got is None:
        draft.group_concepts.pop()
        return False
    (cx, cy), yaw, length = got
    lo_z, hi_z = P.wall_item_height_m
    place_wall_object(draft, "whiteboard", group, draft.optional_key("meeting-space", "whiteboard"),
                      (max(lo_z, 1.35), max(hi_z, 1.45)), near_xy=(cx, cy))
    ex, ey = _rot(yaw, length / 2 + 1.5, 0.0)
    place_wall_object(draft, "projection_screen", group, draft.optional_key("meeting-space", "projection_screen"),
                      (1.5, 1.7), near_xy=(cx + ex, cy + ey))
    return True


def furnish_office(draft: RoomDraft) -> None:
    """Furnish an office according to ``draft.plan``; raises PlacementError if a required group does not fit."""
    counts = Counter(draft.plan.concepts)
    place_doors(draft)
    order = (["work-space", "storage-space", "meeting-space"] if draft.plan.kind is RoomKind.SINGLE_OFFICE
             else ["meeting-space", "work-space", "storage-space"])
    for concept in order:
        n = counts.get(concept, 0)
        if n == 0:
            continue
        if concept == "work-space":
            done = _place_work_spaces(draft, n)
        else:
            place = _place_storage if concept == "storage-space" else _place_meeting
            done = 0
            for _ in range(n):
                done += int(place(draft))
        if done == 0:
            raise PlacementError(f"no {concept} fits the {draft.plan.width_m:.1f} x {draft.plan.length_m:.1f} m room")
    add_free_standing(draft)
