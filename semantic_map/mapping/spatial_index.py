"""A uniform spatial hash of 3-D points for fixed-radius neighbour queries (never a scan of all items).

The grid's cell edge is a little over twice the query radius, so the ball of radius r around a query
point overlaps at most the 2x2x2 block of cells on the point's side of its cell's midplanes: a query
reads 8 dictionary cells. Items are small integers (object, group or door ids); the index keeps each
item's position so that queries return exact distances.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping

from ..errors import InputError

__all__ = ["SpatialHash"]

# The cell is (2 + margin)·r so that floating-point rounding of p/cell can never push a point that
# lies exactly at distance r into a cell outside the 2x2x2 block.
_CELL_MARGIN = 1e-6

Cell = tuple[int, int, int]


class SpatialHash:
    """Points keyed by integer id in a hash of cubic cells; ``within(p)`` finds the items within ``radius_m``."""

    __slots__ = ("_cell_of", "_cells", "_inv_cell", "_pos", "radius_m")

    def __init__(self, radius_m: float) -> None:
        radius_m = float(radius_m)
        if not (math.isfinite(radius_m) and radius_m > 0.0):
            raise InputError(f"SpatialHash radius_m must be a finite number > 0, got {radius_m!r}")
        self.radius_m = radius_m
        self._inv_cell = 1.0 / ((2.0 + _CELL_MARGIN) * radius_m)
        self._cells: dict[Cell, list[int]] = {}
        self._cell_of: dict[int, Cell] = {}
        self._pos: dict[int, tuple[float, float, float]] = {}

    def __len__(self) -> int:
        return len(self._pos)

    def __contains__(self, item: int) -> bool:
        return item in self._pos

    def __iter__(self) -> Iterator[int]:
        return iter(self._pos)

    def position(self, item: int) -> tuple[float, float, float]:
        return self._pos[item]

    def positions(self) -> Mapping[int, tuple[float, float, float]]:
        """Every item's position by id (the index's own mapping, live: read it, never write it; for loops
        that look up many items)."""
        return self._pos

    def _cell(self, x: float, y: float, z: float) -> Cell:
        inv = self._inv_cell
        return (math.floor(x * inv), math.floor(y * inv), math.floor(z * inv))

    def insert(self, item: int, x: float, y: float, z: float) -> None:
        if item in self._pos:
            raise InputError(f"SpatialHash: item {item} is already indexed; use move()")
        cell = self._cell(x, y, z)
        self._pos[item] = (x, y, z)
        self._cell_of[item] = cell
        bucket = self._cells.get(cell)
        if bucket is None:
            self._cells[cell] = [item]
        else:
            bucket.append(item)

    def remove(self, item: int) -> None:
        cell = self._cell_of.pop(item)
        del self._pos[item]
        bucket = self._cells[cell]
        bucket.remove(item)
        if not bucket:
            del self._cells[cell]

    def move(self, item: int, x: float, y: float, z: float) -> None:
        """Update an item's position, re-registering it when it changes cell."""
        self._pos[item] = (x, y, z)
        inv = self._inv_cell
        cell = (math.floor(x * inv), math.floor(y * inv), math.floor(z * inv))
        old = self._cell_of[item]
        if cell != old:
            bucket = self._cells[old]
            bucket.remove(item)
            if not bucket:
                del self._cells[old]
            self._cell_of[item] = cell
            new = self._cells.get(cell)
            if new is None:
                self._cells[cell] = [item]
            else:
                new.append(item)

    def _block(self, x: float, y: float, z: float) -> list[Cell]:
        inv = self._inv_cell
        fx, fy, fz = x * inv, y * inv, z * inv
        ix, iy, iz = math.floor(fx), math.floor(fy), math.floor(fz)
        jx = ix - 1 if fx - ix < 0.5 else ix + 1
        jy = iy - 1 if fy - iy < 0.5 else iy + 1
        jz = iz - 1 if fz - iz < 0.5 else iz + 1
        return [
            (ix, iy, iz), (ix, iy, jz), (ix, jy, iz), (ix, jy, jz),
            (jx, iy, iz), (jx, iy, jz), (jx, jy, iz), (jx, jy, jz),
        ]  # fmt: skip

    def candidates(self, x: float, y: float, z: float) -> list[int]:
        """Every item in the 8 cells around (x, y, z): a superset of the items within ``radius_m``."""
        cells = self._cells
        out: list[int] = []
        for cell in self._block(x, y, z):
            bucket = cells.get(cell)
            if bucket is not None:
                out.extend(bucket)
        return out

    def within(self, x: float, y: float, z: float, radius_m: float | None = None) -> list[tuple[float, int]]:
        """(squared distance, item) of every item within ``radius_m`` (default: the index's), nearest first.

        Ties in distance are broken by the smaller id, so results never depend on insertion order.
        """
        r = self.radius_m if radius_m is None else radius_m
        if r > self.radius_m:
            raise InputError(f"SpatialHash.within: radius {r} exceeds the index radius {self.radius_m}")
        r2 = r * r
        pos = self._pos
        out: list[tuple[float, int]] = []
        for item in self.candidates(x, y, z):
            px, py, pz = pos[item]
            dx, dy, dz = px - x, py - y, pz - z
            d2 = dx * dx + dy * dy + dz * dz
            if d2 <= r2:
                out.append((d2, item))
        out.sort()
        return out

    def nearest(self, x: float, y: float, z: float) -> int | None:
        """The item nearest to (x, y, z) within ``radius_m`` (smallest id on ties), or None."""
        cells = self._cells
        pos = self._pos
        best_d2 = self.radius_m * self.radius_m
        best: int | None = None
        for cell in self._block(x, y, z):
            bucket = cells.get(cell)
            if bucket is None:
                continue
            for item in bucket:
                px, py, pz = pos[item]
                dx, dy, dz = px - x, py - y, pz - z
                d2 = dx * dx + dy * dy + dz * dz
                if d2 < best_d2 or (d2 == best_d2 and (best is None or item < best)):
                    best_d2 = d2
                    best = item
        return best

    def in_box(self, lo: tuple[float, float, float], hi: tuple[float, float, float]) -> list[int]:
        """Items whose position lies in the axis-aligned box [lo, hi] (cells overlapping it, or a scan
        of the items when the box covers more cells than there are items), ascending."""
        x0, y0, z0 = lo
        x1, y1, z1 = hi
        inv = self._inv_cell
        ix0, iy0, iz0 = math.floor(x0 * inv), math.floor(y0 * inv), math.floor(z0 * inv)
        ix1, iy1, iz1 = math.floor(x1 * inv), math.floor(y1 * inv), math.floor(z1 * inv)
        pos = self._pos
        out = []
        if (ix1 - ix0 + 1) * (iy1 - iy0 + 1) * (iz1 - iz0 + 1) > len(pos):
            for item, (px, py, pz) in pos.items():
                if x0 <= px <= x1 and y0 <= py <= y1 and z0 <= pz <= z1:
                    out.append(item)
        else:
            cells = self._cells
            for ix in range(ix0, ix1 + 1):
                for iy in range(iy0, iy1 + 1):
                    for iz in range(iz0, iz1 + 1):
                        bucket = cells.get((ix, iy, iz))
                        if bucket is not None:
                            for item in bucket:
                                px, py, pz = pos[item]
                                if x0 <= px <= x1 and y0 <= py <= y1 and z0 <= pz <= z1:
                                    out.append(item)
        out.sort()
        return out
