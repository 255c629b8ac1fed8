"""The apartment's floor plan from a seed: a corridor, rooms furnished by the layout model, doors, walls.

Pure numpy (no MuJoCo). World frame = the map frame (REP-105), z up, metres:

- the corridor's floor is ``x in [0, corridor length]``, ``y in [0, corridor_width_m]``;
- rooms stand side by side along both long walls of the corridor: north rooms at
  ``y >= corridor_width_m + wall_thickness_m``, south rooms at ``y <= -wall_thickness_m``, one wall
  thickness apart from each other;
- each room has exactly one door, on its wall to the corridor. The layout model
  (:func:`semantic_map.layout.generate_room`) puts the door on any wall, so the room is turned by quarter
  turns until that wall faces the corridor (object yaws turn with it);
- walls: every space (rooms and corridor) gets walls of half thickness outside its floor rectangle, so two
  neighbours' halves make one full wall; door openings are cut through both halves, a lintel above.

An apartment of kind ``home`` has bedrooms and one room of each of ``ApartmentParams.home_rooms``,
furnished by the home layout model (:mod:`.home_rooms`); the corridor is its hall. Room names are
``office_0, office_1, ..., kitchen_0, ...`` (a home's: ``bedroom_0, ..., living_room_0, ...``);
an object's key is ``<room>/<id>`` with the id of its room's :class:`~semantic_map.records.LabelledPlace`
(the layout's recorded order).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...layout import RoomLayout, RoomPlan, generate_room, plan_room
from ...records import LabelledObject, LabelledPlace, Vec3
from .home_rooms import HomeRoomLayout, home_room_layout
from .params import ApartmentKind, ApartmentParams

__all__ = [
    "CORRIDOR",
    "Apartment",
    "SimDoor",
    "SimFixture",
    "SimObject",
    "SimRoom",
    "check_seed",
    "generate_apartment",
]

CORRIDOR = "corridor"
Box = tuple[float, float, float, float, float, float]  # x0, y0, z0, x1, y1, z1


@dataclass(frozen=True, slots=True)
class SimObject:
    """One vocabulary object of the world, with its ground truth (group ids are per room)."""

    key: str
    room: str
    id: int
    label: str
    position: Vec3  # centre of its box, world frame
    size_m: Vec3  # (w, d, h) along its local x, y and up
    yaw_rad: float
    group: int | None
    concept: str | None
    supported_by: int | None = None

    @property
    def bottom_z(self) -> float:
        return self.position[2] - self.size_m[2] / 2


@dataclass(frozen=True, slots=True)
class SimFixture:
    """Room geometry that is no vocabulary object (counter tops, cabinets, wall shelves)."""

    name: str
    room: str
    position: Vec3
    size_m: Vec3
    yaw_rad: float


@dataclass(frozen=True, slots=True)
class SimDoor:
    """A door between the corridor and ``room``: centre of the opening (mid-wall, half the door height)."""

    id: int
    room: str
    position: Vec3
    normal_xy: tuple[float, float]  # unit vector from the corridor into the room
    width_m: float
    height_m: float


@dataclass(frozen=True, slots=True)
class SimRoom:
    """A room: its true place (objects in world coordinates, polygon = its floor), its door, its side."""

    name: str
    place: LabelledPlace
    door: int
    side: int  # +1: north of the corridor, -1: south
    quarter_turns: int  # how the layout's room was turned (counter-clockwise)
    layout_seed: int
    plan: RoomPlan | None  # None: a home room (the home layout model draws no plan)

    @property
    def place_type(self) -> str:
        return self.place.place_type

    @property
    def polygon_xy(self) -> tuple[tuple[float, float], ...]:
        assert self.place.polygon_xy is not None
        return self.place.polygon_xy

    @property
    def bounds_xy(self) -> tuple[float, float, float, float]:
        xs = [p[0] for p in self.polygon_xy]
        ys = [p[1] for p in self.polygon_xy]
        return (min(xs), min(ys), max(xs), max(ys))


@dataclass(frozen=True)
class Apartment:
    """The whole world: rooms, corridor, doors, objects, fixtures and wall boxes."""

    seed: int
    params: ApartmentParams
    rooms: tuple[SimRoom, ...]
    corridor_xy: tuple[float, float, float, float]  # x0, y0, x1, y1 of the corridor floor
    doors: tuple[SimDoor, ...]
    objects: tuple[SimObject, ...]
    fixtures: tuple[SimFixture, ...]
    walls: tuple[Box, ...]

    @property
    def corridor_polygon(self) -> tuple[tuple[float, float], ...]:
        x0, y0, x1, y1 = self.corridor_xy
        return ((x0, y0), (x1, y0), (x1, y1), (x0, y1))

    @property
    def bounds_xy(self) -> tuple[float, float, float, float]:
        b = np.array([w[:2] + w[3:5] for w in self.walls])
        return (float(b[:, 0].min()), float(b[:, 1].min()), float(b[:, 2].max()), float(b[:, 3].max()))

    def room(self, name: str) -> SimRoom:
        for r in self.rooms:
            if r.name == name:
                return r
        raise InputError(f"no room {name!r}; the rooms are {[r.name for r in self.rooms]}")

    def room_at(self, x: float, y: float) -> str | None:
        """The room (or ``corridor``) whose floor holds (x, y); None inside walls or outside."""
        for r in self.rooms:
            x0, y0, x1, y1 = r.bounds_xy
            if x0 <= x <= x1 and y0 <= y <= y1:
                return r.name
        x0, y0, x1, y1 = self.corridor_xy
        if x0 <= x <= x1 and y0 <= y <= y1:
            return CORRIDOR
        return None


def check_seed(seed: object) -> int:
    """A seed must be a non-negative integer (below 2**63)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or not (0 <= int(seed) < 2**63):
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


