"""A home's rooms for the simulation: the home layout model's rooms given boxes, heights and a door.

:func:`semantic_map.layout.generate_home_room` places labelled objects (no sizes, no doors). Here each
object gets the box of its type (:data:`HOME_SIZE_M` over the office/kitchen catalogue's
:data:`~semantic_map.layout.catalog.SIZE_M`), its centre is moved just as far as needed to keep the box
inside the room (a bed drawn against a wall stays in the room, not half in the next one), and it stands:

- furniture (the home catalogue's ``BIG``) on the floor, or at its catalogue height when that is above
  its half height (wall units, mirrors, pictures, a television);
- other objects on what the model put them on (the model gives the top of the host), or on the floor
  when no host is under them.

The room's one door goes where the floor inside it is freest: the point, over the four walls, whose
walk-in strip (``DOOR_STRIP_M`` deep) keeps the largest distance from the footprints the robot would hit;
whatever still stands in the strip (``2 * DOOR_STRIP_HALF_M`` wide) moves sideways along the wall out of it
(or deeper into the room when the wall has no room for it), so the robot can always walk in.
Objects keep the model's ids, labels, groups, concepts and recorded order; yaw is 0 (the layout model draws
none). Same seed, same room.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from ...layout.catalog import SIZE_M
from ...layout.home import generate_home_room
from ...layout.home_catalog import BIG, HEIGHT_M
from ...layout.records import Door, Fixture, PlacedObject
from ...records import LabelledPlace
from ...vocabulary import load_home_vocabulary

__all__ = ["DOOR_STRIP_M", "DOOR_WIDTH_M", "HOME_SIZE_M", "HomeRoomLayout", "home_room_layout", "home_size_m"]

DOOR_WIDTH_M = 0.9
DOOR_STRIP_M = 1.5  # how deep into the room the floor in front of the door is kept free
DOOR_STRIP_HALF_M = 0.5  # half the width of that strip (the robot's radius and clearance, and some)
MAX_REDRAWS = 50
_WALL_GAP_M = 0.03  # boxes keep this far from the walls
_ROBOT_HEIGHT_M = 1.4  # footprints of objects whose bottom is below this block the robot

Size = tuple[float, float, float]

# (w, d, h) in metres of the home types the office/kitchen catalogue has no size for: ordinary furniture
# and household objects (a double bed, a three-seat sofa, a 50-inch television ...).
HOME_SIZE_M: Mapping[str, Size] = MappingProxyType({
    "paper": (0.3, 0.21, 0.01), "stool": (0.4, 0.4, 0.65), "bench": (1.2, 0.4, 0.45), "sofa": (2.0, 0.9, 0.85),
    "armchair": (0.85, 0.85, 0.9), "ottoman": (0.6, 0.6, 0.42), "coffee_table": (1.1, 0.6, 0.44),
    "side_table": (0.5, 0.5, 0.55), "table": (1.2, 0.8, 0.74), "bed": (1.6, 2.0, 0.6), "pillow": (0.6, 0.4, 0.15),
    "blanket": (0.8, 0.6, 0.08), "nightstand": (0.45, 0.4, 0.55), "wardrobe": (1.2, 0.6, 2.0),
    "dresser": (1.0, 0.5, 0.9), "laundry_basket": (0.45, 0.35, 0.55), "alarm_clock": (0.15, 0.08, 0.1),
    "cabinet": (0.8, 0.45, 1.0), "wall_cabinet": (0.6, 0.35, 0.7), "base_cabinet": (0.6, 0.6, 0.9),
    "basket": (0.35, 0.3, 0.25), "lamp": (0.25, 0.25, 0.5), "floor_lamp": (0.4, 0.4, 1.6),
    "picture": (0.6, 0.04, 0.45), "mirror": (0.6, 0.04, 0.9), "curtain": (1.0, 0.06, 1.8), "carpet": (1.6, 1.1, 0.01),
    "candle": (0.07, 0.07, 0.15), "statue": (0.25, 0.25, 0.45), "fireplace": (1.2, 0.45, 1.0),
    "tv": (1.1, 0.08, 0.65), "remote": (0.05, 0.17, 0.02), "speaker": (0.2, 0.2, 0.35),
    "cell_phone": (0.07, 0.15, 0.01), "countertop": (1.8, 0.6, 0.04), "blender": (0.16, 0.16, 0.4),
    "pot": (0.25, 0.25, 0.18), "tray": (0.45, 0.32, 0.03), "bowl": (0.16, 0.16, 0.07), "cup": (0.08, 0.08, 0.1),
    "wine_glass": (0.08, 0.08, 0.2), "fork": (0.02, 0.19, 0.02), "knife": (0.02, 0.22, 0.02),
    "spoon": (0.04, 0.18, 0.02), "jug": (0.15, 0.15, 0.25), "teapot": (0.2, 0.15, 0.15), "food": (0.2, 0.15, 0.1),
    "fruit": (0.09, 0.09, 0.09), "toilet": (0.4, 0.7, 0.75), "urinal": (0.4, 0.35, 0.6), "bathtub": (0.75, 1.7, 0.58),
    "shower": (0.9, 0.9, 2.0), "towel": (0.5, 0.08, 0.7), "towel_rack": (0.6, 0.1, 0.08), "bath_mat": (0.7, 0.45, 0.01),
    "toilet_paper": (0.12, 0.12, 0.11), "soap_dispenser": (0.08, 0.08, 0.18), "toothbrush": (0.02, 0.02, 0.19),
    "toothpaste": (0.05, 0.19, 0.04), "hair_drier": (0.25, 0.09, 0.22), "hand_dryer": (0.3, 0.2, 0.3),
    "washing_machine": (0.6, 0.6, 0.85), "shoe_rack": (0.8, 0.3, 0.5), "shoe": (0.1, 0.28, 0.1),
    "coat": (0.5, 0.25, 1.0), "umbrella": (0.08, 0.08, 0.9), "backpack": (0.3, 0.2, 0.45),
    "handbag": (0.3, 0.15, 0.25), "suitcase": (0.45, 0.25, 0.65), "magazine": (0.21, 0.28, 0.01),
    "scissors": (0.08, 0.2, 0.01), "teddy_bear": (0.25, 0.2, 0.35), "toy": (0.2, 0.2, 0.15), "fan": (0.4, 0.3, 1.1),
    "piano": (1.5, 0.6, 1.2), "guitar": (0.38, 0.1, 1.0),
})  # fmt: skip


def home_size_m(label: str) -> Size:
    """The box (w, d, h) of an object type of the home vocabulary."""
    size = HOME_SIZE_M.get(label) or SIZE_M.get(label)
    if size is None:  # pragma: no cover - guarded by the test that every home type has a size
        raise KeyError(f"no size for the home object type {label!r}")
    return size


@dataclass(frozen=True, slots=True)
class HomeRoomLayout:
    """One furnished home room in its own frame (as :class:`~semantic_map.layout.records.RoomLayout`)."""

    place: LabelledPlace
    objects: tuple[PlacedObject, ...]
    doors: tuple[Door, ...]
    fixtures: tuple[Fixture, ...]
    width_m: float
    length_m: float
    seed: int


def _inside(v: float, half: float, extent: float) -> float:
    lo, hi = half + _WALL_GAP_M, extent - half - _WALL_GAP_M
    return extent / 2 if lo > hi else min(max(v, lo), hi)


def _centre_z(label: str, z: float, h: float) -> float:
    if label in BIG:
        lifted = HEIGHT_M.get(label, 0.0)
        return lifted if lifted > h / 2 + 0.05 else h / 2
    bottom = z - 0.05  # the model gives a small object the top of its host plus 5 cm
    return (bottom if bottom > 0.36 else 0.0) + h / 2


def _rect_distance(px: float, py: float, o: PlacedObject) -> float:
    dx = max(abs(px - o.position[0]) - o.size_m[0] / 2, 0.0)
    dy = max(abs(py - o.position[1]) - o.size_m[1] / 2, 0.0)
    return math.hypot(dx, dy)


def _door(objects: list[PlacedObject], W: float, L: float) -> Door:
    """The door of most clearance (see the module docstring); ties: the first wall, the lowest offset."""
    blocking = [o for o in objects if o.position[2] - o.size_m[2] / 2 < _ROBOT_HEIGHT_M]
    best: tuple[float, Door] | None = None
    for wall, length in ((0, W), (1, L), (2, W), (3, L)):
        n = max(1, int((length - 2 * 0.7) / 0.1) + 1)
        for k in range(n):
            s = min(0.7 + 0.1 * k, length / 2) if length >= 1.4 else length / 2
            pts = []
            for depth in (0.3, 0.8, DOOR_STRIP_M):
                if wall == 0:
                    pts.append((s, depth))
                elif wall == 1:
                    pts.append((W - depth, s))
                elif wall == 2:
                    pts.append((s, L - depth))
                else:
                    pts.append((depth, s))
            gap = min((_rect_distance(x, y, o) for x, y in pts for o in blocking), default=math.inf)
            if best is None or gap > best[0] + 1e-9:
                xy = {0: (s, 0.0), 1: (W, s), 2: (s, L), 3: (0.0, s)}[wall]
                inward = {0: math.pi / 2, 1: math.pi, 2: -math.pi / 2, 3: 0.0}[wall]
                best = (gap, Door((round(xy[0], 4), round(xy[1], 4)), wall, DOOR_WIDTH_M, inward))
    assert best is not None
    return best[1]


def _clear_of_door(o: PlacedObject, door: Door, W: float, L: float) -> PlacedObject:
    """``o`` moved out of the door's walk-in strip (sideways along the wall, else deeper into the room)."""
    if o.position[2] - o.size_m[2] / 2 >= _ROBOT_HEIGHT_M:
        return o
    along_x = door.wall in (0, 2)
    span = W if along_x else L  # the wall's length
    deep = L if along_x else W
    s = door.position_xy[0] if along_x else door.position_xy[1]
    x, y = o.position[0], o.position[1]
    u = x if along_x else y
    v = {0: y, 2: L - y, 1: W - x, 3: x}[door.wall]
    hu = (o.size_m[0] if along_x else o.size_m[1]) / 2
    hv = (o.size_m[1] if along_x else o.size_m[0]) / 2
    half, depth = DOOR_STRIP_HALF_M, DOOR_STRIP_M + 0.3
    if abs(u - s) >= half + hu or v - hv >= depth:
        return o
    sides = sorted((s - half - hu, s + half + hu), key=lambda c: abs(c - u))
    fits = [c for c in sides if hu + _WALL_GAP_M <= c <= span - hu - _WALL_GAP_M]
    if fits:
        u = fits[0]
    else:
        v = min(depth + hv, deep - hv - _WALL_GAP_M)
    if along_x:
        x, y = u, (v if door.wall == 0 else L - v)
    else:
        y, x = u, (W - v if door.wall == 1 else v)
    return PlacedObject(o.id, o.label, (round(x, 4), round(y, 4), o.position[2]), o.size_m, o.yaw_rad, o.group,
                        o.concept, o.supported_by)


