"""Kitchens: counter runs (cooking-spaces), bins (garbage-space), a dining table, groups of one object type.

A counter run stands against a wall: base cabinets and a counter top (0.9 m) with the sink basin and the
hob set in, the oven under the hob, the dishwasher beside the sink, wall cabinets above (1.45-2.15 m)
except over the hob (range hood) and the spice rack, and the fridge at one end. The base and wall
cabinets are ``cupboard`` objects, one per module of about ``CABINET_MODULE_M``: the run's storage-space,
the kitchen's storage (``cupboard`` is a storage-space type in the vocabulary, and where a concept occurs
is the dataset's choice). They are all kept (mandatory), as a kitchen's cabinets are always there. A run longer than
``split_cooking_length_m`` (or the two runs of a galley kitchen) forms two cooking-spaces, the sink side
and the hob side. The bins stand in a row along a wall near the sink.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

from .draft import MANDATORY, RoomDraft
from .furnish import CEILING_M, PlacementError, add_free_standing, find_spot, place_doors, wall_box, wall_options
from .geometry import WALL_YAW, Box, IntervalSet, Surface, box_at, keep_out
from .groups import place_group_concept
from .records import RoomKind
from .tables import place_table, seat_item

__all__ = ["furnish_kitchen"]

COUNTER_TOP_M = 0.04
HEADROOM_M = 0.55  # free height above the counter (up to the wall cabinets)
FRONT_LANE_M = 0.15  # the counter's front lane; the back lane (0.45 m) takes the appliances
WALKWAY_M = 0.8
DINING_END_M = 2.0
CABINET_MODULE_M = 0.6  # a cabinet's width; a free stretch of the run is cut into modules of about this
MIN_CABINET_M = 0.3  # narrower stretches under the counter stay filler panels (fixtures)
COUNTER_ITEMS = ("microwave", "kettle", "toaster", "coffee_maker", "chopping_board", "knife_block")


@dataclass
class _Run:
    wall: int
    centre_u: float  # wall u of the counter's centre
    length: float
    surface: Surface
    cores: list[tuple[int, float]]  # (group, local u of its sink or hob)




def _run_walls(draft: RoomDraft, galley: bool) -> list[int]:
    geo = draft.geo
    door_walls = {d.wall for d in draft.doors}
    walls = [int(k) for k in draft.rng.permutation(4)]
    if galley:  # the runs stand on the long walls
        walls = [k for k in walls if geo.wall_length(k) >= geo.wall_length(k + 1)] or walls
    return sorted(walls, key=lambda k: k in door_walls)  # random order, walls without a door first


def _find_run(draft: RoomDraft, k: int, with_fridge: bool, min_len: float, check_walkway: bool,
              max_len: float = 1e9, near_xy: tuple[float, float] | None = None
              ) -> tuple[float, float, float, bool] | None:
    """(centre u of fridge + counter, counter length, fridge width, fridge on the low-u end) or None."""
    P, rng, geo = draft.params, draft.rng, draft.geo
    fw = 0.62 if with_fridge else 0.0
    L = geo.wall_length(k)
    length = min(float(rng.uniform(*P.counter_length_m)), L - fw - 0.1, max_len)
    fridge_low = bool(rng.random() < 0.5)
    while length >= min_len - 1e-9:
        total = length + fw
        depth = max(P.counter_depth_m, 0.67 if with_fridge else 0.0)

        def boxes(kk: int, u: float, total: float = total, depth: float = depth) -> list[Box]:
            out = [wall_box(draft, kk, u, total, 0.0, depth, 0.0, P.wall_cabinet_height_m[1] + 0.05)]
            if check_walkway:
                out.append(keep_out(wall_box(draft, kk, u, total, depth, depth + WALKWAY_M, 0.0, 1.0)))
            return out

        spot = find_spot(draft, wall_options(draft, [k], total / 2 + 0.02), boxes, near_xy=near_xy)
        if spot is not None:
            return spot[1], length, fw, fridge_low
        length -= 0.3
    return None


def _build_run(draft: RoomDraft, k: int, uc: float, length: float, fw: float, fridge_low: bool,
               parts: str, tops: list[Surface]) -> _Run:
    """Fixtures, appliances and counter items of one run; ``parts`` is 'both', 'sink' or 'stove'."""
    P, rng, geo = draft.params, draft.rng, draft.geo
    depth, H = P.counter_depth_m, P.counter_height_m
    total = length + fw
    yaw = WALL_YAW[k]
    cu = uc - total / 2 + (fw + length / 2 if fridge_low else length / 2)  # wall u of the counter centre
    geo.occupy(wall_box(draft, k, cu, length, 0.0, depth, 0.0, H + HEADROOM_M))
    geo.occupy(keep_out(wall_box(draft, k, uc, total, depth, depth + WALKWAY_M, 0.0, 1.0)))
    if fw > 0:
        fu = uc - total / 2 + fw / 2 if fridge_low else uc + total / 2 - fw / 2
        fr = draft.jitter_size("fridge")
        size = (min(fr[0], fw - 0.02), min(fr[1], 0.64), fr[2])  # fits its slot at the run's end
        geo.occupy(wall_box(draft, k, fu, fw, 0.0, 0.67, 0.0, size[2]))
        draft.add("fridge", None, geo.wall_point(k, fu, 0.02 + size[1] / 2), 0.0, size, yaw,
                  draft.key_for(P.fridge_probability))
    surface = Surface(geo.wall_point(k, cu, depth / 2), yaw, length, depth, H,
                      lane_edges=[-depth / 2, depth / 2 - FRONT_LANE_M, depth / 2], headroom_m=HEADROOM_M)

    # sink and hob positions (counter-local u)
    sink_w = draft.jitter_size("sink")[0]
    hob = draft.jitter_size("stove")
    half = length / 2
    u_sink = u_hob = None
    if parts == "both":
        m1, m2 = float(rng.uniform(0.05, 0.6)), float(rng.uniform(0.05, 0.6))
        sink_left = bool(rng.random() < 0.5)
        wl, wr = (sink_w, hob[0]) if sink_left else (hob[0], sink_w)
        a, b = -half + wl / 2 + m1, half - wr / 2 - m2
        if b - a < (wl + wr) / 2 + 0.5:
            a, b = -half + wl / 2 + 0.05, half - wr / 2 - 0.05
        u_sink, u_hob = (a, b) if sink_left else (b, a)
    elif parts == "sink":
        u_sink = float(rng.uniform(-half + sink_w / 2 + 0.05, half - sink_w / 2 - 0.05))
    else:
        u_hob = float(rng.uniform(-half + hob[0] / 2 + 0.05, half - hob[0] / 2 - 0.05))

    cores: list[tuple[int, float]] = []
    split = parts == "both" and length > P.split_cooking_length_m
    shared = draft.new_group("cooking-space") if not split else None
    below = IntervalSet(-half, half)  # what stands under the counter: (oven, dishwasher, sink cabinet)
    fillers: list[tuple[float, float, int | None, float]] = []  # (u0, u1, unless-candidate, height)
    if u_sink is not None:
        g = shared if shared is not None else draft.new_group("cooking-space")
        key = MANDATORY if not cores else draft.core_key()
        size = (sink_w, draft.jitter_size("sink")[1], 0.2)
        surface.block(u_sink - sink_w / 2, u_sink + sink_w / 2)
        draft.add("sink", g, surface.to_world(u_sink, 0.0), H - size[2], size, yaw, key)
        cores.append((g, u_sink))
        below.take(u_sink - sink_w / 2, u_sink + sink_w / 2)
        fillers.append((u_sink - sink_w / 2, u_sink + sink_w / 2, None, H - 0.22))
    if u_hob is not None:
        g = shared if shared is not None else draft.new_group("cooking-space")
        key = MANDATORY if not cores or g != cores[0][0] else draft.core_key()
        surface.block(u_hob - hob[0] / 2, u_hob + hob[0] / 2)
        stove = draft.add("stove", g, surface.to_world(u_hob, 0.0), H, hob, yaw, key)
        cores.append((g, u_hob))
        oven = draft.jitter_size("oven", (0.6, 0.55, 0.6))
        ow = min(oven[0], hob[0])
        o_idx = draft.add("oven", g, geo.wall_point(k, cu + u_hob, 0.03 + oven[1] / 2), 0.1, (ow, oven[1], oven[2]),
                          yaw, draft.optional_key("cooking-space", "oven"))
        below.take(u_hob - ow / 2, u_hob + ow / 2)
        fillers.append((u_hob - ow / 2, u_hob + ow / 2, o_idx, H - COUNTER_TOP_M))
        for label, du, dv in (("saucepan", -0.14, -0.1), ("frying_pan", 0.14, 0.08)):
            size = draft.jitter_size(label)
            draft.add(label, g, surface.to_world(u_hob + du * hob[0] / 0.6, dv), H, size, yaw,
                      draft.optional_key("cooking-space", label), support=stove)
        hood = draft.jitter_size("range_hood")
        hb = wall_box(draft, k, cu + u_hob, hood[0], 0.0, hood[1], 1.5, 1.5 + hood[2])
        if geo.is_free(hb):
            geo.occupy(hb)
            draft.add("range_hood", g, geo.wall_point(k, cu + u_hob, hood[1] / 2), 1.5, hood, yaw,
                      draft.optional_key("cooking-space", "range_hood"))

    def nearest_group(u: float) -> int:
        return min(cores, key=lambda c: abs(c[1] - u))[0]

    if u_sink is not None:  # dishwasher beside the sink, dish rack on the counter beside it
        dw = draft.jitter_size("dishwasher")
        for side in [int(s) for s in rng.permutation([-1, 1])]:
            ud = u_sink + side * (sink_w / 2 + 0.3)
            if below.free(ud - 0.3, ud + 0.3):
                below.take(ud - 0.3, ud + 0.3)
                dw = (min(dw[0], 0.6), min(dw[1], depth - 0.03), min(dw[2], H - COUNTER_TOP_M - 0.01))
                d_idx = draft.add("dishwasher", None, geo.wall_point(k, cu + ud, 0.02 + dw[1] / 2), 0.0, dw, yaw,
                                  draft.key_for(P.dishwasher_probability))
                fillers.append((ud - 0.3, ud + 0.3, d_idx, H - COUNTER_TOP_M))
                break
        rack = draft.jitter_size("dish_rack")
        for side in [int(s) for s in rng.permutation([-1, 1])]:
            ur = u_sink + side * (sink_w / 2 + rack[0] / 2 + 0.03)
            if surface.place_at(ur, rack[0], rack[1], 0, gap=0.01) is not None:
                draft.add("dish_rack", nearest_group(ur), surface.to_world(ur, -depth / 2 + 0.03 + rack[1] / 2), H,
                          rack, yaw, draft.optional_key("cooking-space", "dish_rack"))
                break
    keys = {label: draft.optional_key("cooking-space", label) for label in COUNTER_ITEMS}
    for label in sorted(COUNTER_ITEMS, key=lambda lab: keys[lab]):  # the likeliest first
        size = draft.jitter_size(label)
        jy = draft.yaw_jitter(0.5)
        got = surface.place_item(size, jy, rng, lanes=[0])
        if got is not None:
            draft.add(label, nearest_group(got[0]), surface.to_world(*got), H, size, yaw + jy, keys[label])

    # wall: spice rack, then wall cabinets over the free rest of the counter
    rack = draft.jitter_size("spice_rack")
    z0 = P.wall_cabinet_height_m[0] + 0.01
    for _ in range(24):
        u = float(rng.uniform(-half + rack[0] / 2, half - rack[0] / 2))
        rack_box = wall_box(draft, k, cu + u, rack[0], 0.0, rack[1], z0, z0 + rack[2])
        if geo.is_free(rack_box):
            geo.occupy(rack_box)
            draft.add("spice_rack", nearest_group(u), geo.wall_point(k, cu + u, rack[1] / 2), z0, rack, yaw,
                      draft.optional_key("cooking-space", "spice_rack"))
            break
    _fixtures(draft, k, cu, length, below, fillers, tops)
    return _Run(k, cu, length, surface, cores)


def _fixtures(draft: RoomDraft, k: int, cu: float, length: float, below: IntervalSet,
              fillers: list[tuple[float, float, int | None, float]], tops: list[Surface]) -> None:
    """Counter top, base and wall cabinets (cupboards; filler panels in appliance slots left empty) with
    the wall cabinets' tops."""
    P, geo = draft.params, draft.geo
    depth, H = P.counter_depth_m, P.counter_height_m
    yaw = WALL_YAW[k]
    sink = [f for f in fillers if f[2] is None]
    counter_free = IntervalSet(-length / 2, length / 2)
    for u0, u1, _, _ in sink:
        counter_free.take(u0, u1)
    for a, b in counter_free.gaps():
        draft.add_fixture("counter_top", geo.wall_point(k, cu + (a + b) / 2, depth / 2), H - COUNTER_TOP_M,
                          (b - a, depth, COUNTER_TOP_M), yaw, occupy=False)
    storage: list[int] = []  # the run's storage-space (created with its first cupboard)

    def cupboards(a: float, b: float, dist: float, z0: float, size_vh: tuple[float, float]) -> None:
        n = max(1, round((b - a) / CABINET_MODULE_M))
        w = (b - a) / n
        for i in range(n):
            u = a + (i + 0.5) * w
            if not storage:
                storage.append(draft.new_group("storage-space"))
            draft.add("cupboard", storage[0], geo.wall_point(k, cu + u, dist), z0, (w - 0.01, *size_vh), yaw,
                      MANDATORY)

    for a, b in below.gaps():
        if b - a >= MIN_CABINET_M:
            cupboards(a, b, (depth - 0.02) / 2, 0.0, (depth - 0.02, H - COUNTER_TOP_M))
        elif b - a > 0.05:
            draft.add_fixture("base_cabinet", geo.wall_point(k, cu + (a + b) / 2, (depth - 0.02) / 2), 0.0,
                              (b - a, depth - 0.02, H - COUNTER_TOP_M), yaw, occupy=False)
    for u0, u1, unless, h in fillers:
        draft.add_fixture("base_cabinet", geo.wall_point(k, cu + (u0 + u1) / 2, (depth - 0.02) / 2), 0.0,
                          (u1 - u0, depth - 0.02, h), yaw, occupy=False, unless=unless)
    z0, z1 = P.wall_cabinet_height_m
    wall_free = IntervalSet(-length / 2, length / 2)
    step = 0.05
    u = -length / 2
    while u < length / 2 - 1e-9:
        if not geo.is_free(wall_box(draft, k, cu + u + step / 2, step, 0.0, 0.35, z0, z1)):
            wall_free.take(u, u + step)
        u += step
    for a, b in wall_free.gaps():
        if b - a >= 0.4:
            xy = geo.wall_point(k, cu + (a + b) / 2, 0.35 / 2)
            geo.occupy(box_at(xy[0], xy[1], z0, b - a, 0.35, z1 - z0, yaw))
            cupboards(a, b, 0.35 / 2, z0, (0.35, z1 - z0))
            tops.append(Surface(xy, yaw, b - a, 0.35, z1, headroom_m=CEILING_M - z1 - 0.05))


