"""Where test-scene objects go: the scene layout parameters, the slots, and their initial placements.

Two layouts (:class:`Layout`):

- ``grid`` (the clean regime, default): objects stand on a 3 x 3 grid of cells (``row_x_m`` from near to
  far, ``col_y_m`` from left to right, each jittered by ``jitter_m``) with footprints at least ``min_gap_m``
  apart. The spacing keeps every lateral and depth offset clearly on one side of the relation margins.
- ``free`` (the realistic regime): each object stands anywhere in ``free_x_m`` x ``free_y_m`` where its
  footprint keeps ``min_gap_m`` from those already placed, or — with ``touch_probability`` — is set against
  one of them (a ball rolled up to a box, a cup pushed next to a plate; footprints ``touch_gap_m`` apart in
  a random direction). Offsets then fall anywhere, margins included, as on a real table.

Either layout may stack one object on a flat-topped one (``stack_probability``); ``inside_probability`` drops
a ball that fits into a cup of the scene (physics decides whether it falls in — then it is *not* on the cup —
or rests on the rim). Footprints are the axis-aligned boxes of :func:`horizontal_half_extents`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from ...errors import InputError
from .formations import horizontal_half_extents, random_yaw
from .mjcf import Placement, quat_wxyz_from_yaw
from .objects import ObjectSpec
from .relations import RelationConfig
from .trials import TrialConfig

__all__ = ["Layout", "SceneConfig", "Slot", "ball_fits_cup", "fits", "place_slots", "yaw_of"]


class Layout(StrEnum):
    """How free-standing scene objects are placed."""

    GRID = "grid"  # 3 x 3 cells, far from the relation margins (the clean regime)
    FREE = "free"  # anywhere on the table, touching allowed (the realistic regime)


@dataclass(frozen=True)
class SceneConfig:
    """Layout and acceptance parameters of test scenes (m, s); defaults are the clean grid regime.

    layout : :class:`Layout` (default ``grid``).
    row_x_m, col_y_m, jitter_m : the grid's cell centres and their jitter (``grid`` only).
    free_x_m, free_y_m : the region object centres are drawn in (``free`` only).
    min_gap_m : least gap between the footprints of two free-standing objects (default 0.01).
    touch_probability : chance that a free object is set against one already placed (default 0).
    touch_gap_m : the gap between the footprints of such a touching pair (default 0.002).
    inside_probability : chance that a ball that fits into a cup of the scene is dropped into it (default 0).
    inside_clearance_m : a ball "fits" when its diameter is at most the cup's inner diameter minus this.
    stack_jitter_m, stack_probability : stacking (a top object on a flat-topped support).
    support_nouns, min_support_extent_m : what may carry another object: these nouns (plates always, the
        others when their smallest extent is at least ``min_support_extent_m``).
    require_clearance : redraw a layout whose settled lateral or depth offsets come within
        ``relations.clearance_m`` of a margin (default True; the realistic regime keeps them).
    placement_tries : tries to find a spot for one free object before the layout is redrawn (default 200).
    settle_s, max_attempts, relations, trial : simulation time, redraws, relation truth, sensing.
    """

    layout: Layout = Layout.GRID
    row_x_m: tuple[float, ...] = (0.50, 0.69, 0.88)
    col_y_m: tuple[float, ...] = (0.19, 0.0, -0.19)
    jitter_m: float = 0.012
    free_x_m: tuple[float, float] = (0.47, 0.91)
    free_y_m: tuple[float, float] = (-0.23, 0.23)
    min_gap_m: float = 0.01
    touch_probability: float = 0.0
    touch_gap_m: float = 0.002
    inside_probability: float = 0.0
    inside_clearance_m: float = 0.01
    stack_jitter_m: float = 0.003
    settle_s: float = 1.5
    stack_probability: float = 0.35
    support_nouns: tuple[str, ...] = ("box", "cylinder", "plate")
    min_support_extent_m: float = 0.04
    require_clearance: bool = True
    placement_tries: int = 200
    max_attempts: int = 30
    relations: RelationConfig = field(default_factory=RelationConfig)
    trial: TrialConfig = field(default_factory=TrialConfig)

    def __post_init__(self) -> None:
        object.__setattr__(self, "layout", Layout(self.layout))
        for name in ("touch_probability", "inside_probability", "stack_probability"):
            p = getattr(self, name)
            if not 0.0 <= p <= 1.0:
                raise InputError(f"SceneConfig.{name} must lie in [0, 1], got {p!r}")


@dataclass(frozen=True)
class Slot:
    """Where a scene object goes: a grid cell (row, col), a free spot (``free``; against slot ``touch`` when
    given), on top of the slot with index ``on``, or dropped into the cup of slot ``inside``."""

    noun: str
    cell: tuple[int, int] | None = None
    on: int | None = None
    free: bool = False
    touch: int | None = None
    inside: int | None = None

    @property
    def supported_by(self) -> int | None:
        """The slot this one rests on or in (None: it stands on the table)."""
        return self.on if self.on is not None else self.inside


def yaw_of(p: Placement) -> float:
    """The yaw of an upright placement."""
    return 2 * float(np.arcsin(p.quat_wxyz[3]))


def _overlap(a: tuple[float, float, float, float], b: tuple[float, float, float, float], gap: float) -> bool:
    """Whether two footprints (x, y, half x, half y) come closer than ``gap``."""
    return abs(a[0] - b[0]) < a[2] + b[2] + gap and abs(a[1] - b[1]) < a[3] + b[3] + gap


def _free_spot(
    hx: float,
    hy: float,
    slot: Slot,
    placed: dict[int, tuple[float, float, float, float]],
    rng: np.random.Generator,
    cfg: SceneConfig,
) -> tuple[float, float] | None:
    (x0, x1), (y0, y1) = cfg.free_x_m, cfg.free_y_m
    against = placed.get(slot.touch) if slot.touch is not None else None
    for _ in range(cfg.placement_tries):
        if against is not None:
            bx, by, bhx, bhy = against
            ang = float(rng.uniform(-math.pi, math.pi))
            ux, uy = math.cos(ang), math.sin(ang)
            g = cfg.touch_gap_m
            tx = (bhx + hx + g) / abs(ux) if abs(ux) > 1e-9 else math.inf
            ty = (bhy + hy + g) / abs(uy) if abs(uy) > 1e-9 else math.inf
            t = min(tx, ty) + 1e-6
            x, y = bx + t * ux, by + t * uy
        else:
            x, y = float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            continue
        me = (x, y, hx, hy)
        if all(
            not _overlap(me, other, cfg.touch_gap_m if j == slot.touch else cfg.min_gap_m)
            for j, other in placed.items()
        ):
            return x, y
    return None


def _cup_centre_xy(p: Placement) -> tuple[float, float]:
    """The centre of a cup's body (its bounding box includes the handle on the body's +y side)."""
    yaw = yaw_of(p)
    off = p.spec.body_offset_y_m  # body y offset in the cup's frame
    return p.pos[0] - math.sin(yaw) * off, p.pos[1] + math.cos(yaw) * off


def ball_fits_cup(ball: ObjectSpec, cup: ObjectSpec, cfg: SceneConfig) -> bool:
    """Whether ``ball`` can fall into ``cup`` (diameter <= inner diameter - ``inside_clearance_m``)."""
    return (
        ball.noun == "ball"
        and cup.noun == "cup"
        and ball.width_m <= cup.length_m - 2 * cup.wall_m - cfg.inside_clearance_m
    )


def place_slots(
    specs: Sequence[ObjectSpec], slots: Sequence[Slot], rng: np.random.Generator, cfg: SceneConfig
) -> list[Placement] | None:
    """Initial placements of the slots (None: no free spot found for some object)."""
    wc = cfg.trial.world
    table = wc.table_height_m + cfg.trial.drop_height_m
    out: list[Placement | None] = [None] * len(slots)
    feet: dict[int, tuple[float, float, float, float]] = {}
    order = sorted(range(len(slots)), key=lambda k: slots[k].supported_by is not None)
    for k in order:
        spec, slot = specs[k], slots[k]
        yaw = random_yaw(spec, rng)
        base_k = slot.supported_by
        if base_k is None:
            if slot.free:
                hx, hy = horizontal_half_extents(spec, yaw)
                for top in (j for j, other in enumerate(slots) if other.on == k):
                    reach = specs[top].footprint_radius_m + cfg.stack_jitter_m  # what stands on it may overhang
                    hx, hy = max(hx, reach), max(hy, reach)
                xy = _free_spot(hx, hy, slot, feet, rng, cfg)
                if xy is None:
                    return None
                x, y = xy
                feet[k] = (x, y, hx, hy)
            elif slot.cell is not None:
                r, c = slot.cell
                x = cfg.row_x_m[r] + float(rng.uniform(-1, 1)) * cfg.jitter_m
                y = cfg.col_y_m[c] + float(rng.uniform(-1, 1)) * cfg.jitter_m
            else:
                raise InputError(f"slot {k} has neither a cell, a free spot nor a support")
            out[k] = Placement(spec, (x, y, table + spec.height_m / 2), quat_wxyz_from_yaw(yaw))
            continue
        base = out[base_k]
        if base is None:
            raise InputError(f"slot {k} stands on slot {base_k}, which stands on another object")
        jx, jy = rng.uniform(-1, 1, 2) * cfg.stack_jitter_m
        bx, by = _cup_centre_xy(base) if slot.inside is not None else (base.pos[0], base.pos[1])
        z = base.pos[2] + base.spec.height_m / 2 + 0.002 + spec.height_m / 2
        out[k] = Placement(spec, (bx + jx, by + jy, z), quat_wxyz_from_yaw(yaw))
    return [p for p in out if p is not None]


def fits(placements: Sequence[Placement], slots: Sequence[Slot], cfg: SceneConfig) -> bool:
    """Objects must not overlap: footprints ``min_gap_m`` apart (``touch_gap_m`` for a pair set against each
    other), except an object and its support; in a free layout a supported object may reach over a lower
    neighbour."""
    feet = [(p.pos[0], p.pos[1], *horizontal_half_extents(p.spec, yaw_of(p))) for p in placements]
    for a in range(len(placements)):
        for b in range(a + 1, len(placements)):
            if slots[a].supported_by == b or slots[b].supported_by == a:
                continue
            pa, pb = placements[a], placements[b]
            supported = slots[a].supported_by is not None or slots[b].supported_by is not None
            above = abs(pa.pos[2] - pb.pos[2]) >= 0.5 * (pa.spec.height_m + pb.spec.height_m)
            if cfg.layout is Layout.FREE and supported and above:
                continue  # a supported object may reach over a lower neighbour
            touching = slots[a].touch == b or slots[b].touch == a
            gap = cfg.touch_gap_m - 1e-6 if touching else cfg.min_gap_m
            if _overlap(feet[a], feet[b], gap):
                return False
    return True