def _in_strip(o: PlacedObject, door: Door, W: float, L: float) -> bool:
    if o.position[2] - o.size_m[2] / 2 >= _ROBOT_HEIGHT_M:
        return False
    along_x = door.wall in (0, 2)
    s = door.position_xy[0] if along_x else door.position_xy[1]
    u = o.position[0] if along_x else o.position[1]
    v = {0: o.position[1], 2: L - o.position[1], 1: W - o.position[0], 3: o.position[0]}[door.wall]
    hu = (o.size_m[0] if along_x else o.size_m[1]) / 2
    hv = (o.size_m[1] if along_x else o.size_m[0]) / 2
    return abs(u - s) < DOOR_STRIP_HALF_M + hu - 1e-6 and v - hv < DOOR_STRIP_M + 0.3 - 1e-6


def home_room_layout(place_type: str, seed: int, name: str) -> HomeRoomLayout:
    """The room of ``place_type`` the home layout model draws for ``seed``, built for the simulation.

    A room so crammed that its door strip cannot be cleared (a tiny bathroom with a bathtub across it) is
    redrawn from the seed ``(seed, k)``, k = 1, 2, ...: the robot must be able to walk into every room.
    """
    for k in range(MAX_REDRAWS + 1):
        layout = _build(place_type, seed if k == 0 else (seed, k), name)
        door = layout.doors[0]
        if not any(_in_strip(o, door, layout.width_m, layout.length_m) for o in layout.objects):
            break
    return HomeRoomLayout(layout.place, layout.objects, layout.doors, (), layout.width_m, layout.length_m, seed)


def _build(place_type: str, seed: int | tuple[int, int], name: str) -> HomeRoomLayout:
    vocab = load_home_vocabulary()
    room = generate_home_room(place_type, seed, place_id=name, split="test", vocab=vocab)
    assert room.polygon_xy is not None
    W, L = float(room.polygon_xy[2][0]), float(room.polygon_xy[2][1])
    objects = []
    for o in room.objects:
        w, d, h = home_size_m(o.label)
        x, y = _inside(o.position[0], w / 2, W), _inside(o.position[1], d / 2, L)
        z = _centre_z(o.label, o.position[2], h)
        group = None if o.group is None else int(o.group)  # the home layout model numbers ids and groups
        objects.append(PlacedObject(int(o.id), o.label, (round(x, 4), round(y, 4), round(z, 4)), (w, d, h), 0.0,
                                    group, o.concept))
    door = _door(objects, W, L)
    objects = [_clear_of_door(o, door, W, L) for o in objects]
    return HomeRoomLayout(room, tuple(objects), (door,), (), W, L, 0)