def _place_counters(draft: RoomDraft, tops: list[Surface]) -> list[_Run]:
    galley = draft.plan.kind is RoomKind.GALLEY_KITCHEN
    geo = draft.geo
    for k in _run_walls(draft, galley):
        # a galley leaves DINING_END_M of its long walls free for the table
        cap = geo.wall_length(k) - 0.62 - DINING_END_M if galley else 1e9
        got = _find_run(draft, k, True, 1.2 if galley else 2.0, True, max_len=cap)
        if got is None:
            continue
        if galley:
            k2 = (k + 2) % 4
            across = geo.wall_point(k2, geo.wall_length(k2) - got[0], 0.0)  # opposite the first run
            got2 = _find_run(draft, k2, False, 1.2, False, max_len=got[1] + got[2], near_xy=across)
            if got2 is not None:
                runs = [_build_run(draft, k, *got, parts="sink", tops=tops)]
                runs.append(_build_run(draft, k2, *got2, parts="stove", tops=tops))
                return runs
        return [_build_run(draft, k, *got, parts="both", tops=tops)]
    raise PlacementError("no wall takes a counter run")


def _place_garbage(draft: RoomDraft, near_xy: tuple[float, float]) -> bool:
    rng = draft.rng
    others = ["recycling_bin", "compost_bin", "broom"]
    labels = ["trash_can"] + [others[int(i)] for i in rng.permutation(3)]
    sizes = [draft.jitter_size(lab) for lab in labels]
    while labels:
        gaps = [float(rng.uniform(0.05, 0.15)) for _ in labels]
        total = sum(s[0] for s in sizes) + sum(gaps[:-1])
        offsets, x = [], -total / 2
        for s, g in zip(sizes, gaps, strict=True):
            offsets.append(x + s[0] / 2)
            x += s[0] + g
        depth = max(s[1] for s in sizes)

        def boxes(k: int, uc: float, offsets: list[float] = offsets, total: float = total, depth: float = depth,
                  sizes: list[tuple[float, float, float]] = sizes) -> list[Box]:
            out = [wall_box(draft, k, uc + o, s[0], 0.0, 0.03 + s[1], 0.0, s[2]) for o, s in zip(offsets, sizes,
                                                                                               strict=True)]
            out.append(keep_out(wall_box(draft, k, uc, total, 0.03 + depth, 0.33 + depth, 0.0, 0.6)))
            return out

        spot = find_spot(draft, wall_options(draft, [0, 1, 2, 3], total / 2 + 0.02), boxes, near_xy=near_xy)
        if spot is not None:
            k, uc = spot
            for b in boxes(k, uc):
                draft.geo.occupy(b)
            g = draft.new_group("garbage-space")
            for lab, o, s in zip(labels, offsets, sizes, strict=True):
                key = MANDATORY if lab == "trash_can" else draft.optional_key("garbage-space", lab)
                dist = 0.03 + s[1] / 2 if lab != "broom" else 0.01 + s[1] / 2
                draft.add(lab, g, draft.geo.wall_point(k, uc + o, dist), 0.0, s, WALL_YAW[k], key)
            return True
        labels, sizes = labels[:-1], sizes[:-1]
    return False


