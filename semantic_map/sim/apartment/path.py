"""The exploration path: along the corridor, through every door, a tour of viewpoints in each room, back.

The robot starts at the corridor's west end looking east and drives its centre line. At each door (in
order of x) it stops opposite the door, turns to face it, drives straight through to ``enter_m`` inside
(less where furniture stands closer), tours the room's viewpoints, returns to that point and drives out
the same way. Viewpoints: the room floor is divided into a lattice of about ``viewpoint_spacing_m``
cells; each lattice point moves to the reachable free cell near it with the most clearance; the tour
visits them greedily, nearest (by path length) first, and turns a full circle at each. Viewpoints keep
``door_open_radius_m + VIEW_BEYOND_DOOR_M`` from the door (the detector pauses near open doors); a room
too crammed for that gets one viewpoint, the reachable cell farthest from its door. Paths between
points are Dijkstra paths on the occupancy grid, shortened to straight free segments, so the whole path
keeps ``robot_radius_m + clearance_m`` from every obstacle (checked again when the trajectory is built).

Timing: the robot turns in place (``yaw_rate_rps``) towards the next waypoint, then drives to it
(``speed_mps``); the :class:`~semantic_map.sim.mobile_base.Trajectory` interpolates linearly, yaw unwrapped.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ...errors import SimulationError
from ..mobile_base import Trajectory
from .floorplan import Apartment, SimRoom
from .occupancy import Grid, PathWindow, occupancy_grid
from .params import DriveParams

__all__ = ["Route", "plan_route"]

XY = tuple[float, float]
VIEW_BEYOND_DOOR_M = 0.3  # viewpoints keep this much more than door_open_radius_m from the door


@dataclass(frozen=True)
class Route:
    """The planned path: waypoints, where the robot spins, the viewpoints per room, and its timing."""

    waypoints: tuple[XY, ...]
    spin_at: frozenset[int]
    viewpoints: dict[str, tuple[XY, ...]]
    trajectory: Trajectory


def _entry(grid: Grid, room: SimRoom, apartment: Apartment, drive: DriveParams) -> tuple[XY, XY]:
    """(the corridor point opposite the door, the point straight inside the room)."""
    d = apartment.doors[room.door]
    cx = d.position[0]
    corridor_pt = (cx, apartment.corridor_xy[1] + (apartment.corridor_xy[3] - apartment.corridor_xy[1]) / 2)
    if not grid.free[grid.cell(*corridor_pt)]:
        raise SimulationError(f"the corridor in front of the door of {room.name} is blocked")
    nx, ny = d.normal_xy
    s = drive.enter_m
    while s >= 0.5:
        inside = grid.xy(*grid.cell(cx + nx * s, d.position[1] + ny * s))  # a cell centre, as paths use
        if grid.segment_free(corridor_pt, inside):
            return corridor_pt, inside
        s -= grid.cell_m
    raise SimulationError(f"the robot cannot pass the door of {room.name} (seed {apartment.seed})")


def _viewpoints(window: PathWindow, dist: np.ndarray, room: SimRoom, door_xy: XY, drive: DriveParams) -> list[XY]:
    x0, y0, x1, y1 = room.bounds_xy
    sp = drive.viewpoint_spacing_m
    nx, ny = max(1, round((x1 - x0) / sp)), max(1, round((y1 - y0) / sp))
    h, w = window.shape
    nodes = np.arange(h * w)
    reach = np.isfinite(dist)
    if not reach.any():  # pragma: no cover - the entry point itself is reachable
        return []
    rr = window.r0 + nodes // w
    cc = window.c0 + nodes % w
    g = window.grid
    px = g.origin_xy[0] + cc * g.cell_m
    py = g.origin_xy[1] + rr * g.cell_m
    clear = np.minimum(g.clearance_m[rr, cc], 1.0)
    inside = reach & (px > x0) & (px < x1) & (py > y0) & (py < y1)
    from_door = np.hypot(px - door_xy[0], py - door_xy[1])
    far = inside & (from_door >= drive.door_open_radius_m + VIEW_BEYOND_DOOR_M)
    if not far.any():  # a crammed room: the reachable cell farthest from the door
        k = int(np.argmax(np.where(inside, from_door, -np.inf)))
        return [(float(px[k]), float(py[k]))] if inside.any() else []
    inside = far
    out: list[XY] = []
    for i in range(nx):
        for j in range(ny):
            lx, ly = x0 + (i + 0.5) * (x1 - x0) / nx, y0 + (j + 0.5) * (y1 - y0) / ny
            near = inside & (np.hypot(px - lx, py - ly) < sp / 2)
            if not near.any():
                continue
            score = np.where(near, clear - 0.3 * np.hypot(px - lx, py - ly), -np.inf)
            k = int(np.argmax(score))
            p = (float(px[k]), float(py[k]))
            if all(math.dist(p, q) > sp / 2 for q in out):
                out.append(p)
    if not out and inside.any():
        k = int(np.argmax(np.where(inside, clear, -np.inf)))
        out.append((float(px[k]), float(py[k])))
    return out


def _room_tour(grid: Grid, apartment: Apartment, room: SimRoom, drive: DriveParams
               ) -> tuple[list[XY], list[int], tuple[XY, ...]]:
    """Waypoints from the corridor point back to it, the indices (in that list) of the spins, viewpoints."""
    corridor_pt, inside = _entry(grid, room, apartment, drive)
    x0, y0, x1, y1 = room.bounds_xy
    window = grid.window(x0, y0, x1, y1)
    dist, pred = window.distances(*inside)
    door = apartment.doors[room.door]
    views = _viewpoints(window, dist, room, (door.position[0], door.position[1]), drive)
    pts: list[XY] = [corridor_pt, inside]
    spins: list[int] = []
    here, here_dist, here_pred = inside, dist, pred
    todo = list(views)
    while todo:
        k = int(np.argmin([here_dist[window.node(*v)] for v in todo]))
        v = todo.pop(k)
        leg = window.shortcut(window.path(here_dist, here_pred, v))
        pts.extend(leg[1:])
        pts[-1] = v
        spins.append(len(pts) - 1)
        here = v
        here_dist, here_pred = window.distances(*here)
    back = window.shortcut(window.path(here_dist, here_pred, inside))
    pts.extend(back[1:])
    pts[-1] = inside
    pts.append(corridor_pt)
    return pts, spins, tuple(views)


def _timing(waypoints: list[XY], spins: set[int], drive: DriveParams) -> Trajectory:
    t, s = 0.0, 0.0
    x, y = waypoints[0]
    nxt = next((p for p in waypoints[1:] if math.dist(p, (x, y)) > 1e-9), (x + 1.0, y))
    yaw = math.atan2(nxt[1] - y, nxt[0] - x)
    keys = [(t, x, y, yaw, s)]

    def turn_by(d: float) -> None:
        nonlocal t, yaw
        if abs(d) > 1e-9:
            t += abs(d) / drive.yaw_rate_rps
            yaw += d
            keys.append((t, x, y, yaw, s))

    for i, (px, py) in enumerate(waypoints):
        if i > 0:
            L = math.hypot(px - x, py - y)
            if L > 1e-9:
                target = math.atan2(py - y, px - x)
                turn_by((target - yaw + math.pi) % (2 * math.pi) - math.pi)
                t += L / drive.speed_mps
                s += L
                x, y = px, py
                keys.append((t, x, y, yaw, s))
        if i in spins:
            turn_by(2 * math.pi)
    return Trajectory.from_keys(keys)


def plan_route(apartment: Apartment, drive: DriveParams | None = None, grid: Grid | None = None) -> Route:
    """The exploration route through every room of ``apartment`` (deterministic)."""
    D = drive or DriveParams()
    g = grid if grid is not None else occupancy_grid(apartment, D)
    cx0, cy0, cx1, cy1 = apartment.corridor_xy
    yc = (cy0 + cy1) / 2
    start = (cx0 + min(0.5, (cx1 - cx0) / 4), yc)
    end = (cx1 - min(0.5, (cx1 - cx0) / 4), yc)
    pts: list[XY] = [start]
    spins: set[int] = set()
    views: dict[str, tuple[XY, ...]] = {}
    for room in sorted(apartment.rooms, key=lambda r: (apartment.doors[r.door].position[0], r.name)):
        tour, tour_spins, vps = _room_tour(g, apartment, room, D)
        base = len(pts)
        pts.extend(tour)
        spins.update(base + k for k in tour_spins)
        views[room.name] = vps
    pts.append(end)
    for a, b in itertools.pairwise(pts):
        if not g.segment_free(a, b):
            raise SimulationError(f"planned segment ({a[0]:.2f}, {a[1]:.2f}) -> ({b[0]:.2f}, {b[1]:.2f}) is not free "
                                  f"(seed {apartment.seed}); this is a bug of the planner")
    return Route(tuple(pts), frozenset(spins), views, _timing(pts, spins, D))
