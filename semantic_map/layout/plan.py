"""Room plans: the kind, size, doors and the list of groups of a room, drawn before anything is placed."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..vocabulary import load_places_vocabulary
from .params import LayoutParams
from .records import RoomKind, RoomPlan

__all__ = ["GROUP_CONCEPTS", "group_capacity", "plan_room"]

GROUP_CONCEPTS = ("bottle-group", "glass-group", "box-group", "mug-group", "bag-group", "poster-group",
                  "book-group")


def _uniform(rng: np.random.Generator, r: tuple[float, float]) -> float:
    return round(float(rng.uniform(*r)), 2)


def _count(rng: np.random.Generator, r: tuple[int, int]) -> int:
    return int(rng.integers(r[0], r[1] + 1))


def group_capacity(width_m: float, length_m: float, params: LayoutParams) -> int:
    """How many group concepts a kitchen of this size holds at most."""
    if params.kitchen_area_per_group_m2 <= 0:
        return len(GROUP_CONCEPTS)
    return int(width_m * length_m / params.kitchen_area_per_group_m2)


def plan_room(place_type: str, rng: np.random.Generator, params: LayoutParams = LayoutParams()) -> RoomPlan:
    """Draw a plan for an ``office`` or a ``kitchen``."""
    vocab = load_places_vocabulary()
    vocab.check_place_type(place_type)
    P = params
    if place_type == "office":
        open_plan = bool(rng.random() < P.open_plan_probability)
        kind = RoomKind.OPEN_PLAN if open_plan else RoomKind.SINGLE_OFFICE
        (wr, lr) = P.open_plan_size_m if open_plan else P.single_office_size_m
        width, length = _uniform(rng, wr), _uniform(rng, lr)
        ws = _count(rng, P.open_plan_work_spaces if open_plan else P.single_office_work_spaces)
        st = _count(rng, P.open_plan_storage_spaces if open_plan else P.single_office_storage_spaces)
        p_meet = P.open_plan_meeting_probability if open_plan else P.single_office_meeting_probability
        meet = int(rng.random() < p_meet)
        concepts = ("work-space",) * ws + ("storage-space",) * st + ("meeting-space",) * meet
        doors = 1 + int(open_plan and rng.random() < P.second_door_probability)
    elif place_type == "kitchen":
        wr, lr = P.kitchen_size_m
        width, length = _uniform(rng, wr), _uniform(rng, lr)
        if width > length:
            width, length = length, width
        galley = (width >= P.galley_min_width_m and length >= P.galley_min_length_m
                  and rng.random() < P.galley_probability)
        kind = RoomKind.GALLEY_KITCHEN if galley else RoomKind.KITCHEN
        dining = ("dining-space",) if rng.random() < P.dining_probability else ()
        groups = tuple(c for c in GROUP_CONCEPTS if rng.random() < P.kitchen_group_probability)
        groups += tuple(c for c in groups if rng.random() < P.kitchen_group_repeat_probability)
        cap = group_capacity(width, length, P)
        if len(groups) > cap:
            keep = sorted(int(i) for i in rng.choice(len(groups), size=cap, replace=False))
            groups = tuple(groups[i] for i in keep)
        concepts = ("cooking-space", "garbage-space", *dining, *groups)
        doors = 1 + int(width * length > 15.0 and rng.random() < P.second_door_probability)
    else:  # pragma: no cover - check_place_type raised already
        raise InputError(f"no layout model for place type {place_type!r}")
    for c in concepts:
        if vocab.concept_place[c] != place_type:  # pragma: no cover - guards the tables above
            raise InputError(f"concept {c!r} belongs to {vocab.concept_place[c]!r}, not {place_type!r}")
    return RoomPlan(kind, width, length, concepts, doors)
