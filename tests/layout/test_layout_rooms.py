"""generate_room: valid geometry, ground truth consistent with the vocabulary, recorded order, determinism."""

from __future__ import annotations

import itertools
import math
from collections import defaultdict

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from layout_checks import aabb, problems

from semantic_map.errors import InputError, UnknownLabelError
from semantic_map.layout import GROUP_CONCEPTS, LayoutParams, RoomKind, RoomLayout, generate_room, plan_room
from semantic_map.layout.plan import group_capacity
from semantic_map.vocabulary import load_places_vocabulary

VOCAB = load_places_vocabulary()
SEEDS = st.integers(0, 2**31 - 1)


def _groups(room: RoomLayout) -> dict[int, list]:  # type: ignore[type-arg]
    out: dict[int, list] = defaultdict(list)  # type: ignore[type-arg]
    for o in room.objects:
        if o.group is not None:
            out[o.group].append(o)
    return out


def _check_room(room: RoomLayout) -> None:
    assert problems(room) == []
    place = room.place
    assert place.polygon_xy is not None and len(place.polygon_xy) == 4
    assert [o.id for o in place.objects] == list(range(len(place.objects)))
    assert [(o.id, o.label, o.position, o.group, o.concept) for o in room.objects] == \
        [(o.id, o.label, o.position, o.group, o.concept) for o in place.objects]
    for o in room.objects:
        assert all(math.isfinite(v) for v in o.position)
        if o.concept is None:
            assert o.group is None and o.label in VOCAB.free_standing
        else:
            # a kitchen's base and wall cabinets are its storage-space: cupboards, nothing else
            kitchen_storage = place.place_type == "kitchen" and o.concept == "storage-space"
            assert VOCAB.concept_place[o.concept] == place.place_type or kitchen_storage
            assert not kitchen_storage or o.label == "cupboard"
            assert o.label in VOCAB.core[o.concept] + VOCAB.optional[o.concept]
    groups = _groups(room)
    first_seen = [o.group for o in place.objects if o.group is not None]
    order = list(dict.fromkeys(first_seen))
    assert order == list(range(len(order)))  # group ids in order of first sighting
    for members in groups.values():
        concepts = {o.concept for o in members}
        assert len(concepts) == 1
        concept = concepts.pop()
        labels = {o.label for o in members}
        assert labels & set(VOCAB.core[concept]), f"{concept} without any core member: {labels}"


@given(SEEDS)
@settings(max_examples=12, deadline=None)
def test_offices_are_valid(seed: int) -> None:
    room = generate_room("office", seed)
    _check_room(room)
    assert room.place.place_type == "office"
    assert room.plan.kind in (RoomKind.SINGLE_OFFICE, RoomKind.OPEN_PLAN)
    present = {o.concept for o in room.objects}
    assert "work-space" in present and "storage-space" in present


@given(SEEDS)
@settings(max_examples=12, deadline=None)
def test_kitchens_are_valid(seed: int) -> None:
    room = generate_room("kitchen", seed)
    _check_room(room)
    present = {o.concept for o in room.objects}
    assert {"cooking-space", "garbage-space"} <= present
    assert "fridge" in {o.label for o in room.objects} or LayoutParams().fridge_probability < 1


@given(SEEDS)
@settings(max_examples=10, deadline=None)
def test_group_concepts_are_rows_of_one_type(seed: int) -> None:
    params = LayoutParams()
    room = generate_room("kitchen", seed, params=params)
    for members in _groups(room).values():
        concept = members[0].concept
        if concept not in GROUP_CONCEPTS:
            continue
        assert {o.label for o in members} == {VOCAB.core[concept][0]}
        assert params.group_size[0] <= len(members) <= params.group_size[1]
        xy = np.array([o.position[:2] for o in members])
        width = max(max(o.size_m[:2]) for o in members)
        gaps = [float(np.min(np.delete(np.linalg.norm(xy - p, axis=1), i))) for i, p in enumerate(xy)]
        hi = max(params.group_spacing_m[1], width + params.group_min_gap_m) * 2 + 0.05  # a missing middle one
        assert all(params.group_spacing_m[0] - 1e-6 <= g <= hi for g in gaps), gaps


