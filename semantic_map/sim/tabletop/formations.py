"""Training formations: two training objects placed in a relation, simulated, kept only if physics agrees.

Attempt ``j`` of relation ``r`` draws its pair and placement from ``default_rng([seed, r, j])``, so the
kept set (the first ``per_relation`` kept attempts of each relation, in attempt order) does not depend on
how attempts are spread over worker processes.

Placement, "first REL second":

- on / below: the support (second for on, first for below) stands at the pair's centre; the other object is
  set on its top with a small, human-like offset (``stack_offset_m``, Gaussian) and tilt
  (``stack_tilt_rad``), 2 mm above it;
- left / right / in_front_of / behind: the objects stand apart along the relation's axis with a gap
  ``gap_m`` (uniform; from touching, 0, to well apart) between their footprints and an offset along the
  other horizontal axis (``cross_offset_m``, uniform ±). Touching pairs matter: without them no training
  pair stands closer than ~9 cm, and the learned relations start far beyond the truth's 4 cm margin.

After ``settle_s`` the pair's truth on all three axes is taken by
:func:`semantic_map.sim.tabletop.relations.true_axes` (as for scene pairs: a "left" formation that also stands
in front is labelled so on the depth axis); the formation is **kept** when its designed relation still holds
and no object toppled (tilt change > ``max_tilt_rad``)
or drifted (> ``max_drift_m``, the top object measured relative to its support); otherwise it is discarded
with a reason. Kept formations are photographed; an object the camera cannot see discards it too
("occluded").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ...tabletop_data import Axis, relation_axis
from ...vocabulary import load_tabletop_vocabulary
from .camera import DepthCamera
from .mjcf import Placement, quat_wxyz_from_yaw
from .objects import ObjectSpec
from .relations import RelationConfig, true_axes
from .trials import TrialConfig, look_at_objects, spatial_vector
from .world import TabletopWorld

__all__ = ["FormationAttempt", "FormationConfig", "horizontal_half_extents", "random_yaw", "run_formation_attempt"]


@dataclass(frozen=True)
class FormationConfig:
    """Parameters of formation placement and of the keep/discard decision (m, rad, s)."""

    per_relation: int = 100
    settle_s: float = 1.2
    gap_m: tuple[float, float] = (0.0, 0.28)  # from touching to well apart, as people set objects down
    cross_offset_m: float = 0.18
    centre_jitter_m: tuple[float, float] = (0.06, 0.10)  # pair centre around the workspace centre (x, y)
    stack_offset_m: float = 0.008
    stack_tilt_rad: float = 0.05
    max_drift_m: float = 0.03
    max_tilt_rad: float = 0.35
    relations: RelationConfig = field(default_factory=RelationConfig)


@dataclass(frozen=True)
class FormationAttempt:
    """One attempt; ``features`` is None unless kept. ``axes`` is the truth of "first REL second" on every
    axis after settling (:func:`~semantic_map.sim.tabletop.relations.true_axes`; None when the pair did not
    fit the table and was never simulated)."""

    relation: str
    index: int
    first: int
    second: int
    kept: bool
    reason: str
    features: np.ndarray | None
    axes: dict[Axis, str] | None = None


def horizontal_half_extents(spec: ObjectSpec, yaw_rad: float) -> tuple[float, float]:
    """Half extents along x and y of the object's footprint after a yaw rotation."""
    c, s = abs(math.cos(yaw_rad)), abs(math.sin(yaw_rad))
    if spec.noun in ("ball", "cylinder") or (spec.round_section and spec.noun == "plate"):
        r = spec.width_m / 2
        return r, r
    return 0.5 * (spec.length_m * c + spec.width_m * s), 0.5 * (spec.length_m * s + spec.width_m * c)


def random_yaw(spec: ObjectSpec, rng: np.random.Generator) -> float:
    """A uniform yaw for setting ``spec`` down: within ±0.3 rad for a tool, ±π/4 otherwise."""
    span = 0.3 if spec.noun == "tool" else math.pi / 4
    return float(rng.uniform(-span, span))


def _tilted_quat(yaw: float, tilt: float, azimuth: float) -> tuple[float, float, float, float]:
    """Yaw, then a small rotation ``tilt`` about the horizontal axis at ``azimuth``."""
    qy = np.array(quat_wxyz_from_yaw(yaw))
    ax = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
    qt = np.array([math.cos(tilt / 2), *(math.sin(tilt / 2) * ax)])
    w1, x1, y1, z1 = qt
    w2, x2, y2, z2 = qy
    q = np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )
    q /= np.linalg.norm(q)
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


