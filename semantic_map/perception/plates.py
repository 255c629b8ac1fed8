"""Cutting a plate out of a segment: a tool or a box set against its rim, a tool lying across it.

A plate is low and wide, so whatever touches it, on the table beside it or laid over it, is one DBSCAN
segment with it, and neither the stack split (the plate has no flat top over the table: its floor lies inside
its rim) nor the concave split (the crease where a tool's side meets the rim's outer wall, or a tool rests on
the rim, is shallow under the Kinect's noise) cuts them apart. What tells the plate apart is its rim: a low
round wall, wider than any cup or cylinder, standing on the table.

The plate cut runs on each segment after the rim cut and before the concave split: cut there, a tool lying
half over a plate comes off it whole, whereas the concave split would first cut the tool at the rim and leave
its part over the plate with the plate (a fragment of the tool once the plate is cut). It reuses the cylinder
cut's vote, fit and band (steps 1 and 2 of :mod:`.cylinders`) with ``cylinder``'s parameters: radii from
``min_radius_m`` 5.5 cm (wider than the widest cup, 4.75 cm) to ``max_radius_m`` 8.5 cm, a wall
``min_height_m`` 8 mm high. A wall is a plate's rim when, together:

- it stands on the table: its lowest inlier lies within ``foot_m`` of the segment's lowest point;
- it is low: its highest inlier lies at most ``max_rim_height_m`` over that point (a ball as wide has no wall
  near the table: its equator, where the normals turn horizontal, lies half its diameter up);
- it passes the cylinder cut's wall tests with ``cylinder``'s parameters: the wall share lowered to 0.5 (what
  leans against the rim hides part of it), the azimuth span to 80 degrees (a plate partly hidden shows an arc),
  and no ridge test (``min_ridge_share`` 0: the curvature fit over the low rim reaches over its top into the
  floor and reads it as bending both ways; the low-wall rule already excludes a ball), the bend share as for a
  cylinder (a box's flat face does not bend).

The cut: the plate is every voxel within ``cylinder.piece_margin_m`` of the circle (horizontally) up to the rim's
top (the wall's highest inlier) plus ``cylinder.top_margin_m``. The rest falls into connected pieces (voxels
closer than ``cylinder.adjacency_m``); a piece goes back to the plate when it is small (under
``cylinder.min_rest_points``), or when it reaches at most ``sliver_reach_m`` out of the circle and at most
``rise_m`` over the rim's top (the plate's own rim top and outer edge, which the wall's inliers stop a few mm
short of). What rests on the plate rises well over its rim; what stands beside it reaches well out of it. The
cut is made only when something is left; one plate per segment. (A square plate has no circle: it is not cut.)

The parameters were set on the depth frames of development seeds 101-200 (robot regime, 500 frames, after the
rim cut): merged segments 59 -> 52, fragments 30 -> 31 (7 merges freed: five tools and two boxes against or on a
plate; one fragment gone; a plate leaves a piece, and another plate's piece, which lay in a tool's segment, is
cut out of it as a percept of its own). On seeds 201-230, not looked at while
setting them: merged 19 -> 18, fragments 13 -> 14 (a plate, a box and a tool in one segment freed; a plate leaves
a piece). Pure numpy/scipy; deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .cylinders import CylinderSplit, accept_wall, best_cylinder
from .shape_fit import connected_parts

__all__ = ["PlateSplit", "low_rim", "split_plates"]


def _plate_cylinder() -> CylinderSplit:
    return CylinderSplit(
        min_radius_m=0.055,
        max_radius_m=0.085,
        min_height_m=0.008,
        min_azimuth_span_deg=80.0,
        min_wall_share=0.5,
        min_ridge_share=0.0,
        top_margin_m=0.005,
        max_cylinders=1,
    )


@dataclass(frozen=True)
class PlateSplit:
    """Parameters of :func:`split_plates` (metres; point counts are voxels of the segment's cloud)."""

    foot_m: float = 0.01
    max_rim_height_m: float = 0.035
    sliver_reach_m: float = 0.015
    rise_m: float = 0.012
    # the vote, the fit and the wall tests (see the module docstring for the radii and the shares)
    cylinder: CylinderSplit = field(default_factory=_plate_cylinder)

    def __post_init__(self) -> None:
        lengths = (self.foot_m, self.sliver_reach_m, self.rise_m)
        if min(lengths) < 0:
            raise InputError(f"PlateSplit: foot_m, sliver_reach_m and rise_m must be >= 0; got {lengths}")
        if self.max_rim_height_m < self.cylinder.min_height_m:
            raise InputError(
                f"PlateSplit: max_rim_height_m ({self.max_rim_height_m}) must be at least the wall's "
                f"min_height_m ({self.cylinder.min_height_m}): no rim could pass"
            )


def low_rim(
    p: np.ndarray, n: np.ndarray, wall: np.ndarray, idx: np.ndarray, centre: np.ndarray, radius: float,
    cfg: PlateSplit,
) -> bool:  # fmt: skip
    """Whether the banded wall inliers ``wall[idx]`` of the circle (``centre``, ``radius``) are a plate's rim:
    standing on the table, low, and passing the cylinder cut's wall tests with ``cfg.cylinder``'s parameters."""
    z = p[wall[idx], 2]
    base = float(p[:, 2].min())
    if z.min() > base + cfg.foot_m or z.max() > base + cfg.max_rim_height_m:
        return False
    return accept_wall(p, n, wall, idx, centre, radius, cfg.cylinder)


def split_plates(points: np.ndarray, normals: np.ndarray, config: PlateSplit | None = None) -> np.ndarray:
    """Piece label per voxel: 1 for a plate cut out of what touches or rests on it, 0 for the rest; all zeros
    when the segment holds no plate beside something else. ``points`` and ``normals`` (N, 3) are the segment's
    voxels and their camera-oriented normals (robot frame, z up)."""
    cfg = config or PlateSplit()
    p, n = np.asarray(points, dtype=np.float64), np.asarray(normals, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or n.shape != p.shape:
        raise InputError(
            f"split_plates needs (N, 3) points and normals of one segment, got {p.shape} and {n.shape}; pass the "
            "segment's voxels and their normals"
        )
    pieces = np.zeros(len(p), dtype=np.intp)
    cyl_cfg = cfg.cylinder

    def test(
        q: np.ndarray, m: np.ndarray, wall: np.ndarray, idx: np.ndarray, centre: np.ndarray, radius: float,
        _: CylinderSplit,
    ) -> bool:  # fmt: skip
        return low_rim(q, m, wall, idx, centre, radius, cfg)

    rim = best_cylinder(p, n, cyl_cfg, test)
    if rim is None:
        return pieces
    off_axis = np.linalg.norm(p[:, :2] - rim.axis_xy, axis=1)
    plate = (off_axis <= rim.radius_m + cyl_cfg.piece_margin_m) & (p[:, 2] <= rim.top_m + cyl_cfg.top_margin_m)
    rest = np.flatnonzero(~plate)
    if len(rest):
        comp = connected_parts(p[rest], cyl_cfg.adjacency_m)
        for c in np.unique(comp):
            member = rest[comp == c]
            reach = float(off_axis[member].max()) - rim.radius_m
            rise = float(p[member, 2].max()) - rim.top_m
            if len(member) < cyl_cfg.min_rest_points or (reach <= cfg.sliver_reach_m and rise <= cfg.rise_m):
                plate[member] = True  # a sliver, or the plate's own rim top and edge
    if plate.all():
        return pieces
    pieces[plate] = 1
    return pieces