def test_heights_of_surfaces_and_walls() -> None:
    params = LayoutParams()
    z_bottom: dict[str, set[float]] = defaultdict(set)
    for seed in range(6):
        for place_type in ("office", "kitchen"):
            room = generate_room(place_type, seed)
            for o in room.objects:
                if o.supported_by is None:
                    z_bottom[o.label].add(round(o.position[2] - o.size_m[2] / 2, 2))
    assert z_bottom["keyboard"] == {params.desk_height_m}  # on the desk
    assert z_bottom["kettle"] == {params.counter_height_m}  # on the counter
    assert z_bottom["desk"] == z_bottom["fridge"] == z_bottom["chair"] == {0.0}
    lo, hi = params.wall_item_height_m
    for seed in range(6):
        for o in generate_room("office", seed).objects:
            if o.label in ("clock", "wall_calendar", "whiteboard"):
                assert lo - 0.3 <= o.position[2] <= max(hi, 1.45) + 1e-6


def test_supported_objects_rest_on_their_support() -> None:
    on = LayoutParams(optional_overrides=(("work-space", "mousepad", 1.0),))
    off = LayoutParams(optional_overrides=(("work-space", "mousepad", 0.0),))
    with_pad, without = generate_room("office", 3, params=on), generate_room("office", 3, params=off)
    by_id = {o.id: o for o in with_pad.objects}
    mice = [o for o in with_pad.objects if o.label == "mouse"]
    assert mice and all(by_id[m.supported_by].label == "mousepad" for m in mice if m.supported_by is not None)
    for m in mice:
        pad = by_id[m.supported_by]  # type: ignore[index]
        assert m.position[2] - m.size_m[2] / 2 == pytest.approx(pad.position[2] + pad.size_m[2] / 2, abs=2e-3)
    assert not any(o.label == "mousepad" for o in without.objects)
    for m in (o for o in without.objects if o.label == "mouse"):
        assert m.supported_by is None
        assert m.position[2] - m.size_m[2] / 2 == pytest.approx(LayoutParams().desk_height_m, abs=2e-3)


def test_an_absent_oven_leaves_a_cabinet_in_its_slot() -> None:
    no_oven = LayoutParams(optional_overrides=(("cooking-space", "oven", 0.0),))
    oven = LayoutParams(optional_overrides=(("cooking-space", "oven", 1.0),))
    for seed in range(3):
        a, b = generate_room("kitchen", seed, params=no_oven), generate_room("kitchen", seed, params=oven)
        assert not any(o.label == "oven" for o in a.objects) and any(o.label == "oven" for o in b.objects)
        for stove in (o for o in a.objects if o.label == "stove"):
            below = [f for f in a.fixtures if f.name == "base_cabinet"
                     and math.dist(f.position[:2], stove.position[:2]) < 0.1]
            assert below, "the hob has nothing under it"
        assert problems(b) == []  # the oven, not a cabinet, fills the slot


def _loop_arc(x: float, y: float, W: float, D: float, m: float) -> float:
    """Brute force: arc length (counter-clockwise from (m, m)) of the loop point nearest (x, y)."""
    a, b = W - 2 * m, D - 2 * m
    s = np.linspace(0, 2 * (a + b), 8001)
    px = np.select([s <= a, s <= a + b, s <= 2 * a + b], [m + s, m + a, m + a - (s - a - b)], m)
    py = np.select([s <= a, s <= a + b, s <= 2 * a + b], [m + 0 * s, m + s - a, m + b], m + b - (s - 2 * a - b))
    return float(s[np.argmin((px - x) ** 2 + (py - y) ** 2)])


@pytest.mark.parametrize("place_type", ["office", "kitchen"])
def test_recorded_order_follows_the_walk(place_type: str) -> None:
    params = LayoutParams(walk_jitter_m=0.0)
    room = generate_room(place_type, 11, params=params)
    W, D = room.width_m, room.length_m
    m = min(params.walk_margin_m, W / 2 - 0.2, D / 2 - 0.2)
    perim = 2 * (W - 2 * m + D - 2 * m)
    door = room.doors[0].position_xy
    s0 = _loop_arc(door[0], door[1], W, D, m)
    arcs = [(_loop_arc(o.position[0], o.position[1], W, D, m) - s0) % perim for o in room.place.objects]
    forward, backward = arcs, [(perim - a) % perim for a in arcs]
    tol = 0.02  # the brute-force loop is sampled every ~2 mm; ties at a corner
    assert any(all(x <= y + tol or x > perim - tol for x, y in itertools.pairwise(seq)) for seq in (forward, backward))


