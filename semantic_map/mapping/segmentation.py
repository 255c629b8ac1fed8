"""Place segmentation: which room (place) an object is in.

Two sources, the caller's choice (with neither, the whole map is place 0):

* Room polygons (:class:`PolygonSegmentation`): place i is polygon i (xy, map frame). A point inside or on
  the outline of a polygon belongs to the first such polygon; a point outside every polygon goes to the
  polygon whose outline is nearest.

* Door crossings (:class:`DoorSegmentation`): doors are detections (fused like objects); the robot's path
  comes from poses. The robot *passes* a door when its path enters the disc of radius
  ``door_half_width_m`` around the door's fused centre (xy) and leaves it again. A door's orientation is
  not observable from a point detection, so it is taken from the first pass itself: the door normal is
  the direction from where the robot entered the disc to where it left it. A pass is a *crossing* when its
  entry and exit points lie on opposite sides of the door (signs of normal·(p − door)); the first pass is
  thus always a crossing, and a later pass that turns back inside the doorway is not.
  Places are the classes of a union-find over region keys: the start region, and one key per (door,
  side). Crossing door d from side a to side b says "the region the robot was in is side a of d" (a
  union, which merges two places when they prove to be one room) and moves the robot to side b of d
  (a new place the first time). So revisits map to the same place. Limitation: a room entered for the
  first time through a second door is a new place until the robot leaves it through a door it knows.
  Poses and door detections are processed in call order against the doors known at that moment.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from ..errors import InputError
from ..records import Vec3
from .fusion import InstanceFuser, Track
from .params import MapParams
from .spatial_index import SpatialHash

__all__ = ["Crossing", "Door", "DoorPass", "DoorSegmentation", "PolygonSegmentation", "point_in_polygon"]

XY = tuple[float, float]

_MAX_CELLS_PER_POLYGON = 4096


# --------------------------------------------------------------------------------------------- polygons
def point_in_polygon(x: float, y: float, polygon: Sequence[XY]) -> bool:
    """Even-odd rule; a point on the outline counts as inside."""
    inside = False
    n = len(polygon)
    for k in range(n):
        x1, y1 = polygon[k]
        x2, y2 = polygon[(k + 1) % n]
        if _segment_distance2(x, y, x1, y1, x2, y2) == 0.0:
            return True
        if (y1 > y) != (y2 > y):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
            if x < xc:
                inside = not inside
    return inside


def _segment_distance2(px: float, py: float, x1: float, y1: float, x2: float, y2: float) -> float:
    dx, dy = x2 - x1, y2 - y1
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 == 0.0 else max(0.0, min(1.0, ((px - x1) * dx + (py - y1) * dy) / L2))
    ex, ey = x1 + t * dx - px, y1 + t * dy - py
    return ex * ex + ey * ey


class PolygonSegmentation:
    """Places given as room outlines (xy polygons, map frame, metres); place id = polygon index."""

    def __init__(self, polygons: Sequence[Sequence[Sequence[float]]]) -> None:
        if isinstance(polygons, str) or len(polygons) == 0:
            raise InputError(f"room_polygons must be a non-empty list of polygons, got {polygons!r}")
        self.polygons: tuple[tuple[XY, ...], ...] = tuple(
            self._check(i, poly) for i, poly in enumerate(polygons)
        )
        self._bbox = [
            (min(p[0] for p in poly), min(p[1] for p in poly), max(p[0] for p in poly), max(p[1] for p in poly))
            for poly in self.polygons
        ]
        # A uniform grid over the polygons' bounding boxes (cell = median box extent), so that locating a
        # point reads one cell instead of testing every room.
        extents = sorted(max(b[2] - b[0], b[3] - b[1]) for b in self._bbox)
        self._cell = max(extents[len(extents) // 2], 1e-6)
        self._grid: dict[tuple[int, int], list[int]] = {}
        self._big: list[int] = []  # polygons spanning too many cells are tested for every point
        c = self._cell
        for i, (x0, y0, x1, y1) in enumerate(self._bbox):
            ix0, ix1, iy0, iy1 = math.floor(x0 / c), math.floor(x1 / c), math.floor(y0 / c), math.floor(y1 / c)
            if (ix1 - ix0 + 1) * (iy1 - iy0 + 1) > _MAX_CELLS_PER_POLYGON:
                self._big.append(i)
                continue
            for ix in range(ix0, ix1 + 1):
                for iy in range(iy0, iy1 + 1):
                    self._grid.setdefault((ix, iy), []).append(i)

    @staticmethod
    def _check(i: int, poly: Sequence[Sequence[float]]) -> tuple[XY, ...]:
        try:
            pts = tuple((float(p[0]), float(p[1])) for p in poly)
            if any(len(p) != 2 for p in poly):
                raise ValueError
        except (TypeError, ValueError, IndexError) as exc:
            raise InputError(f"room polygon {i} must be a list of (x, y) vertices, got {poly!r}") from exc
        if len(pts) < 3 or not all(math.isfinite(v) for p in pts for v in p):
            raise InputError(f"room polygon {i} needs at least 3 finite (x, y) vertices, got {pts!r}")
        return pts

    @property
    def place_ids(self) -> list[int]:
        return list(range(len(self.polygons)))

    def place_of(self, x: float, y: float) -> int:
        """The first polygon holding (x, y) (outline included), else the one with the nearest outline."""
        cands = self._grid.get((math.floor(x / self._cell), math.floor(y / self._cell)), [])
        for i in sorted(cands + self._big) if self._big else cands:
            x0, y0, x1, y1 = self._bbox[i]
            if x0 <= x <= x1 and y0 <= y <= y1 and point_in_polygon(x, y, self.polygons[i]):
                return i
        # Outside every polygon: the nearest outline. Polygons whose boxes miss the 3x3 cells around the
        # point are at least one cell away, so a nearer one in the block settles it without a scan.
        ix, iy = math.floor(x / self._cell), math.floor(y / self._cell)
        block = {i for dx in (-1, 0, 1) for dy in (-1, 0, 1) for i in self._grid.get((ix + dx, iy + dy), ())}
        best, best_d2 = self._nearest_outline(x, y, sorted(block.union(self._big)))
        if best is not None and best_d2 < self._cell * self._cell:
            return best
        best, _ = self._nearest_outline(x, y, range(len(self.polygons)))
        assert best is not None
        return best

    def _nearest_outline(self, x: float, y: float, candidates: Iterable[int]) -> tuple[int | None, float]:
        best, best_d2 = None, math.inf
        for i in candidates:
            poly = self.polygons[i]
            n = len(poly)
            d2 = min(_segment_distance2(x, y, *poly[k], *poly[(k + 1) % n]) for k in range(n))
            if d2 < best_d2:
                best, best_d2 = i, d2
        return best, best_d2


# --------------------------------------------------------------------------------------------- doors
@dataclass(frozen=True, slots=True)
class Door:
    """A fused door; ``normal_xy`` is its crossing direction, known once the robot has passed it."""

    id: int
    label: str
    position: Vec3
    sightings: int
    normal_xy: XY | None


@dataclass(slots=True)
class DoorPass:
    """Traversal state of one door: its normal once known, and where the robot entered its disc (xy)
    while the robot is inside it (None otherwise)."""

    normal: XY | None = None
    entry: XY | None = None


@dataclass(frozen=True, slots=True)
class Crossing:
    door: int
    stamp: float
    from_place: int
    to_place: int


START_REGION = 0


def side_key(door: int, side: int) -> int:
    """Union-find key of one side (+1 / -1) of a door; key 0 is the start region."""
    return 1 + 2 * door + (1 if side > 0 else 0)


class DoorSegmentation:
    """Places from door crossings: ``add_door`` fuses door detections, ``add_pose`` follows the robot."""

    def __init__(self, params: MapParams | None = None) -> None:
        self.params = params if params is not None else MapParams()
        self.half_width_m = self.params.door_half_width_m
        self.fuser = InstanceFuser(self.params)
        self._xy = SpatialHash(self.half_width_m)
        self.passes: dict[int, DoorPass] = {}
        self.parent: dict[int, int] = {START_REGION: START_REGION}
        self.place_of_root: dict[int, int] = {START_REGION: 0}
        self.next_place = 1
        self.current = START_REGION
        self.last_xy: XY | None = None
        self.crossings: list[Crossing] = []

    # -------------------------------------------------------------------- union-find (no path compression:
    # queries must not change the serialised state)
    def find(self, key: int) -> int:
        parent = self.parent
        if key not in parent:
            return key
        while parent[key] != key:
            key = parent[key]
        return key

    def _union(self, a: int, b: int) -> list[tuple[int, int]]:
        ra, rb = self.find(a), self.find(b)
        self.parent.setdefault(ra, ra)
        self.parent.setdefault(rb, rb)
        if ra == rb:
            return []
        root, other = min(ra, rb), max(ra, rb)
        self.parent[other] = root
        p_other = self.place_of_root.pop(other, None)
        p_root = self.place_of_root.get(root)
        if p_other is None:
            return []
        if p_root is None:
            self.place_of_root[root] = p_other
            return []
        keep, drop = min(p_root, p_other), max(p_root, p_other)
        self.place_of_root[root] = keep
        return [(drop, keep)]

    @property
    def current_place(self) -> int:
        return self.place_of_root[self.find(self.current)]

    @property
    def place_ids(self) -> list[int]:
        return sorted(self.place_of_root.values())

    # -------------------------------------------------------------------- doors
    def add_door(
        self, label: str, x: float, y: float, z: float, score: float = 1.0, stamp: float = 0.0,
        covariance_m2: tuple[float, ...] | None = None,
    ) -> int:  # fmt: skip
        track, created = self.fuser.fuse(label, x, y, z, score, stamp, covariance_m2)
        if created:
            self._xy.insert(track.id, track.x, track.y, 0.0)
            self.passes[track.id] = DoorPass()
        else:
            self._xy.move(track.id, track.x, track.y, 0.0)
        return track.id

    def restore_door(self, track: Track, state: DoorPass) -> None:
        self.fuser.restore(track)
        self._xy.insert(track.id, track.x, track.y, 0.0)
        self.passes[track.id] = state

    def doors(self) -> tuple[Door, ...]:
        return tuple(
            Door(t.id, t.label, t.position, t.sightings, self.passes[t.id].normal)
            for t in sorted(self.fuser.tracks.values(), key=lambda t: t.id)
        )

    # -------------------------------------------------------------------- the robot's path
    def add_pose(self, stamp: float, x: float, y: float) -> list[tuple[int, int]]:
        """Follow the robot to (x, y); returns the place merges (old id, new id) this step caused."""
        prev = self.last_xy
        self.last_xy = (x, y)
        if prev is None or not self.passes:
            return []
        hw = self.half_width_m
        x0, y0 = prev
        near = set(
            self._xy.in_box((min(x0, x) - hw, min(y0, y) - hw, 0.0), (max(x0, x) + hw, max(y0, y) + hw, 0.0))
        )
        near.update(d for d, p in self.passes.items() if p.entry is not None)
        dx, dy = x - x0, y - y0
        L2 = dx * dx + dy * dy
        done: list[tuple[float, int]] = []
        for door in sorted(near):
            cx, cy, _ = self._xy.position(door)
            t = 0.0 if L2 == 0.0 else max(0.0, min(1.0, ((cx - x0) * dx + (cy - y0) * dy) / L2))
            ex, ey = x0 + t * dx - cx, y0 + t * dy - cy
            touches = ex * ex + ey * ey <= hw * hw
            inside_end = (x - cx) ** 2 + (y - cy) ** 2 <= hw * hw
            state = self.passes[door]
            if state.entry is None:
                if not touches:
                    continue
                state.entry = (x0, y0)
            if not inside_end:
                done.append((t, door))
        merges: list[tuple[int, int]] = []
        for _, door in sorted(done):
            merges.extend(self._complete_pass(door, stamp, (x, y)))
        return merges

    def _complete_pass(self, door: int, stamp: float, exit_xy: XY) -> list[tuple[int, int]]:
        state = self.passes[door]
        entry = state.entry
        state.entry = None
        assert entry is not None
        if state.normal is None:
            dx, dy = exit_xy[0] - entry[0], exit_xy[1] - entry[1]
            norm = math.hypot(dx, dy)
            if norm < 1e-9:
                return []
            state.normal = (dx / norm, dy / norm)
        cx, cy, _ = self._xy.position(door)
        nx, ny = state.normal
        s_entry = nx * (entry[0] - cx) + ny * (entry[1] - cy)
        s_exit = nx * (exit_xy[0] - cx) + ny * (exit_xy[1] - cy)
        if not (s_entry * s_exit < 0.0):
            return []
        side_from = 1 if s_entry > 0.0 else -1
        from_place = self.current_place
        merges = self._union(self.current, side_key(door, side_from))
        to_key = side_key(door, -side_from)
        root = self.find(to_key)
        self.parent.setdefault(root, root)
        if root not in self.place_of_root:
            self.place_of_root[root] = self.next_place
            self.next_place += 1
        self.current = root
        from_place = next((new for old, new in merges if old == from_place), from_place)
        self.crossings.append(Crossing(door, stamp, from_place, self.place_of_root[root]))
        return merges
