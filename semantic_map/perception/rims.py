"""Cutting a cup out of a stack at its rim or its foot: a tool laid across it, a box set on it, it on another.

An object resting on a cup's rim touches it all round the rim, so DBSCAN joins them, and the stack split finds
no support's top to cut at: an open cup shows the camera a thin rim and its inside, not a flat top. The
cylinder cut (:mod:`.cylinders`) finds the cup's wall but rejects it, because its tests are made for a cylinder
seen beside a neighbour: what rests on the rim hides part of the wall's top and leans over it, so fewer of the
wall voxels near the circle are inliers (the wall share) and the curvature fit near the rim, reaching into what
rests there, reads fewer of them as bending one way only (the ridge share).

The rim cut runs on each segment after the stack split and before the concave split (which would otherwise
cut a tool lying across the cup at the rim, leaving its part over the mouth with the cup). It reuses the
cylinder cut's vote, fit, band and cut (steps 1, 2 and 4 of :mod:`.cylinders`) with a test of its own for step
3. A wall is a cup's carrying a load when, together:

- it stands on the table: its lowest inlier lies within ``foot_m`` of the segment's lowest point, and its
  inliers reach ``min_wall_height_m`` up;
- something rests on its rim: at least ``min_load_points`` voxels lie higher than the wall's top plus
  ``clearance_m`` and within ``load_margin_m`` of its circle (x, y; over the mouth), the lowest of them within
  ``max_rest_gap_m`` of the wall's top (resting on it, not floating far above);
- that load rises: its voxels (all those over the wall's top plus ``clearance_m``) span at least
  ``min_load_rise_m`` in height (5th to 95th percentile). A closed cylinder's or a box's own top, just over
  the band a wall was fitted to, is a thin flat layer;
- the wall passes the cylinder cut's own tests with ``cylinder``'s parameters: the wall and ridge shares
  lowered (``min_wall_share`` 0.5, ``min_ridge_share`` 0.25), the azimuth span and gap, the height and the
  bend share as for a cylinder beside a neighbour (a box's vertical edge still does not bend).

The same wall, turned over: a cup standing on what is under it (another cup's rim, a box's top mostly hidden by
the cup) is cut out of the stack when its wall's foot lies at least ``min_support_height_m`` over the segment's
lowest point, at least ``min_load_points`` voxels lie lower than the foot less ``clearance_m`` within
``support_reach_m`` of its circle (what it stands on, seen below it), the highest of them within
``max_rest_gap_m`` of the foot, and the wall passes the same tests. (Two cups of nearly one radius, one on the
other, fit one circle whose band runs through both: no wall ends at the upper cup's foot, and they stay merged.)

The cut is the cylinder cut's: the cup is every voxel within ``piece_margin_m`` of the circle from the wall's
foot to its top (plus ``top_margin_m``), with its handle; the rest (what rested on the rim, and anything else
the segment held) keeps the segment's label; for a cup on a support the cut runs from its foot up, and the
support keeps the label. One cup per segment.

The parameters were set on the depth frames of development seeds 101-150 and 151-200 (robot regime, 500
frames): merged segments 68 -> 62, fragments 29 -> 30 (8 segments fixed, 3 made worse); on seeds 201-230, not
looked at while setting them, merged 22 -> 19, fragments 13 -> 13 (4 fixed, 1 made worse). The support rule, set
on the same 500 frames afterwards: merged 62 -> 59, fragments 30 -> 30; seeds 201-230 unchanged. Pure numpy/scipy;
deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .cylinders import CylinderSplit, accept_wall, split_cylinders
from .shape_fit import segment_arrays, spread

__all__ = ["RimSplit", "in_a_stack", "split_rims"]


def _rim_cylinder() -> CylinderSplit:
    return CylinderSplit(min_wall_share=0.5, min_ridge_share=0.25, max_cylinders=1)


@dataclass(frozen=True)
class RimSplit:
    """Parameters of :func:`split_rims` (metres; point counts are voxels of the segment's cloud)."""

    foot_m: float = 0.01
    min_wall_height_m: float = 0.03
    clearance_m: float = 0.008
    load_margin_m: float = 0.005
    min_load_points: int = 40
    max_rest_gap_m: float = 0.02
    min_load_rise_m: float = 0.008
    # a cup standing on a support (None: no such cut); the support's voxels within support_reach_m of the circle
    min_support_height_m: float | None = 0.03
    support_reach_m: float = 0.03
    # the vote, the fit, the wall tests and the cut (see the module docstring for the two shares lowered)
    cylinder: CylinderSplit = field(default_factory=_rim_cylinder)

    def __post_init__(self) -> None:
        lengths = (self.foot_m, self.min_wall_height_m, self.clearance_m, self.load_margin_m, self.max_rest_gap_m)
        if min(lengths) < 0 or self.min_load_rise_m < 0:
            raise InputError(
                "RimSplit: foot_m, min_wall_height_m, clearance_m, load_margin_m, max_rest_gap_m and "
                f"min_load_rise_m must be >= 0; got {(*lengths, self.min_load_rise_m)}"
            )
        low = self.min_support_height_m is not None and self.min_support_height_m <= self.foot_m
        if low or self.support_reach_m < 0:
            raise InputError(
                "RimSplit: min_support_height_m must be None or over foot_m (a wall on the table is no cup on a "
                f"support) and support_reach_m >= 0; got {self.min_support_height_m}, {self.support_reach_m} "
                f"(foot_m {self.foot_m})"
            )
        if self.min_load_points < 1:
            raise InputError(f"RimSplit: min_load_points must be >= 1, got {self.min_load_points}")


def _carries_load(p: np.ndarray, z: np.ndarray, off_axis: np.ndarray, radius: float, cfg: RimSplit) -> bool:
    """A wall (inlier heights ``z``) standing on the table with a load on its rim; ``off_axis`` is every voxel's
    horizontal distance from the circle's axis."""
    if z.min() > p[:, 2].min() + cfg.foot_m:
        return False
    above = p[:, 2] > z.max() + cfg.clearance_m
    over = above & (off_axis <= radius + cfg.load_margin_m)
    if over.sum() < cfg.min_load_points or p[over, 2].min() > z.max() + cfg.max_rest_gap_m:
        return False
    return spread(p[above, 2]) >= cfg.min_load_rise_m


def _stands_on_support(p: np.ndarray, z: np.ndarray, off_axis: np.ndarray, radius: float, cfg: RimSplit) -> bool:
    """A wall whose foot stands high over the table on a support seen under it near its circle, reaching up to it."""
    if cfg.min_support_height_m is None or z.min() < p[:, 2].min() + cfg.min_support_height_m:
        return False
    under = (p[:, 2] < z.min() - cfg.clearance_m) & (off_axis <= radius + cfg.support_reach_m)
    return bool(under.sum() >= cfg.min_load_points and p[under, 2].max() >= z.min() - cfg.max_rest_gap_m)


def in_a_stack(
    p: np.ndarray, n: np.ndarray, wall: np.ndarray, idx: np.ndarray, centre: np.ndarray, radius: float,
    cfg: RimSplit,
) -> bool:  # fmt: skip
    """Whether the banded wall inliers ``wall[idx]`` of the circle (``centre``, ``radius``) are a cup's carrying a
    load on its rim or standing on a support (the tests of the module docstring), and pass the cylinder cut's
    wall tests with ``cfg.cylinder``'s shares."""
    z = p[wall[idx], 2]
    if spread(z) < cfg.min_wall_height_m:
        return False
    off_axis = np.linalg.norm(p[:, :2] - centre, axis=1)
    if not (_carries_load(p, z, off_axis, radius, cfg) or _stands_on_support(p, z, off_axis, radius, cfg)):
        return False
    return accept_wall(p, n, wall, idx, centre, radius, cfg.cylinder)


def split_rims(points: np.ndarray, normals: np.ndarray, config: RimSplit | None = None) -> np.ndarray:
    """Piece label per voxel: 1 for a cup cut out from under what rests on its rim (or off what it stands on),
    0 for the rest; all zeros when the segment holds no such cup. ``points`` and ``normals`` (N, 3) are the
    segment's voxels and their camera-oriented normals (robot frame, z up)."""
    cfg = config or RimSplit()
    p, n = segment_arrays(points, normals, "split_rims")
    return split_cylinders(
        p, n, cfg.cylinder, lambda q, m, wall, idx, centre, radius, _: in_a_stack(q, m, wall, idx, centre, radius, cfg)
    )