def _dining_seat(draft: RoomDraft, group: int, surface: Surface, lane: int, u: float, s: int) -> None:
    v = s * (surface.depth / 2 - 0.16)
    mat = seat_item(draft, group, surface, u, v, "place_mat", base=(0.4, 0.28, 0.003))
    plate = seat_item(draft, group, surface, u, v, "plate", support=mat, base=(0.24, 0.24, 0.02))
    seat_item(draft, group, surface, u, v, "napkin", support=plate, base=(0.12, 0.12, 0.01))
    seat_item(draft, group, surface, u + 0.175, v, "cutlery", support=mat)
    seat_item(draft, group, surface, u + 0.255, v - s * 0.09, "drinking_glass")
    seat_item(draft, group, surface, u - 0.24, v - s * 0.08, "mug", support=mat)


def _place_dining(draft: RoomDraft) -> bool:
    P, rng = draft.params, draft.rng
    lo, hi = P.dining_seats
    n = int(rng.integers(lo, hi + 1))
    while n >= 1:
        if n <= 2:
            size = (0.8, 0.8, 0.75)
        else:  # 0.6 m of table edge per seat on each long side
            per_side = math.ceil(n / 2)
            size = (round(0.6 * per_side + float(rng.uniform(0.0, 0.2)), 2), 0.9 if n <= 4 else 0.95, 0.75)
        group = draft.new_group("dining-space")
        if place_table(draft, group, "dining_table", size, n, _dining_seat, ["fruit_bowl", "vase", "bottle"]):
            return True
        draft.group_concepts.pop()
        n -= 2
    return False


