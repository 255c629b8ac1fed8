"""An occupancy grid of the apartment for the robot's base: obstacles, clearance, and shortest paths.

Cells of ``DriveParams.grid_m`` cover the walls' bounding box. An obstacle is every wall box, every door
frame jamb, and the footprint (turned rectangle) of every fixture and object whose bottom lies below
``ROBOT_TOP_M`` (what the base or its mast would hit; wall items above it and things on tables do not
add anything). ``clearance_m`` is the distance from a cell centre to the nearest obstacle cell (exact
Euclidean distance transform); the robot's centre may stand where the clearance exceeds
``robot_radius_m + clearance_m`` (``free``). Shortest paths are Dijkstra on the 8-connected free cells
(scipy.sparse.csgraph), restricted to a window; a small cost for low clearance keeps paths off the
furniture.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from ...errors import SimulationError
from .floorplan import Apartment
from .mjcf import DOOR_FRAME_M
from .params import DriveParams

__all__ = ["ROBOT_TOP_M", "Grid", "PathWindow", "occupancy_grid"]

ROBOT_TOP_M = 1.4
CLEARANCE_COST = 0.5  # extra cost per metre of path, per metre of missing clearance below 2x the need


@dataclass(frozen=True)
class Grid:
    """Cells (row = y, column = x) with origin at the centre of cell (0, 0)."""

    origin_xy: tuple[float, float]
    cell_m: float
    obstacle: np.ndarray  # bool (H, W)
    clearance_m: np.ndarray  # float (H, W)
    need_m: float  # the clearance the robot's centre needs

    @property
    def free(self) -> np.ndarray:
        return self.clearance_m > self.need_m

    def cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell holding (x, y), clipped to the grid."""
        H, W = self.obstacle.shape
        c = round((x - self.origin_xy[0]) / self.cell_m)
        r = round((y - self.origin_xy[1]) / self.cell_m)
        return (min(max(r, 0), H - 1), min(max(c, 0), W - 1))

    def xy(self, r: int, c: int) -> tuple[float, float]:
        return (self.origin_xy[0] + c * self.cell_m, self.origin_xy[1] + r * self.cell_m)

    def clearance_at(self, x: float, y: float) -> float:
        r, c = self.cell(x, y)
        return float(self.clearance_m[r, c])

    def segment_free(self, a: Sequence[float], b: Sequence[float], need_m: float | None = None) -> bool:
        """Whether every point of the segment a-b has more clearance than ``need_m`` (default: the robot's)."""
        need = self.need_m if need_m is None else need_m
        n = max(2, math.ceil(math.dist(a, b) / (self.cell_m / 2)) + 1)
        xs = np.linspace(a[0], b[0], n)
        ys = np.linspace(a[1], b[1], n)
        H, W = self.obstacle.shape
        cols = np.clip(np.rint((xs - self.origin_xy[0]) / self.cell_m).astype(int), 0, W - 1)
        rows = np.clip(np.rint((ys - self.origin_xy[1]) / self.cell_m).astype(int), 0, H - 1)
        return bool(np.all(self.clearance_m[rows, cols] > need))

    def window(self, x0: float, y0: float, x1: float, y1: float) -> PathWindow:
        return PathWindow(self, x0, y0, x1, y1)


def _rasterise_rect(mask: np.ndarray, grid_origin: tuple[float, float], cell: float, cx: float, cy: float,
                    w: float, d: float, yaw: float) -> None:
    """Mark the cells whose centres lie in the turned w x d rectangle centred at (cx, cy)."""
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    ex, ey = c * w / 2 + s * d / 2, s * w / 2 + c * d / 2
    H, W = mask.shape
    c0 = max(0, math.floor((cx - ex - grid_origin[0]) / cell))
    c1 = min(W - 1, math.ceil((cx + ex - grid_origin[0]) / cell))
    r0 = max(0, math.floor((cy - ey - grid_origin[1]) / cell))
    r1 = min(H - 1, math.ceil((cy + ey - grid_origin[1]) / cell))
    if c1 < c0 or r1 < r0:
        return
    xs = grid_origin[0] + np.arange(c0, c1 + 1) * cell - cx
    ys = grid_origin[1] + np.arange(r0, r1 + 1) * cell - cy
    X, Y = np.meshgrid(xs, ys)
    cy_, sy_ = math.cos(yaw), math.sin(yaw)
    u = cy_ * X + sy_ * Y
    v = -sy_ * X + cy_ * Y
    inside = (np.abs(u) <= w / 2 + 1e-9) & (np.abs(v) <= d / 2 + 1e-9)
    mask[r0:r1 + 1, c0:c1 + 1] |= inside