def test_same_seed_same_room_and_origin_shift() -> None:
    a, b = generate_room("kitchen", 5), generate_room("kitchen", 5)
    assert a == b
    c = generate_room("kitchen", 6)
    assert [o.position for o in c.objects] != [o.position for o in a.objects]
    shifted = generate_room("kitchen", 5, origin_xy=(10.0, -3.0))
    step = 10.0 ** -LayoutParams().position_decimals + 1e-9  # positions are rounded after the shift
    for o, s in zip(a.objects, shifted.objects, strict=True):
        assert s.position[0] == pytest.approx(o.position[0] + 10.0, abs=step)
        assert s.position[1] == pytest.approx(o.position[1] - 3.0, abs=step)
        assert s.position[2] == o.position[2] and s.size_m == o.size_m
    assert problems(shifted) == []
    assert shifted.place.polygon_xy[0] == (10.0, -3.0)  # type: ignore[index]


def test_exact_object_count_and_plan() -> None:
    room = generate_room("office", 8)
    for n in (len(room.objects) - 5, len(room.objects) + 5):
        assert len(generate_room("office", 8, n_objects=n).objects) == n
    with pytest.raises(InputError, match="cannot select exactly 1 objects"):
        generate_room("office", 8, n_objects=1)
    plan = plan_room("office", np.random.default_rng(0))
    fixed = generate_room("office", 8, plan=plan)
    assert fixed.plan.kind is plan.kind and (fixed.width_m, fixed.length_m) == (plan.width_m, plan.length_m)
    for concept in set(plan.concepts):  # the first group of every planned concept is always there
        assert any(o.concept == concept for o in fixed.objects)


def test_plans_respect_the_vocabulary_and_capacity() -> None:
    params = LayoutParams()
    rng = np.random.default_rng(1)
    for _ in range(40):
        for place_type in ("office", "kitchen"):
            plan = plan_room(place_type, rng, params)
            assert all(VOCAB.concept_place[c] == place_type for c in plan.concepts)
            if place_type == "kitchen":
                n_groups = sum(c in GROUP_CONCEPTS for c in plan.concepts)
                assert n_groups <= group_capacity(plan.width_m, plan.length_m, params)
                assert plan.width_m <= plan.length_m


def test_doors_sit_on_walls_and_point_inside() -> None:
    for seed in range(5):
        room = generate_room("office", seed)
        W, D = room.width_m, room.length_m
        for door in room.doors:
            x, y = door.position_xy
            assert min(abs(x), abs(x - W), abs(y), abs(y - D)) < 1e-6
            ix, iy = x + 0.5 * math.cos(door.inward_yaw_rad), y + 0.5 * math.sin(door.inward_yaw_rad)
            assert 0 < ix < W and 0 < iy < D
        # nothing solid stands in a doorway
        for o in room.objects:
            for door in room.doors:
                b = aabb(o.position, o.size_m, o.yaw_rad)
                if b[2] < 2.0:
                    x, y = door.position_xy
                    inside = b[0] < x < b[3] and b[1] < y < b[4]
                    assert not inside, f"{o.label} blocks the door"


def test_bad_arguments() -> None:
    with pytest.raises(UnknownLabelError, match="bathroom"):
        generate_room("bathroom", 1)
    with pytest.raises(InputError, match="seed"):
        generate_room("office", -1)
    with pytest.raises(InputError, match="split"):
        generate_room("office", 1, split="validation")
    with pytest.raises(InputError, match="plan is for a kitchen"):
        generate_room("office", 1, plan=plan_room("kitchen", np.random.default_rng(0)))


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"open_plan_probability": 1.5}, "open_plan_probability must be a probability"),
    ({"desk_width_m": (1.8, 1.4)}, "desk_width_m must be a range"),
    ({"group_size": (1, 4)}, "group_size must start at 2"),
    ({"kitchen_size_m": ((3.0, 5.0), (7.0, 3.0))}, "kitchen_size_m must be"),
    ({"open_plan_size_m": (5.0, 6.0)}, "open_plan_size_m must be"),
    ({"position_decimals": -1}, "position_decimals"),
    ({"free_standing_fraction": 1.0}, "below 1"),
    ({"optional_overrides": (("work-space", "oven", 0.5),)}, "'oven' is no optional member of 'work-space'"),
    ({"optional_overrides": (("work-space", "mug", 2.0),)}, "probability 2.0"),
])
def test_layout_params_are_validated(kwargs: dict, match: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(InputError, match=match):
        LayoutParams(**kwargs)


def test_layout_params_probability_lookup() -> None:
    p = LayoutParams(optional_scale=2.0, optional_overrides=(("work-space", "mug", 0.05),))
    assert p.optional_probability("work-space", "mug") == 0.05
    assert p.optional_probability("cooking-space", "oven") == 1.0  # 0.8 x 2, capped