def furnish_kitchen(draft: RoomDraft) -> None:
    """Furnish a kitchen according to ``draft.plan``; raises PlacementError if a required group does not fit."""
    counts = Counter(draft.plan.concepts)
    place_doors(draft)
    tops: list[Surface] = []
    runs = _place_counters(draft, tops)
    sink_xy = next((runs[0].surface.to_world(u, 0.0) for _, u in runs[0].cores), runs[0].surface.centre_xy)
    spots: dict[str, list[Surface]] = {"counter": [r.surface for r in runs], "cabinet_top": tops,
                                       "shelf": [], "sideboard": []}
    for concept in ("dining-space", "garbage-space"):
        done = 0
        for _ in range(counts.get(concept, 0)):
            done += int(_place_garbage(draft, sink_xy) if concept == "garbage-space" else _place_dining(draft))
        if counts.get(concept, 0) and not done:
            raise PlacementError(f"no {concept} fits the {draft.plan.width_m:.1f} x {draft.plan.length_m:.1f} m "
                                  "kitchen")
    seen: set[str] = set()
    for concept in draft.plan.concepts:
        if concept.endswith("-group"):
            ok = place_group_concept(draft, concept, spots)
            if not ok and concept not in seen:
                raise PlacementError(f"no spot for a {concept}")
            seen.add(concept)
    fixed_free = sum(1 for c in draft.candidates if c.group is None and c.key < 1.0)
    add_free_standing(draft, already_free=fixed_free)
