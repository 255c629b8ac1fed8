"""Geometry of a rectangular room: walls, an occupancy list of boxes, and surfaces with lanes.

Room frame: corner (0, 0), x in [0, width], y in [0, length], z up. Walls, counter-clockwise:
0 south (y = 0), 1 east (x = width), 2 north (y = length), 3 west (x = 0). Along wall k the coordinate
``u`` runs counter-clockwise from the wall's start corner; ``dist`` is the distance into the room.
An object against wall k has yaw ``WALL_YAW[k]``: local x along the wall, front (local +y) into the room.

Occupancy is a list of axis-aligned 3-D boxes ``(x0, y0, z0, x1, y1, z1)``: solid ones (furniture, wall
items, the head room kept above a desk) and keep-out zones (:class:`KeepOut`: the room a chair needs, a
walkway, a door's swing). A solid box may intersect nothing; keep-out zones may share floor with each
other (a chair pulled out into a walkway) but not with solids. Candidate spots are tested in batches.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

__all__ = [
    "WALL_YAW",
    "Box",
    "IntervalSet",
    "KeepOut",
    "RoomGeometry",
    "Surface",
    "box_at",
    "footprint_half_extents",
    "keep_out",
]

Box = tuple[float, float, float, float, float, float]


class KeepOut(tuple):
    """A box of free floor to keep clear of solids (it may overlap other keep-out zones)."""

    __slots__ = ()


def keep_out(box: Box) -> Box:
    """Mark ``box`` as a keep-out zone."""
    return KeepOut(box)

WALL_YAW = (0.0, math.pi / 2, math.pi, -math.pi / 2)
_EPS = 1e-6


def footprint_half_extents(w: float, d: float, yaw: float) -> tuple[float, float]:
    """Half extents along x and y of a w x d rectangle turned by ``yaw``."""
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    return c * w / 2 + s * d / 2, s * w / 2 + c * d / 2


def box_at(x: float, y: float, z0: float, w: float, d: float, h: float, yaw: float) -> Box:
    """The axis-aligned box of an object centred at (x, y), bottom at z0, size (w, d, h), turned by yaw."""
    ex, ey = footprint_half_extents(w, d, yaw)
    return (x - ex, y - ey, z0, x + ex, y + ey, z0 + h)


class IntervalSet:
    """Occupied intervals of [lo, hi]; finds free stretches for new ones."""

    def __init__(self, lo: float, hi: float) -> None:
        self.lo, self.hi = lo, hi
        self.taken: list[tuple[float, float]] = []

    def free(self, a: float, b: float) -> bool:
        if a < self.lo - _EPS or b > self.hi + _EPS:
            return False
        return all(b <= t0 + _EPS or a >= t1 - _EPS for t0, t1 in self.taken)

    def take(self, a: float, b: float) -> None:
        self.taken.append((a, b))
        self.taken.sort()

    def gaps(self) -> list[tuple[float, float]]:
        out, cur = [], self.lo
        for t0, t1 in self.taken:
            if t0 > cur:
                out.append((cur, t0))
            cur = max(cur, t1)
        if self.hi > cur:
            out.append((cur, self.hi))
        return out

    def pick(self, length: float, rng: np.random.Generator, margin: float = 0.0) -> float | None:
        """Start of a free stretch of ``length`` (plus ``margin`` each side), uniformly among all such starts."""
        need = length + 2 * margin
        slack = [(a, b - a - need) for a, b in self.gaps() if b - a >= need - _EPS]
        if not slack:
            return None
        weights = np.array([max(s, 0.0) + 1e-3 for _, s in slack])
        i = int(rng.choice(len(slack), p=weights / weights.sum()))
        a, s = slack[i]
        return a + margin + float(rng.uniform(0.0, max(s, 0.0)))


class RoomGeometry:
    """A rectangular room with an occupancy list of boxes."""

    def __init__(self, width_m: float, length_m: float) -> None:
        self.width_m = float(width_m)
        self.length_m = float(length_m)
        self._boxes = np.zeros((0, 6))
        self._keepout = np.zeros(0, dtype=bool)

    # --- walls ---
    def wall_length(self, k: int) -> float:
        return self.width_m if k % 2 == 0 else self.length_m

    def wall_point(self, k: int, u: float, dist: float = 0.0) -> tuple[float, float]:
        W, D = self.width_m, self.length_m
        if k == 0:
            return (u, dist)
        if k == 1:
            return (W - dist, u)
        if k == 2:
            return (W - u, D - dist)
        return (dist, D - u)

    def wall_u(self, k: int, x: float, y: float) -> float:
        """The along-wall coordinate of the point of wall k nearest (x, y)."""
        W, D = self.width_m, self.length_m
        return (x, y, W - x, D - y)[k]

    def wall_dist(self, k: int, x: float, y: float) -> float:
        W, D = self.width_m, self.length_m
        return (y, W - x, D - y, x)[k]

    # --- occupancy ---
    def occupy(self, box: Box) -> None:
        self._boxes = np.vstack([self._boxes, np.asarray(box, dtype=float)[None, :]])
        self._keepout = np.append(self._keepout, isinstance(box, KeepOut))

    @property
    def boxes(self) -> np.ndarray:
        return self._boxes.copy()

    @property
    def keepout(self) -> np.ndarray:
        return self._keepout.copy()

    def free_mask(self, boxes: np.ndarray, margin: float = 0.0, keepout: np.ndarray | None = None) -> np.ndarray:
        """For K candidate boxes (K, 6): inside the room and clear (by ``margin`` in x and y) of every box.

        ``keepout`` (K,) marks candidates that are keep-out zones: they need only be clear of solids.
        """
        b = np.atleast_2d(np.asarray(boxes, dtype=float))
        inside = (
            (b[:, 0] >= -_EPS) & (b[:, 1] >= -_EPS) & (b[:, 3] <= self.width_m + _EPS)
            & (b[:, 4] <= self.length_m + _EPS)
        )
        if len(self._boxes) == 0:
            return inside
        o = self._boxes
        sep = (
            (b[:, None, 3] + margin <= o[None, :, 0] + _EPS) | (o[None, :, 3] + margin <= b[:, None, 0] + _EPS)
            | (b[:, None, 4] + margin <= o[None, :, 1] + _EPS) | (o[None, :, 4] + margin <= b[:, None, 1] + _EPS)
            | (b[:, None, 5] <= o[None, :, 2] + _EPS) | (o[None, :, 5] <= b[:, None, 2] + _EPS)
        )
        if keepout is not None:
            sep = sep | (np.asarray(keepout, dtype=bool)[:, None] & self._keepout[None, :])
        return inside & sep.all(axis=1)

    def is_free(self, box: Box, margin: float = 0.0) -> bool:
        return bool(self.free_mask(np.asarray(box)[None, :], margin, np.array([isinstance(box, KeepOut)]))[0])

    def first_free(self, candidates: list[list[Box]], margin: float = 0.0) -> int | None:
        """Index of the first candidate whose boxes are all free, or None."""
        if not candidates:
            return None
        n = len(candidates[0])
        flat = np.asarray([b for c in candidates for b in c], dtype=float).reshape(len(candidates), n, 6)
        kinds = np.array([isinstance(b, KeepOut) for c in candidates for b in c])
        ok = self.free_mask(flat.reshape(-1, 6), margin, kinds).reshape(len(candidates), n).all(axis=1)
        hits = np.flatnonzero(ok)
        return int(hits[0]) if len(hits) else None


class Surface:
    """A horizontal surface (desk top, counter, shelf board) with lanes along its length.

    Local frame: u along the surface (``length``), v across it (``depth``), v = +depth/2 is its front.
    Each lane is a band of v with its own occupied u-intervals.
    """

    def __init__(self, centre_xy: tuple[float, float], yaw: float, length: float, depth: float, z_top: float,
                 n_lanes: int = 1, lane_edges: Sequence[float] | None = None, margin_m: float = 0.02,
                 headroom_m: float = math.inf) -> None:
        """``lane_edges`` (v values from -depth/2 to depth/2) overrides ``n_lanes`` equal lanes;
        ``headroom_m`` is the free height above the surface (what stands on it, stacks included, is lower)."""
        self.centre_xy = centre_xy
        self.headroom_m = headroom_m
        self.yaw = yaw
        self.length = length
        self.depth = depth
        self.z_top = z_top
        edges = list(lane_edges) if lane_edges is not None else list(np.linspace(-depth / 2, depth / 2, n_lanes + 1))
        self.lanes = [(float(a), float(b), IntervalSet(-length / 2 + margin_m, length / 2 - margin_m))
                      for a, b in itertools.pairwise(edges)]

    def to_world(self, u: float, v: float) -> tuple[float, float]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.centre_xy[0] + c * u - s * v, self.centre_xy[1] + s * u + c * v)

    def block(self, u0: float, u1: float) -> None:
        """Mark [u0, u1] as taken in every lane (a sink basin, a hob)."""
        for _, _, lane in self.lanes:
            lane.take(u0, u1)

    def find_row(self, n: int, spacing: float, w: float, d: float, rng: np.random.Generator,
                 lanes: Sequence[int] | None = None, gap: float = 0.02) -> tuple[int, list[float], float] | None:
        """Find (without reserving) a row of n items, centres ``spacing`` apart: (lane, u centres, v) or None."""
        span = (n - 1) * spacing + w
        order = list(lanes) if lanes is not None else [int(i) for i in rng.permutation(len(self.lanes))]
        for i in order:
            v0, v1, lane = self.lanes[i]
            if v1 - v0 < d - _EPS:
                continue
            start = lane.pick(span, rng, margin=gap)
            if start is None:
                continue
            v = float(rng.uniform(v0 + d / 2, v1 - d / 2)) if v1 - v0 > d else (v0 + v1) / 2
            return i, [start + w / 2 + j * spacing for j in range(n)], v
        return None

    def take_row(self, lane: int, us: Sequence[float], w: float, gap: float = 0.02) -> None:
        """Reserve the row found by :meth:`find_row`."""
        self.lanes[lane][2].take(us[0] - w / 2 - gap, us[-1] + w / 2 + gap)

    def place_row(self, n: int, spacing: float, w: float, d: float, rng: np.random.Generator,
                  lanes: Sequence[int] | None = None, gap: float = 0.02) -> tuple[list[float], float] | None:
        """Find and reserve a row of n items; returns (u centres, v) or None."""
        got = self.find_row(n, spacing, w, d, rng, lanes, gap)
        if got is None:
            return None
        lane, us, v = got
        self.take_row(lane, us, w, gap)
        return us, v

    def place(self, w: float, d: float, rng: np.random.Generator, lanes: Sequence[int] | None = None,
              gap: float = 0.02) -> tuple[float, float] | None:
        """Reserve room for one item of footprint w x d (along u, v); returns its (u, v) or None."""
        got = self.place_row(1, 0.0, w, d, rng, lanes, gap)
        return None if got is None else (got[0][0], got[1])

    def place_item(self, size: tuple[float, float, float], rel_yaw: float, rng: np.random.Generator,
                   lanes: Sequence[int] | None = None, gap: float = 0.02) -> tuple[float, float] | None:
        """Reserve room for an item of ``size`` turned by ``rel_yaw`` against the surface; its (u, v) or None."""
        eu, ev = footprint_half_extents(size[0], size[1], rel_yaw)
        return self.place(2 * eu, 2 * ev, rng, lanes, gap)

    def place_at(self, u: float, w: float, d: float, lane: int, gap: float = 0.0) -> float | None:
        """Reserve an item centred at ``u`` in ``lane`` if that stretch is free; returns its v or None."""
        v0, v1, iv = self.lanes[lane]
        if v1 - v0 < d - _EPS or not iv.free(u - w / 2 - gap, u + w / 2 + gap):
            return None
        iv.take(u - w / 2 - gap, u + w / 2 + gap)
        return (v0 + v1) / 2
