"""Records the layout model returns: a room's objects with their boxes, its doors and fixtures.

Frame: the room's corner at ``origin_xy``, x along the room's width, y along its length, z up, metres.
An object's ``position`` is the centre of its box; ``size_m = (w, d, h)`` with ``w`` along the object's local
x, ``d`` along local y, ``h`` up; ``yaw_rad`` turns local x about z (its front faces local +y).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from ..records import LabelledPlace, Vec3

__all__ = ["Door", "Fixture", "PlacedObject", "RoomKind", "RoomLayout", "RoomPlan"]


class RoomKind(StrEnum):
    """The layout variant of a room."""

    SINGLE_OFFICE = "single_office"  # 1-3 desks along the walls
    OPEN_PLAN = "open_plan"  # desk islands and rows, a meeting table
    KITCHEN = "kitchen"  # one counter run along a wall
    GALLEY_KITCHEN = "galley_kitchen"  # two counter runs on opposite walls

    @property
    def place_type(self) -> str:
        return "office" if self in (RoomKind.SINGLE_OFFICE, RoomKind.OPEN_PLAN) else "kitchen"


@dataclass(frozen=True, slots=True)
class RoomPlan:
    """What a room will contain, decided before anything is placed.

    ``concepts`` lists the groups to furnish, one entry per group (``("work-space", "work-space",
    "storage-space")``); the builder may drop some it cannot fit, but never the first of each concept.
    """

    kind: RoomKind
    width_m: float
    length_m: float
    concepts: tuple[str, ...]
    n_doors: int = 1

    @property
    def place_type(self) -> str:
        return self.kind.place_type

    def with_concept(self, concept: str) -> RoomPlan:
        """The same plan with one more group of ``concept``."""
        return RoomPlan(self.kind, self.width_m, self.length_m, (*self.concepts, concept), self.n_doors)


@dataclass(frozen=True, slots=True)
class Door:
    """A door opening: its centre on the wall line, the wall (0 south, 1 east, 2 north, 3 west), width.

    ``inward_yaw_rad`` is the direction pointing into the room.
    """

    position_xy: tuple[float, float]
    wall: int
    width_m: float
    inward_yaw_rad: float


@dataclass(frozen=True, slots=True)
class Fixture:
    """Room geometry that is not a vocabulary object (counter tops, base and wall cabinets, wall shelves)."""

    name: str
    position: Vec3
    size_m: Vec3
    yaw_rad: float


@dataclass(frozen=True, slots=True)
class PlacedObject:
    """One object of the room: the same id, label, position, group and concept as in ``place``, plus its box.

    ``supported_by`` is the id of the object it rests on (a mouse on its mousepad), else None.
    """

    id: int
    label: str
    position: Vec3
    size_m: Vec3
    yaw_rad: float
    group: int | None
    concept: str | None
    supported_by: int | None = None


@dataclass(frozen=True, slots=True)
class RoomLayout:
    """A generated room: the labelled place (objects in recorded order) and the geometry to build it."""

    place: LabelledPlace
    objects: tuple[PlacedObject, ...]
    doors: tuple[Door, ...]
    fixtures: tuple[Fixture, ...]
    plan: RoomPlan
    origin_xy: tuple[float, float]
    seed: int

    @property
    def width_m(self) -> float:
        return self.plan.width_m

    @property
    def length_m(self) -> float:
        return self.plan.length_m
