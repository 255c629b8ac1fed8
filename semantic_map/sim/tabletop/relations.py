"""Ground-truth spatial relations of a settled world, by the vocabulary's ``frame`` conventions.

Per ordered pair (a, b) and axis:

- vertical: "a on b" when a touches b and a's bottom is at or above b's centre height (a rests on b's top;
  a ball that fell *into* a cup is not on it); "a below b" when b is on a; else neither;
- lateral: "a left of b" when a's centre has larger y by more than ``lateral_margin_m``; right likewise;
- depth: "a in front of b" when a's centre is nearer the robot (smaller x) by more than ``depth_margin_m``.

A stacked pair (on/below) is ``neither`` on the lateral and depth axes. Centres are those of the objects'
world bounding boxes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...tabletop_data import NEITHER, Axis
from .world import TabletopWorld

__all__ = ["RelationConfig", "axis_clearance_ok", "true_axes"]


@dataclass(frozen=True)
class RelationConfig:
    """Margins of the relation truth (m)."""

    lateral_margin_m: float = 0.04
    depth_margin_m: float = 0.04
    support_tolerance_m: float = 0.003
    clearance_m: float = 0.02  # generated scenes keep every offset this far from a margin


def _on(world: TabletopWorld, a: int, b: int, cfg: RelationConfig) -> bool:
    lo_a, _ = world.aabb(a)
    lo_b, hi_b = world.aabb(b)
    return world.touching(a, b) and lo_a[2] >= 0.5 * (lo_b[2] + hi_b[2]) - cfg.support_tolerance_m


def true_axes(world: TabletopWorld, a: int, b: int, config: RelationConfig | None = None) -> dict[Axis, str]:
    """The relation that holds as "a REL b" on each axis (or ``"neither"``)."""
    cfg = config or RelationConfig()
    out = {Axis.VERTICAL: NEITHER, Axis.LATERAL: NEITHER, Axis.DEPTH: NEITHER}
    if _on(world, a, b, cfg):
        out[Axis.VERTICAL] = "on"
        return out
    if _on(world, b, a, cfg):
        out[Axis.VERTICAL] = "below"
        return out
    ca, cb = world.centre(a), world.centre(b)
    dy = float(ca[1] - cb[1])
    dx = float(ca[0] - cb[0])
    if dy > cfg.lateral_margin_m:
        out[Axis.LATERAL] = "left"
    elif dy < -cfg.lateral_margin_m:
        out[Axis.LATERAL] = "right"
    if dx < -cfg.depth_margin_m:
        out[Axis.DEPTH] = "in_front_of"
    elif dx > cfg.depth_margin_m:
        out[Axis.DEPTH] = "behind"
    return out


def axis_clearance_ok(world: TabletopWorld, a: int, b: int, config: RelationConfig | None = None) -> bool:
    """False when a pair's lateral or depth offset lies within ``clearance_m`` of its margin (ambiguous)."""
    cfg = config or RelationConfig()
    if true_axes(world, a, b, cfg)[Axis.VERTICAL] != NEITHER:
        return True
    d = np.abs(world.centre(a) - world.centre(b))
    return bool(
        abs(d[1] - cfg.lateral_margin_m) >= cfg.clearance_m and abs(d[0] - cfg.depth_margin_m) >= cfg.clearance_m
    )
