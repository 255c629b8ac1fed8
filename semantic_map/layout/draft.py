"""A room under construction: candidate objects with inclusion keys, and turning a selection into a layout.

Every object the furnishing code places is a *candidate* with an inclusion key. Mandatory candidates (a
group's anchor, the first two objects of a group concept) have key ``MANDATORY`` and are always kept; an
optional one drawn with probability p gets key ``u / p`` with ``u ~ U(0, 1)``, so "key < 1" reproduces the
independent draws, and a threshold other than 1 adds or removes the most marginal objects first. All
candidates are placed without collisions, so any selection is a valid room. Objects resting on another
(a mouse on a mousepad) drop onto the surface below when their support is not selected.

The recorded order is the order a robot sees the objects on a walk: a loop ``walk_margin_m`` inside the
walls, from the main door, in a drawn direction; each object is seen at the walk position nearest to it
plus a Gaussian jitter of ``walk_jitter_m``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..records import LabelledObject, LabelledPlace
from .geometry import RoomGeometry, box_at
from .params import LayoutParams
from .records import Door, Fixture, PlacedObject, RoomLayout, RoomPlan

__all__ = ["MANDATORY", "Candidate", "RoomDraft"]

MANDATORY = -1.0
Vec3 = tuple[float, float, float]


@dataclass
class Candidate:
    """A placed object that may or may not be selected."""

    label: str
    group: int | None  # index into RoomDraft.group_concepts
    xy: tuple[float, float]
    z_base: float  # bottom height when resting on its surface (its support absent)
    size: Vec3
    yaw: float
    key: float
    support: int | None = None  # candidate index of the object it rests on
    walk_noise: float = 0.0  # standard normal draw, scaled by walk_jitter_m

    @property
    def mandatory(self) -> bool:
        return self.key == MANDATORY


class RoomDraft:
    """Collects the candidates, fixtures and doors of one room."""

    def __init__(self, plan: RoomPlan, params: LayoutParams, rng: np.random.Generator) -> None:
        self.plan = plan
        self.params = params
        self.rng = rng
        self.geo = RoomGeometry(plan.width_m, plan.length_m)
        self.candidates: list[Candidate] = []
        self.group_concepts: list[str] = []
        self.fixtures: list[tuple[Fixture, int | None]] = []  # (fixture, candidate whose absence it needs)
        self.doors: list[Door] = []
        self.walk_direction = 1 if rng.random() < 0.5 else -1
        self.attempt = 0  # which attempt of the room builder produced this draft

    # --- building ---
    def new_group(self, concept: str) -> int:
        self.group_concepts.append(concept)
        return len(self.group_concepts) - 1

    def concept_of(self, group: int | None) -> str | None:
        return None if group is None else self.group_concepts[group]

    def optional_key(self, concept: str, label: str) -> float:
        return self.key_for(self.params.optional_probability(concept, label))

    def core_key(self) -> float:
        return self.key_for(self.params.core_probability)

    def key_for(self, p: float) -> float:
        u = float(self.rng.random())
        return u / p if p > 0 else math.inf

    def yaw_jitter(self, scale: float = 1.0) -> float:
        """A yaw offset drawn from U(-j, j), j = scale * yaw_jitter_rad."""
        j = self.params.yaw_jitter_rad * scale
        return float(self.rng.uniform(-j, j))

    def jitter_size(self, label: str, base: Vec3 | None = None) -> Vec3:
        from .catalog import SIZE_M

        w, d, h = base if base is not None else SIZE_M[label]
        j = self.params.size_jitter
        f = self.rng.uniform(1 - j, 1 + j, size=3)
        return (float(w * f[0]), float(d * f[1]), float(h * f[2]))

    def add(self, label: str, group: int | None, xy: tuple[float, float], z_base: float, size: Vec3, yaw: float,
            key: float, support: int | None = None) -> int:
        """Add a candidate; returns its index."""
        noise = float(self.rng.standard_normal())
        self.candidates.append(Candidate(label, group, (float(xy[0]), float(xy[1])), float(z_base), size,
                                         float(yaw), float(key), support, noise))
        return len(self.candidates) - 1

    def add_fixture(self, name: str, xy: tuple[float, float], z0: float, size: Vec3, yaw: float,
                    occupy: bool = True, unless: int | None = None) -> None:
        """A fixture box (bottom at z0); with ``unless`` it is built only when that candidate is left out."""
        self.fixtures.append((Fixture(name, (float(xy[0]), float(xy[1]), z0 + size[2] / 2), size, yaw), unless))
        if occupy:
            self.geo.occupy(box_at(xy[0], xy[1], z0, *size, yaw))

    def grouped_positions(self, exclude_group: int | None = None) -> np.ndarray:
        """xy of all grouped candidates except those of ``exclude_group`` (for group clearance)."""
        pts = [c.xy for c in self.candidates if c.group is not None and c.group != exclude_group]
        return np.asarray(pts, dtype=float).reshape(-1, 2)

    # --- selecting and finishing ---
    def natural_selection(self, threshold: float = 1.0) -> list[bool]:
        return [c.key < threshold for c in self.candidates]

    def _bottom(self, i: int, selected: Sequence[bool]) -> float:
        c = self.candidates[i]
        if c.support is None:
            return c.z_base
        below = self._bottom(c.support, selected)
        return below + self.candidates[c.support].size[2] if selected[c.support] else below

    def _selected_support(self, i: int, selected: Sequence[bool]) -> int | None:
        s = self.candidates[i].support
        while s is not None and not selected[s]:
            s = self.candidates[s].support
        return s

    def walk_coordinate(self, x: float, y: float) -> float:
        """Distance along the recording walk (from the main door) at which (x, y) is passed."""
        W, D = self.plan.width_m, self.plan.length_m
        m = max(0.2, min(self.params.walk_margin_m, W / 2 - 0.2, D / 2 - 0.2))
        a, b = W - 2 * m, D - 2 * m
        perimeter = 2 * (a + b)
        door = self.doors[0].position_xy if self.doors else (W / 2, 0.0)
        s = _loop_arc(x - m, y - m, a, b)
        s0 = _loop_arc(door[0] - m, door[1] - m, a, b)
        return ((s - s0) * self.walk_direction) % perimeter

    def finalize(self, selected: Sequence[bool], place_id: str, split: str, origin_xy: tuple[float, float],
                 seed: int) -> RoomLayout:
        if len(selected) != len(self.candidates):
            raise ValueError("selection length differs from the candidate count")
        for i, c in enumerate(self.candidates):
            if c.mandatory and not selected[i]:
                raise ValueError(f"mandatory candidate {i} ({c.label}) not selected")
        idx = [i for i, s in enumerate(selected) if s]
        jitter = self.params.walk_jitter_m
        t = {i: self.walk_coordinate(*self.candidates[i].xy) + jitter * self.candidates[i].walk_noise for i in idx}
        order = sorted(idx, key=lambda i: (t[i], i))
        new_id = {i: k for k, i in enumerate(order)}
        group_id: dict[int, int] = {}
        ox, oy = float(origin_xy[0]), float(origin_xy[1])
        nd = self.params.position_decimals
        labelled: list[LabelledObject] = []
        placed: list[PlacedObject] = []
        for i in order:
            c = self.candidates[i]
            gid = None
            if c.group is not None:
                gid = group_id.setdefault(c.group, len(group_id))
            z = self._bottom(i, selected) + c.size[2] / 2
            pos = (round(c.xy[0] + ox, nd), round(c.xy[1] + oy, nd), round(z, nd))
            concept = self.concept_of(c.group)
            labelled.append(LabelledObject(new_id[i], c.label, pos, gid, concept))
            sup = self._selected_support(i, selected)
            size = (round(c.size[0], nd), round(c.size[1], nd), round(c.size[2], nd))
            placed.append(PlacedObject(new_id[i], c.label, pos, size, round(c.yaw, 4), gid, concept,
                                       None if sup is None else new_id[sup]))
        W, D = self.plan.width_m, self.plan.length_m
        polygon = tuple((round(ox + px, nd), round(oy + py, nd)) for px, py in ((0, 0), (W, 0), (W, D), (0, D)))
        place = LabelledPlace(place_id, self.plan.place_type, split, tuple(labelled), polygon)
        doors = tuple(Door((round(d.position_xy[0] + ox, nd), round(d.position_xy[1] + oy, nd)), d.wall, d.width_m,
                           d.inward_yaw_rad) for d in self.doors)
        fixtures = tuple(
            Fixture(f.name, (round(f.position[0] + ox, nd), round(f.position[1] + oy, nd), round(f.position[2], nd)),
                    (round(f.size_m[0], nd), round(f.size_m[1], nd), round(f.size_m[2], nd)), round(f.yaw_rad, 4))
            for f, unless in self.fixtures if unless is None or not selected[unless]
        )
        return RoomLayout(place, tuple(placed), doors, fixtures, self.plan, (ox, oy), seed)


def _loop_arc(x: float, y: float, a: float, b: float) -> float:
    """Arc length (counter-clockwise from the corner (0, 0)) of the point of the a x b loop nearest (x, y)."""
    cx, cy = min(max(x, 0.0), a), min(max(y, 0.0), b)
    if 0.0 < x < a and 0.0 < y < b:  # inside the loop: project onto the nearest side
        dists = (y, a - x, b - y, x)
        side = int(np.argmin(dists))
        cx, cy = ((x, 0.0), (a, y), (x, b), (0.0, y))[side]
    if cy <= 0.0 and cx < a:
        return cx
    if cx >= a and cy < b:
        return a + cy
    if cy >= b and cx > 0.0:
        return a + b + (a - cx)
    return 2 * a + b + (b - cy)
