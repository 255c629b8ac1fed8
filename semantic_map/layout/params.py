"""LayoutParams: every quantity of the room-layout model, named, documented, with its default.

Ranges are ``(low, high)`` and drawn uniformly (integers inclusive). Lengths are metres, angles radians.
The defaults describe ordinary European offices and kitchens; the paper (Vasudevan & Siegwart 2007)
gives none of them, so each one is our reconstruction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ..errors import InputError
from .catalog import OPTIONAL_PROBABILITY

__all__ = ["LayoutParams"]

Range = tuple[float, float]
IntRange = tuple[int, int]


def _is_range(value: object) -> bool:
    if not (isinstance(value, tuple) and len(value) == 2 and all(isinstance(v, int | float) for v in value)):
        return False
    lo, hi = value
    return math.isfinite(lo) and math.isfinite(hi) and 0 <= lo <= hi


@dataclass(frozen=True)
class LayoutParams:
    """Parameters of the seeded room-layout model (see ``semantic_map.layout``)."""

    # --- rooms and doors ---
    single_office_size_m: tuple[Range, Range] = ((3.0, 4.5), (4.0, 6.0))
    """(width range, length range) of a single/double office."""
    open_plan_size_m: tuple[Range, Range] = ((5.0, 6.0), (7.0, 9.0))
    """(width range, length range) of an open-plan office."""
    kitchen_size_m: tuple[Range, Range] = ((3.0, 5.0), (3.0, 7.0))
    """(width range, length range) of a kitchen."""
    open_plan_probability: float = 0.4
    """Chance that an office is open-plan rather than a single/double office."""
    door_width_m: float = 0.9
    """Clear width of a door opening."""
    door_clearance_m: float = 1.0
    """Depth of the floor kept free in front of a door."""
    second_door_probability: float = 0.3
    """Chance that an open-plan office or a kitchen of more than 15 m² has a second door."""

    # --- work-spaces ---
    single_office_work_spaces: IntRange = (2, 4)
    """Number of work-spaces (desks) in a single/double office."""
    open_plan_work_spaces: IntRange = (5, 9)
    """Number of work-spaces in an open-plan office."""
    desk_width_m: Range = (1.4, 1.8)
    desk_depth_m: Range = (0.7, 0.8)
    desk_height_m: float = 0.75
    desk_gap_m: Range = (0.0, 0.3)
    """Gap between neighbouring desks of one row (0: desks touch, their work-spaces sit ~1.6 m apart)."""
    island_probability: float = 0.7
    """Chance that open-plan desks form a back-to-back island (else a row along a wall)."""
    island_back_gap_m: Range = (0.0, 0.1)
    """Gap between the two rows of a back-to-back desk island."""
    chair_pullout_m: Range = (0.35, 0.6)
    """Distance from a desk's or table's front edge to the centre of its chair."""
    chair_room_m: float = 0.3
    """Free floor kept behind a pulled-out chair (a keep-out zone a walkway may share)."""

    # --- storage and meeting ---
    single_office_storage_spaces: IntRange = (1, 1)
    open_plan_storage_spaces: IntRange = (1, 2)
    single_office_meeting_probability: float = 0.3
    """Chance that a single/double office has a small meeting table."""
    open_plan_meeting_probability: float = 0.85
    """Chance that an open-plan office has a meeting-space."""
    meeting_chairs: IntRange = (2, 8)
    """Chairs at a meeting table (a small office gets at most 4)."""

    # --- kitchens ---
    counter_height_m: float = 0.9
    counter_depth_m: float = 0.6
    counter_length_m: Range = (2.4, 4.2)
    """Length of a counter run (the fridge stands at its end)."""
    galley_probability: float = 0.45
    """Chance that a kitchen wide enough gets a second counter run on the opposite wall."""
    galley_min_width_m: float = 2.8
    """Minimum width of a galley kitchen (two runs on the long walls and a walkway between)."""
    galley_min_length_m: float = 4.5
    """Minimum length of a galley kitchen (the dining table stands beyond the runs)."""
    split_cooking_length_m: float = 3.0
    """A counter run longer than this forms two cooking-spaces (sink side and stove side)."""
    dining_probability: float = 0.9
    """Chance that a kitchen has a dining table."""
    dining_seats: IntRange = (2, 8)
    kitchen_group_probability: float = 0.7
    """Chance that a kitchen holds each of the seven group concepts (bottle-group ... book-group)."""
    kitchen_group_repeat_probability: float = 0.15
    """Chance that a kitchen holding a group concept holds a second group of it (mugs by the coffee maker
    and on a shelf)."""
    kitchen_area_per_group_m2: float = 3.0
    """A kitchen holds at most floor area / this many group concepts (small kitchens have fewer)."""
    dishwasher_probability: float = 0.7
    fridge_probability: float = 1.0
    wall_cabinet_height_m: Range = (1.45, 2.15)
    """Bottom and top of the wall cabinets above a counter."""

    # --- groups of one object type (bottle-group ... book-group) ---
    group_size: IntRange = (2, 5)
    """Objects in a group concept (the first two are always kept)."""
    group_spacing_m: Range = (0.15, 0.4)
    """Centre-to-centre spacing of a group's objects."""
    group_min_gap_m: float = 0.05
    """Objects wider than the spacing allows stand this far apart, edge to edge (posters)."""
    group_clearance_m: float = 0.8
    """Wanted distance from a group concept to the objects of other groups (best effort)."""

    # --- objects ---
    core_probability: float = 0.92
    """Chance that a core member other than the group's anchor is present (a desk without a monitor)."""
    optional_scale: float = 1.0
    """Multiplies every optional-member probability of ``catalog.OPTIONAL_PROBABILITY`` (capped at 1)."""
    optional_overrides: tuple[tuple[str, str, float], ...] = ()
    """(concept, label, probability) entries replacing ``catalog.OPTIONAL_PROBABILITY`` values."""
    free_standing_fraction: float = 0.11
    """Expected share of free-standing objects among a room's objects."""
    wall_item_height_m: Range = (1.2, 1.8)
    """Centre height of posters, whiteboards, clocks, calendars."""
    size_jitter: float = 0.08
    """Relative jitter of small-object sizes (each of w, d, h times U(1 - j, 1 + j))."""
    yaw_jitter_rad: float = 0.2
    """Yaw jitter of small objects on surfaces."""

    # --- recorded order ---
    walk_margin_m: float = 0.8
    """The recording robot walks a loop this far inside the walls, starting at the main door."""
    walk_jitter_m: float = 0.25
    """Standard deviation of where along the walk an object is first seen (perception latency)."""
    position_decimals: int = 3
    """Positions are rounded to this many decimals (3: millimetres)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name.endswith("_probability") or f.name in ("free_standing_fraction",):
                if not (isinstance(value, int | float) and 0.0 <= value <= 1.0):
                    raise InputError(f"LayoutParams.{f.name} must be a probability in [0, 1], got {value!r}")
            elif f.name.endswith("_size_m"):
                if not (isinstance(value, tuple) and len(value) == 2 and all(_is_range(r) for r in value)
                        and value[0][0] > 0):
                    raise InputError(f"LayoutParams.{f.name} must be ((width low, high), (length low, high)) in "
                                     f"metres, got {value!r}")
            elif isinstance(value, tuple) and len(value) == 2 and all(isinstance(v, int | float) for v in value):
                if not _is_range(value):
                    raise InputError(f"LayoutParams.{f.name} must be a range (low, high), 0 <= low <= high, "
                                     f"got {value!r}")
            elif isinstance(value, float) and not (math.isfinite(value) and value >= 0):
                raise InputError(f"LayoutParams.{f.name} must be finite and >= 0, got {value!r}")
        if not (isinstance(self.position_decimals, int) and 0 <= self.position_decimals <= 9):
            raise InputError(f"LayoutParams.position_decimals must be an integer 0-9, got {self.position_decimals!r}")
        if self.free_standing_fraction >= 1.0:
            raise InputError("LayoutParams.free_standing_fraction must be below 1")
        if self.group_size[0] < 2:
            raise InputError(f"LayoutParams.group_size must start at 2 or more (a group has several objects), "
                             f"got {self.group_size!r}")
        for concept, label, p in self.optional_overrides:
            if concept not in OPTIONAL_PROBABILITY or label not in OPTIONAL_PROBABILITY[concept]:
                raise InputError(f"LayoutParams.optional_overrides: {label!r} is no optional member of "
                                 f"{concept!r}; see semantic_map.layout.catalog.OPTIONAL_PROBABILITY")
            if not 0.0 <= p <= 1.0:
                raise InputError(f"LayoutParams.optional_overrides: probability {p!r} for {label!r} not in [0, 1]")

    def optional_probability(self, concept: str, label: str) -> float:
        """Chance that an optional slot for ``label`` in a group of ``concept`` is filled."""
        for c, lab, p in self.optional_overrides:
            if c == concept and lab == label:
                return float(p)
        return min(1.0, OPTIONAL_PROBABILITY[concept][label] * self.optional_scale)
