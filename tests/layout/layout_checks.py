"""Independent checks of a RoomLayout: boxes inside the room, no two solid boxes intersecting."""

from __future__ import annotations

import itertools
import math

from semantic_map.layout import RoomLayout

CEILING_M = 2.6


def aabb(position: tuple[float, float, float], size: tuple[float, float, float], yaw: float
         ) -> tuple[float, float, float, float, float, float]:
    """Axis-aligned box of a (w, d, h) box centred at position, turned by yaw (written out, not imported)."""
    x, y, z = position
    w, d, h = size
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    ex, ey = (c * w + s * d) / 2, (s * w + c * d) / 2
    return (x - ex, y - ey, z - h / 2, x + ex, y + ey, z + h / 2)


def overlap(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    """Smallest of the three interval overlaps (> 0: the boxes intersect)."""
    return min(min(a[3], b[3]) - max(a[0], b[0]), min(a[4], b[4]) - max(a[1], b[1]), min(a[5], b[5]) - max(a[2], b[2]))


def problems(room: RoomLayout, tol: float = 0.005) -> list[str]:
    """Everything wrong with the geometry of ``room`` (empty: all fine).

    Objects standing on a bookcase shelf are inside the bookcase's box (it is open shelving), and an
    object resting on another touches it; those pairs are allowed.
    """
    ox, oy = room.origin_xy
    W, D = room.width_m, room.length_m
    boxes = [aabb(o.position, o.size_m, o.yaw_rad) for o in room.objects]
    out = []
    for o, b in zip(room.objects, boxes, strict=True):
        if b[0] < ox - tol or b[1] < oy - tol or b[3] > ox + W + tol or b[4] > oy + D + tol:
            out.append(f"{o.label} {o.id} outside the room: {b}")
        if b[2] < -tol or b[5] > CEILING_M + tol:
            out.append(f"{o.label} {o.id} below the floor or above the ceiling: {b}")
    support = {o.id: o.supported_by for o in room.objects}

    def below(i: int) -> set[int]:
        s: set[int] = set()
        while support.get(i) is not None:
            i = support[i]  # type: ignore[assignment]
            s.add(i)
        return s

    for (i, a), (j, b) in itertools.combinations(enumerate(boxes), 2):
        oi, oj = room.objects[i], room.objects[j]
        if overlap(a, b) > tol and oj.id not in below(oi.id) and oi.id not in below(oj.id) \
                and "bookcase" not in (oi.label, oj.label):
            out.append(f"{oi.label} {oi.id} intersects {oj.label} {oj.id}")
    fixture_boxes = [aabb(f.position, f.size_m, f.yaw_rad) for f in room.fixtures]
    for o, b in zip(room.objects, boxes, strict=True):
        for f, fb in zip(room.fixtures, fixture_boxes, strict=True):
            if overlap(b, fb) > tol:
                out.append(f"{o.label} {o.id} intersects fixture {f.name}")
    return out
