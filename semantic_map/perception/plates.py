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

The cut models the plate as its rim and its floor. The floor's height is the median of the upward-facing voxels
(normal within ``floor_tilt_deg`` of +z) lying more than ``rim_width_m`` inside the circle and no higher than the
rim's top (the wall's highest inlier), when there are ``min_floor_points`` of them. The plate is every voxel within
``cylinder.piece_margin_m`` of the circle (horizontally) up to the rim's top plus ``cylinder.top_margin_m``, but for
what lies over the floor (more than ``rim_width_m`` inside) higher than ``floor_margin_m`` above it. The rest falls
into connected pieces (voxels closer than ``cylinder.adjacency_m``); a piece goes back to the plate

- when it lies mostly over the floor and has under ``min_floor_object_points`` voxels or rises less than
  ``floor_rise_m`` off the floor (the floor's noise): a small ball on the floor shows only a few dozen voxels;
- when it lies at or outside the rim and has under ``cylinder.min_rest_points`` voxels, or reaches at most
  ``sliver_reach_m`` out of the circle and at most ``rise_m`` over the rim's top (the plate's own rim top and
  outer edge, which the wall's inliers stop a few mm short of).

What rests on the plate rises off its floor or over its rim; what stands beside it reaches well out of it. The cut
is made only when something is left; one plate per segment. (A square plate has no circle: it is not cut.)
:func:`find_plate` gives the plate's voxels themselves: the frame pipeline's concave split leaves alone a segment
that is one whole plate (the crease where its floor meets its rim is concave, and cut there a plate seen alone
fell in two: on the 500 development frames two such fragments are gone with the guard, 161_004 and 193_004, and no
segment is made worse; seeds 201-230 are unchanged).

The parameters were set on the depth frames of development seeds 101-200 (robot regime, 500 frames, after the
rim cut): merged segments 59 -> 50, fragments 30 -> 31 (9 merges freed: five tools, two boxes and two small balls
against, across or on a plate; one fragment gone; a plate leaves a piece, and another plate's piece, which lay in a
tool's segment, is cut out of it as a percept of its own). The floor rule was added last, on the same frames
(merged 52 -> 50, fragments unchanged). On seeds 201-230, not looked at while setting them: merged 19 -> 17,
fragments 13 -> 15 (a plate, a box and a tool in one segment and a ball on a plate freed; a plate's piece and a
cup's piece become fragments). Pure numpy/scipy; deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .cylinders import CylinderSplit, accept_wall, best_cylinder
from .shape_fit import connected_parts, segment_arrays

__all__ = ["PlateSplit", "find_plate", "low_rim", "plate_pieces", "split_plates"]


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
    # the plate's floor: its upward-facing voxels (normal within floor_tilt_deg of +z) inside the rim (more than
    # rim_width_m inside the circle), their median height when there are min_floor_points of them (else the floor
    # is taken at the rim's top: nothing on it is cut)
    rim_width_m: float = 0.012
    floor_tilt_deg: float = 25.0
    min_floor_points: int = 10
    floor_margin_m: float = 0.006
    min_floor_object_points: int = 12
    floor_rise_m: float = 0.008
    # the vote, the fit and the wall tests (see the module docstring for the radii and the shares)
    cylinder: CylinderSplit = field(default_factory=_plate_cylinder)

    def __post_init__(self) -> None:
        lengths = (
            self.foot_m,
            self.sliver_reach_m,
            self.rise_m,
            self.rim_width_m,
            self.floor_margin_m,
            self.floor_rise_m,
        )
        if min(lengths) < 0:
            raise InputError(
                "PlateSplit: foot_m, sliver_reach_m, rise_m, rim_width_m, floor_margin_m and floor_rise_m must be "
                f">= 0; got {lengths}"
            )
        if not 0 < self.floor_tilt_deg < 90 or self.min_floor_points < 1 or self.min_floor_object_points < 1:
            raise InputError(
                "PlateSplit: floor_tilt_deg must lie in (0, 90), min_floor_points and min_floor_object_points be "
                f">= 1; got {self.floor_tilt_deg}, {self.min_floor_points}, {self.min_floor_object_points}"
            )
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
    p, n = segment_arrays(points, normals, "split_plates")
    return plate_pieces(find_plate(p, n, config), len(p))


def plate_pieces(plate: np.ndarray | None, count: int) -> np.ndarray:
    """:func:`split_plates`' piece labels from :func:`find_plate`'s reading of a segment of ``count`` voxels: the
    plate 1 and the rest 0, all zeros when there is no plate or nothing but the plate."""
    pieces = np.zeros(count, dtype=np.intp)
    if plate is not None and not plate.all():
        pieces[plate] = 1
    return pieces


def find_plate(points: np.ndarray, normals: np.ndarray, config: PlateSplit | None = None) -> np.ndarray | None:
    """Which of the segment's voxels are the plate's (its rim and floor, the slivers given back to it), or None
    when the segment holds no plate's rim; all True when the segment is one plate."""
    cfg = config or PlateSplit()
    p, n = segment_arrays(points, normals, "find_plate")
    cyl_cfg = cfg.cylinder
    rim = best_cylinder(
        p, n, cyl_cfg, accept=lambda q, m, wall, idx, centre, radius, _: low_rim(q, m, wall, idx, centre, radius, cfg)
    )
    if rim is None:
        return None
    off_axis = np.linalg.norm(p[:, :2] - rim.axis_xy, axis=1)
    inner = off_axis < rim.radius_m - cfg.rim_width_m  # over the plate's floor, inside its rim
    floor_up = inner & (n[:, 2] > np.cos(np.radians(cfg.floor_tilt_deg))) & (p[:, 2] <= rim.top_m)
    floor = float(np.median(p[floor_up, 2])) if floor_up.sum() >= cfg.min_floor_points else rim.top_m
    plate = (off_axis <= rim.radius_m + cyl_cfg.piece_margin_m) & (p[:, 2] <= rim.top_m + cyl_cfg.top_margin_m)
    plate &= ~inner | (p[:, 2] <= floor + cfg.floor_margin_m)
    rest = np.flatnonzero(~plate)
    if len(rest):
        comp = connected_parts(p[rest], cyl_cfg.adjacency_m)
        for c in np.unique(comp):
            member = rest[comp == c]
            if np.mean(inner[member]) >= 0.5:  # on the floor: an object if it is big enough and rises off it
                off = len(member) >= cfg.min_floor_object_points and p[member, 2].max() - floor >= cfg.floor_rise_m
            else:  # at or outside the rim: an object if it reaches out of it or rises over it
                reach = float(off_axis[member].max()) - rim.radius_m
                rise = float(p[member, 2].max()) - rim.top_m
                off = len(member) >= cyl_cfg.min_rest_points and (reach > cfg.sliver_reach_m or rise > cfg.rise_m)
            if not off:
                plate[member] = True  # a sliver, the plate's own rim top and edge, or noise over its floor
    return np.asarray(plate)