# ------------------------------------------------------------------------------------------- transforms
def _turn(n: int, W: float, L: float, x: float, y: float) -> tuple[float, float]:
    """A point of a W x L room frame after n quarter turns counter-clockwise, re-anchored at (0, 0)."""
    n %= 4
    if n == 0:
        return (x, y)
    if n == 1:
        return (L - y, x)
    if n == 2:
        return (W - x, L - y)
    return (y, W - x)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _place_room(layout: RoomLayout | HomeRoomLayout, n: int, origin: tuple[float, float], name: str
                ) -> tuple[LabelledPlace, list[SimObject], list[SimFixture], tuple[float, float]]:
    W, L = layout.width_m, layout.length_m
    ox, oy = origin

    def to_world(x: float, y: float) -> tuple[float, float]:
        u, v = _turn(n, W, L, x, y)
        return (round(ox + u, 4), round(oy + v, 4))

    dyaw = n * math.pi / 2
    objects = []
    labelled = []
    for o in layout.objects:
        x, y = to_world(o.position[0], o.position[1])
        pos = (x, y, float(o.position[2]))
        objects.append(SimObject(f"{name}/{o.id}", name, o.id, o.label, pos, o.size_m, _wrap(o.yaw_rad + dyaw),
                                 o.group, o.concept, o.supported_by))
        labelled.append(LabelledObject(o.id, o.label, pos, o.group, o.concept))
    fixtures = []
    for f in layout.fixtures:
        x, y = to_world(f.position[0], f.position[1])
        fixtures.append(SimFixture(f.name, name, (x, y, float(f.position[2])), f.size_m, _wrap(f.yaw_rad + dyaw)))
    ex, ey = (L, W) if n % 2 else (W, L)
    corners = ((ox, oy), (ox + ex, oy), (ox + ex, oy + ey), (ox, oy + ey))
    polygon = tuple((round(px, 4), round(py, 4)) for px, py in corners)
    place = LabelledPlace(name, layout.place.place_type, "test", tuple(labelled), polygon)
    door = layout.doors[0]
    return place, objects, fixtures, to_world(*door.position_xy)


def _extent(layout: RoomLayout | HomeRoomLayout, n: int) -> tuple[float, float]:
    return (layout.length_m, layout.width_m) if n % 2 else (layout.width_m, layout.length_m)


# ------------------------------------------------------------------------------------------- walls
def _wall_boxes(x0: float, y0: float, x1: float, y1: float, half_t: float, height: float,
                doors: list[tuple[int, float, float, float]]) -> list[Box]:
    """Walls of half thickness outside the floor [x0, x1] x [y0, y1], with door openings.

    ``doors``: (wall 0 south / 2 north, centre x, width, height) — doors sit on the walls along x only.
    """
    boxes: list[Box] = []
    # south (y0) and north (y1) walls run along x and reach over the corners
    for wall, ya, yb in ((0, y0 - half_t, y0), (2, y1, y1 + half_t)):
        cuts = sorted((cx - w / 2, cx + w / 2, h) for k, cx, w, h in doors if k == wall)
        cur = x0 - half_t
        for a, b, h in cuts:
            if a > cur:
                boxes.append((cur, ya, 0.0, a, yb, height))
            boxes.append((a, ya, h, b, yb, height))  # lintel
            cur = b
        if x1 + half_t > cur:
            boxes.append((cur, ya, 0.0, x1 + half_t, yb, height))
    boxes.append((x0 - half_t, y0, 0.0, x0, y1, height))  # west
    boxes.append((x1, y0, 0.0, x1 + half_t, y1, height))  # east
    return [tuple(round(v, 4) for v in b) for b in boxes]  # type: ignore[misc]