def occupancy_grid(apartment: Apartment, drive: DriveParams | None = None) -> Grid:
    """The apartment's occupancy grid for the robot of ``drive``."""
    D = drive or DriveParams()
    cell = D.grid_m
    x0, y0, x1, y1 = apartment.bounds_xy
    origin = (x0, y0)
    W = math.ceil((x1 - x0) / cell) + 1
    H = math.ceil((y1 - y0) / cell) + 1
    obstacle = np.zeros((H, W), dtype=bool)
    for bx0, by0, bz0, bx1, by1, _bz1 in apartment.walls:
        if bz0 < ROBOT_TOP_M:
            _rasterise_rect(obstacle, origin, cell, (bx0 + bx1) / 2, (by0 + by1) / 2, bx1 - bx0, by1 - by0, 0.0)
    t = apartment.params.wall_thickness_m
    for d in apartment.doors:
        for sx in (-1, 1):
            jx = d.position[0] + sx * (d.width_m / 2 - DOOR_FRAME_M / 2)
            _rasterise_rect(obstacle, origin, cell, jx, d.position[1], DOOR_FRAME_M, t + 0.02, 0.0)
    for f in apartment.fixtures:
        if f.position[2] - f.size_m[2] / 2 < ROBOT_TOP_M:
            _rasterise_rect(obstacle, origin, cell, f.position[0], f.position[1], f.size_m[0], f.size_m[1], f.yaw_rad)
    for o in apartment.objects:
        if o.bottom_z < ROBOT_TOP_M:
            _rasterise_rect(obstacle, origin, cell, o.position[0], o.position[1], o.size_m[0], o.size_m[1], o.yaw_rad)
    clearance = ndimage.distance_transform_edt(~obstacle) * cell
    return Grid(origin, cell, obstacle, clearance.astype(np.float64), D.robot_radius_m + D.clearance_m)


class PathWindow:
    """Shortest paths over the free cells of a rectangular window of the grid (one sparse graph)."""

    def __init__(self, grid: Grid, x0: float, y0: float, x1: float, y1: float) -> None:
        self.grid = grid
        r0, c0 = grid.cell(x0, y0)
        r1, c1 = grid.cell(x1, y1)
        self.r0, self.c0 = r0, c0
        free = grid.free[r0:r1 + 1, c0:c1 + 1]
        clear = grid.clearance_m[r0:r1 + 1, c0:c1 + 1]
        self.shape = free.shape
        h, w = free.shape
        idx = np.arange(h * w).reshape(h, w)
        need = grid.need_m
        penalty = CLEARANCE_COST * np.clip(2 * need - clear, 0.0, None)
        rows, cols, costs = [], [], []
        for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
            a = free[max(0, -dr):h - max(0, dr), max(0, -dc):w - max(0, dc)]
            ra, rb = max(0, -dr), h - max(0, dr)
            ca, cb = max(0, -dc), w - max(0, dc)
            b_free = free[ra + dr:rb + dr, ca + dc:cb + dc]
            ok = a & b_free
            if dr and dc:  # a diagonal step needs both side cells free (no cutting corners)
                ok &= free[ra + dr:rb + dr, ca:cb] & free[ra:rb, ca + dc:cb + dc]
            ia = idx[ra:rb, ca:cb][ok]
            ib = idx[ra + dr:rb + dr, ca + dc:cb + dc][ok]
            step = grid.cell_m * math.hypot(dr, dc)
            pa = penalty[ra:rb, ca:cb][ok]
            pb = penalty[ra + dr:rb + dr, ca + dc:cb + dc][ok]
            cost = step * (1.0 + 0.5 * (pa + pb))
            rows += [ia, ib]
            cols += [ib, ia]
            costs += [cost, cost]
        n = h * w
        if rows:
            self.graph = csr_matrix((np.concatenate(costs), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
        else:  # pragma: no cover - a window without free cells
            self.graph = csr_matrix((n, n))
        self.free = free

    def node(self, x: float, y: float) -> int:
        r, c = self.grid.cell(x, y)
        r, c = r - self.r0, c - self.c0
        h, w = self.shape
        if not (0 <= r < h and 0 <= c < w) or not self.free[r, c]:
            raise SimulationError(f"point ({x:.2f}, {y:.2f}) is not free space of the path window")
        return r * w + c

    def node_xy(self, node: int) -> tuple[float, float]:
        w = self.shape[1]
        return self.grid.xy(self.r0 + node // w, self.c0 + node % w)

    def distances(self, x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
        """(path length to every node (inf: unreachable), predecessors) from (x, y)."""
        dist, pred = dijkstra(self.graph, directed=False, indices=self.node(x, y), return_predecessors=True)
        return dist, pred

    def path(self, dist: np.ndarray, pred: np.ndarray, goal_xy: tuple[float, float]) -> list[tuple[float, float]]:
        """Cell centres from the source of ``distances`` to ``goal_xy`` (SimulationError if unreachable)."""
        node = self.node(*goal_xy)
        if not math.isfinite(float(dist[node])):
            raise SimulationError(f"no free path to ({goal_xy[0]:.2f}, {goal_xy[1]:.2f})")
        out = []
        while node >= 0:
            out.append(self.node_xy(node))
            node = int(pred[node])
        out.reverse()
        return out

    def shortcut(self, cells: list[tuple[float, float]]) -> list[tuple[float, float]]:
        """Fewer waypoints: from each kept point, jump to the farthest later point in free line of sight."""
        if len(cells) <= 2:
            return list(cells)
        out = [cells[0]]
        i = 0
        while i < len(cells) - 1:
            j = len(cells) - 1
            while j > i + 1 and not self.grid.segment_free(cells[i], cells[j]):
                j -= 1
            out.append(cells[j])
            i = j
        return out
