"""What each object type looks like: a few MuJoCo primitives inside the object's box.

Object frame (as in :mod:`semantic_map.layout.records`): origin at the centre of the object's box,
``w`` along local x, ``d`` along local y (the front faces +y), ``h`` up. Tables are a top on four legs,
chairs a seat, a back and legs (or a column on a star base), bookcases and cupboards open shelf units
(back, sides, boards) so what they hold is visible, round things are cylinders, monitors and laptops a
panel on a stand; everything else is its box. Colours are fixed per type (only an RGB render uses them).
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["OPEN_UNITS", "Primitive", "colour_of", "primitives"]

Vec3 = tuple[float, float, float]

TABLES = frozenset({"desk", "conference_table", "dining_table"})
CHAIRS = frozenset({"office_chair", "chair"})
OPEN_UNITS = frozenset({"bookcase", "cupboard"})
CYLINDERS = frozenset({
    "mug", "drinking_glass", "bottle", "trash_can", "vase", "pen_holder", "water_jug", "kettle", "saucepan",
    "frying_pan", "plate", "fruit_bowl", "fire_extinguisher",
})  # fmt: skip
PANEL_M = 0.02  # board thickness of shelf units and chair backs


@dataclass(frozen=True, slots=True)
class Primitive:
    """One geom in the object frame: a box (``size`` = half extents) or a z-aligned cylinder
    (``size`` = (radius, half height, 0))."""

    kind: str  # "box" | "cylinder"
    pos: Vec3
    size: Vec3


def colour_of(label: str) -> tuple[float, float, float]:
    """A fixed, muted RGB colour per object type (hash of the name)."""
    h = hashlib.sha256(label.encode()).digest()
    return (0.25 + 0.6 * h[0] / 255, 0.25 + 0.6 * h[1] / 255, 0.25 + 0.6 * h[2] / 255)


def _box(x: float, y: float, z: float, hx: float, hy: float, hz: float) -> Primitive:
    return Primitive("box", (x, y, z), (max(hx, 1e-3), max(hy, 1e-3), max(hz, 1e-3)))


def _cyl(x: float, y: float, z: float, r: float, hz: float) -> Primitive:
    return Primitive("cylinder", (x, y, z), (max(r, 1e-3), max(hz, 1e-3), 0.0))


def _table(w: float, d: float, h: float) -> list[Primitive]:
    top = 0.03
    leg = min(0.05, w / 6, d / 6)
    out = [_box(0, 0, h / 2 - top / 2, w / 2, d / 2, top / 2)]
    lx, ly = w / 2 - leg / 2 - 0.02, d / 2 - leg / 2 - 0.02
    leg_h = (h - top) / 2
    for sx in (-1, 1):
        for sy in (-1, 1):
            out.append(_box(sx * lx, sy * ly, -h / 2 + leg_h, leg / 2, leg / 2, leg_h))
    return out


def _chair(label: str, w: float, d: float, h: float) -> list[Primitive]:
    seat_top = min(0.48, 0.55 * h)
    seat_t = 0.06
    z0 = -h / 2
    out = [_box(0, 0.02, z0 + seat_top - seat_t / 2, w / 2 * 0.9, d / 2 * 0.85, seat_t / 2)]
    back_h = h - seat_top
    out.append(_box(0, -d / 2 + 0.05, z0 + seat_top + back_h / 2, w / 2 * 0.85, 0.025, back_h / 2))
    if label == "office_chair":
        col_h = seat_top - seat_t - 0.05
        out.append(_cyl(0, 0, z0 + 0.05 + col_h / 2, 0.03, col_h / 2))
        out.append(_cyl(0, 0, z0 + 0.025, min(w, d) / 2 * 0.9, 0.025))
    else:
        leg = 0.035
        lh = (seat_top - seat_t) / 2
        for sx in (-1, 1):
            for sy in (-1, 1):
                out.append(_box(sx * (w / 2 * 0.85 - leg), sy * (d / 2 * 0.8 - leg), z0 + lh, leg / 2, leg / 2, lh))
    return out


def _open_unit(w: float, d: float, h: float, boards_z: Sequence[float]) -> list[Primitive]:
    """Back, two sides, bottom and top; ``boards_z`` are board top heights above the unit's bottom."""
    p = PANEL_M
    z0 = -h / 2
    out = [
        _box(0, -d / 2 + p / 2, 0, w / 2, p / 2, h / 2),  # back
        _box(-w / 2 + p / 2, 0, 0, p / 2, d / 2, h / 2),  # sides
        _box(w / 2 - p / 2, 0, 0, p / 2, d / 2, h / 2),
        _box(0, 0, z0 + 0.04, w / 2, d / 2, 0.04),  # plinth
        _box(0, 0, h / 2 - p / 2, w / 2, d / 2, p / 2),  # top
    ]
    for zt in boards_z:
        if 0.1 < zt < h - 0.05:
            out.append(_box(0, 0, z0 + zt - p / 2, w / 2 - p, d / 2 - p, p / 2))
    return out


def primitives(label: str, size_m: Vec3, boards_z: Sequence[float] = ()) -> list[Primitive]:
    """The geoms of one object of type ``label`` and box ``size_m`` (``boards_z``: for shelf units)."""
    w, d, h = (float(v) for v in size_m)
    if label in TABLES:
        return _table(w, d, h)
    if label in CHAIRS:
        return _chair(label, w, d, h)
    if label in OPEN_UNITS:
        return _open_unit(w, d, h, boards_z)
    if label in CYLINDERS:
        return [_cyl(0, 0, 0, min(w, d) / 2, h / 2)]
    if label == "monitor":
        panel_h = 0.72 * h
        return [_box(0, -d / 2 + 0.03, h / 2 - panel_h / 2, w / 2, 0.02, panel_h / 2),
                _box(0, -d / 2 + 0.05, -h / 2 + (h - panel_h) / 2, 0.03, 0.015, (h - panel_h) / 2),
                _box(0, 0, -h / 2 + 0.005, 0.1, d / 2 * 0.9, 0.005)]  # fmt: skip
    if label == "laptop":
        return [_box(0, 0, -h / 2 + 0.01, w / 2, d / 2, 0.01),
                _box(0, -d / 2 + 0.005, 0.01, w / 2, 0.005, h / 2 - 0.01)]
    if label == "desk_lamp":
        return [_cyl(0, 0, -h / 2 + 0.01, min(w, d) / 2, 0.01), _cyl(0, 0, 0, 0.01, h / 2 - 0.02),
                _box(0, d / 4, h / 2 - 0.04, 0.04, d / 4, 0.04)]  # fmt: skip
    if label == "pot_plant":
        pot_h = 0.35 * h
        return [_cyl(0, 0, -h / 2 + pot_h / 2, min(w, d) / 2 * 0.7, pot_h / 2),
                _cyl(0, 0, -h / 2 + pot_h + (h - pot_h) / 2, min(w, d) / 2, (h - pot_h) / 2)]  # fmt: skip
    if label == "coat_rack":
        return [_cyl(0, 0, -h / 2 + 0.015, min(w, d) / 2 * 0.8, 0.015), _cyl(0, 0, 0, 0.02, h / 2),
                _cyl(0, 0, h / 2 - 0.15, min(w, d) / 2 * 0.5, 0.1)]  # fmt: skip
    if label == "broom":
        return [_box(0, 0, -h / 2 + 0.04, w / 2, d / 2, 0.04), _cyl(0, 0, 0.04, 0.012, h / 2 - 0.04)]
    return [_box(0, 0, 0, w / 2, d / 2, h / 2)]