def place_pair(
    first: ObjectSpec,
    second: ObjectSpec,
    relation: str,
    rng: np.random.Generator,
    trial: TrialConfig,
    config: FormationConfig,
) -> list[Placement]:
    """Initial placements of "first REL second"."""
    wc = trial.world
    cx = wc.table_centre_x_m - 0.02 + float(rng.uniform(-1, 1)) * config.centre_jitter_m[0]
    cy = float(rng.uniform(-1, 1)) * config.centre_jitter_m[1]
    table = wc.table_height_m + trial.drop_height_m
    yaw1, yaw2 = random_yaw(first, rng), random_yaw(second, rng)
    if relation in ("on", "below"):
        base, top = (second, first) if relation == "on" else (first, second)
        yb, yt = (yaw2, yaw1) if relation == "on" else (yaw1, yaw2)
        off = np.clip(rng.normal(0.0, config.stack_offset_m, 2), -2 * config.stack_offset_m, 2 * config.stack_offset_m)
        tilt = float(rng.uniform(0, config.stack_tilt_rad))
        az = float(rng.uniform(-math.pi, math.pi))
        pb = Placement(base, (cx, cy, table + base.height_m / 2), quat_wxyz_from_yaw(yb))
        zt = table + base.height_m + 0.002 + top.height_m / 2 + 0.5 * math.sin(tilt) * top.footprint_radius_m
        pt = Placement(top, (cx + float(off[0]), cy + float(off[1]), zt), _tilted_quat(yt, tilt, az))
        return [pb, pt] if base is first else [pt, pb]
    hx1, hy1 = horizontal_half_extents(first, yaw1)
    hx2, hy2 = horizontal_half_extents(second, yaw2)
    gap = float(rng.uniform(*config.gap_m))
    cross = float(rng.uniform(-1, 1)) * config.cross_offset_m
    axis = relation_axis(relation)
    sign = 1.0 if relation in ("left", "behind") else -1.0
    if axis is Axis.LATERAL:
        d = sign * (hy1 + hy2 + gap)
        p1, p2 = (cx + cross / 2, cy + d / 2), (cx - cross / 2, cy - d / 2)
    else:
        d = sign * (hx1 + hx2 + gap)
        p1, p2 = (cx + d / 2, cy + cross / 2), (cx - d / 2, cy - cross / 2)
    return [
        Placement(first, (p1[0], p1[1], table + first.height_m / 2), quat_wxyz_from_yaw(yaw1)),
        Placement(second, (p2[0], p2[1], table + second.height_m / 2), quat_wxyz_from_yaw(yaw2)),
    ]


def _fit_workspace(placements: list[Placement], trial: TrialConfig, margin_m: float = 0.01) -> list[Placement] | None:
    """Shift the pair (rigidly) into the workspace; None if it is larger than the workspace."""
    (x0, x1), (y0, y1) = trial.world.workspace_x_m, trial.world.workspace_y_m
    lo = np.min(
        [[p.pos[0] - p.spec.footprint_radius_m, p.pos[1] - p.spec.footprint_radius_m] for p in placements], axis=0
    )
    hi = np.max(
        [[p.pos[0] + p.spec.footprint_radius_m, p.pos[1] + p.spec.footprint_radius_m] for p in placements], axis=0
    )
    shift = np.zeros(2)
    for k, (a, b) in enumerate(((x0 + margin_m, x1 - margin_m), (y0 + margin_m, y1 - margin_m))):
        if hi[k] - lo[k] > b - a:
            return None
        shift[k] = max(0.0, a - lo[k]) - max(0.0, hi[k] - b)
    return [replace(p, pos=(p.pos[0] + shift[0], p.pos[1] + shift[1], p.pos[2])) for p in placements]


def run_formation_attempt(
    relation: str,
    index: int,
    train: list[ObjectSpec],
    seed: int,
    trial: TrialConfig | None = None,
    config: FormationConfig | None = None,
) -> FormationAttempt:
    """Place, simulate and judge one formation attempt; photograph it when kept."""
    tc = trial or TrialConfig()
    fc = config or FormationConfig()
    r_idx = load_tabletop_vocabulary().spatial_relations.index(relation)
    rng = np.random.default_rng([seed, 0xF0, r_idx, index])
    i, j = rng.choice(len(train), size=2, replace=False)
    first, second = train[int(i)], train[int(j)]
    placed = _fit_workspace(place_pair(first, second, relation, rng, tc, fc), tc)
    if placed is None:
        return FormationAttempt(relation, index, first.id, second.id, False, "does not fit the table", None)
    placements = placed
    world = TabletopWorld(placements, tc.world)
    world.sync()
    start = {p.spec.id: (world.centre(p.spec.id), world.tilt_rad(p.spec.id)) for p in placements}
    world.settle(fc.settle_s)
    axes = true_axes(world, first.id, second.id, fc.relations)
    reason = _judge(world, first.id, second.id, relation, axes, start, fc)
    if reason:
        return FormationAttempt(relation, index, first.id, second.id, False, reason, None, axes)
    camera = DepthCamera(world, tc.noise)
    try:
        seen = look_at_objects(camera, rng, tc, [first.id, second.id])
    finally:
        camera.close()
    if first.id not in seen or second.id not in seen:
        return FormationAttempt(relation, index, first.id, second.id, False, "occluded", None, axes)
    return FormationAttempt(
        relation, index, first.id, second.id, True, "", spatial_vector(seen[first.id], seen[second.id]), axes
    )


def _judge(
    world: TabletopWorld,
    first: int,
    second: int,
    relation: str,
    axes: dict[Axis, str],
    start: dict[int, tuple[np.ndarray, float]],
    fc: FormationConfig,
) -> str:
    axis = relation_axis(relation)
    for oid in (first, second):
        rolls = world.spec(oid).noun == "ball"  # a ball turns as it rolls; it cannot topple
        if not rolls and abs(world.tilt_rad(oid) - start[oid][1]) > fc.max_tilt_rad:
            return "toppled"
    if relation in ("on", "below"):
        base, top = (second, first) if relation == "on" else (first, second)
        if axes[Axis.VERTICAL] != relation:
            return "fell off"
        moved_base = float(np.linalg.norm((world.centre(base) - start[base][0])[:2]))
        rel_now = world.centre(top) - world.centre(base)
        rel_start = start[top][0] - start[base][0]
        if moved_base > fc.max_drift_m:
            return "support rolled away"
        if float(np.linalg.norm((rel_now - rel_start)[:2])) > fc.max_drift_m:
            return "slid on its support"
        return ""
    if axes[axis] != relation:
        return "relation lost"
    for oid in (first, second):
        if float(np.linalg.norm((world.centre(oid) - start[oid][0])[:2])) > fc.max_drift_m:
            return "rolled away"
        if not world.touches_table(oid):
            return "not on the table"
    return ""
