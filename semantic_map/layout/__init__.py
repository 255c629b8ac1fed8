"""A seeded room-layout model for offices and kitchens (the place dataset, the MuJoCo apartment).

``generate_room(place_type, seed)`` furnishes one room: work-spaces in desk rows and islands, storage runs,
meeting and dining tables, counter runs, bins, groups of one object type and free-standing objects, each
object with its box (size, yaw) and ground-truth group and concept, in the order a robot walking the room
sees them. ``generate_dataset(seed)`` makes the 11 offices / 8 kitchens dataset: 991 objects and the
kitchens' cupboards.
Every quantity of the model is a field of :class:`LayoutParams`.
"""

from .dataset import DEFAULT_SEED, generate_dataset, plan_dataset
from .params import LayoutParams
from .plan import GROUP_CONCEPTS, plan_room
from .records import Door, Fixture, PlacedObject, RoomKind, RoomLayout, RoomPlan
from .room import generate_room

__all__ = [
    "DEFAULT_SEED",
    "GROUP_CONCEPTS",
    "Door",
    "Fixture",
    "LayoutParams",
    "PlacedObject",
    "RoomKind",
    "RoomLayout",
    "RoomPlan",
    "generate_dataset",
    "generate_room",
    "plan_dataset",
    "plan_room",
]