# ------------------------------------------------------------------------------------------- the plan
def _room_layout(place_type: str, name: str, seed: int, params: ApartmentParams) -> RoomLayout | HomeRoomLayout:
    if params.kind is ApartmentKind.HOME:
        return home_room_layout(place_type, seed, name)
    plan = plan_room(place_type, np.random.default_rng([seed, 17]), params.layout)
    one_door = RoomPlan(plan.kind, plan.width_m, plan.length_m, plan.concepts, 1)
    return generate_room(place_type, seed, place_id=name, params=params.layout, plan=one_door)


def _room_types(P: ApartmentParams, rng: np.random.Generator) -> list[str]:
    """The place type of every room, in naming order: offices then kitchens; or bedrooms then the home's rooms."""
    if P.kind is ApartmentKind.HOME:
        n_bed = int(rng.integers(P.bedrooms[0], P.bedrooms[1] + 1))
        return ["bedroom"] * n_bed + list(P.home_rooms)
    n_off = int(rng.integers(P.offices[0], P.offices[1] + 1))
    n_kit = int(rng.integers(P.kitchens[0], P.kitchens[1] + 1))
    return ["office"] * n_off + ["kitchen"] * n_kit


def generate_apartment(seed: int, params: ApartmentParams | None = None) -> Apartment:
    """The apartment of ``seed``: same seed and parameters, same apartment, bit for bit."""
    seed = check_seed(seed)
    P = params if params is not None else ApartmentParams()
    rng = np.random.default_rng([seed, 0x5A9])
    kinds = _room_types(P, rng)
    names = [f"{t}_{kinds[:i].count(t)}" for i, t in enumerate(kinds)]
    order = [int(i) for i in rng.permutation(len(kinds))]
    room_seeds = [int(s) for s in rng.integers(0, 2**31 - 1, size=len(kinds))]
    t, Wc = P.wall_thickness_m, P.corridor_width_m
    side_len = {1: P.corridor_margin_m, -1: P.corridor_margin_m}
    placed = []
    for i in order:
        layout = _room_layout(kinds[i], names[i], room_seeds[i], P)
        side = 1 if side_len[1] <= side_len[-1] else -1
        k = layout.doors[0].wall
        target = 0 if side == 1 else 2  # the room's wall to the corridor: south for north rooms
        n = (target - k) % 4
        ex, ey = _extent(layout, n)
        x0 = side_len[side]
        y0 = Wc + t if side == 1 else -t - ey
        side_len[side] = x0 + ex + t
        placed.append((i, layout, n, (round(x0, 4), round(y0, 4)), side))
    length = round(max(side_len.values()) - t + P.corridor_margin_m, 4)
    half_t = t / 2
    rooms: list[SimRoom] = []
    objects: list[SimObject] = []
    fixtures: list[SimFixture] = []
    doors: list[SimDoor] = []
    walls: list[Box] = []
    corridor_doors: list[tuple[int, float, float, float]] = []
    for _i, layout, n, origin, side in sorted(placed, key=lambda p: p[0]):
        name = layout.place.place_id
        place, objs, fixs, door_xy = _place_room(layout, n, origin, name)
        width = layout.doors[0].width_m
        door_y = Wc + half_t if side == 1 else -half_t
        door = SimDoor(len(doors), name, (door_xy[0], round(door_y, 4), P.door_height_m / 2),
                       (0.0, float(side)), width, P.door_height_m)
        doors.append(door)
        plan = layout.plan if isinstance(layout, RoomLayout) else None
        rooms.append(SimRoom(name, place, door.id, side, n, layout.seed, plan))
        objects.extend(objs)
        fixtures.extend(fixs)
        (rx0, ry0), (rx1, ry1) = place.polygon_xy[0], place.polygon_xy[2]  # type: ignore[index]
        walls += _wall_boxes(rx0, ry0, rx1, ry1, half_t, P.wall_height_m,
                             [(0 if side == 1 else 2, door_xy[0], width, P.door_height_m)])
        corridor_doors.append((2 if side == 1 else 0, door_xy[0], width, P.door_height_m))
    walls += _wall_boxes(0.0, 0.0, length, Wc, half_t, P.wall_height_m, corridor_doors)
    return Apartment(seed, P, tuple(rooms), (0.0, 0.0, length, Wc), tuple(doors), tuple(objects),
                     tuple(fixtures), tuple(walls))
