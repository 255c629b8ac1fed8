"""Test scenes: 3–6 test objects on the table, settled, photographed, with every pair's true relations.

Objects stand on a 3 x 3 grid of cells (``row_x_m`` from near to far, ``col_y_m`` from left to right, each
jittered by ``jitter_m``) or on top of another object. Grid spacing keeps every lateral and depth offset
clearly on one side of the relation margins; a layout whose settled offsets come within ``clearance_m`` of
a margin, whose designed stack fell, or where the camera misses an object is redrawn (attempt ``k`` uses
``default_rng([seed, k])``).

Per scene object: the visual 66 comes from the scene's own depth frame (instance-labelled segment), the
audio/haptic/proprioceptive 25 from a fresh grasp and shake of that object with an approach jittered by
the scene's seed. Pairs carry both spatial vectors (first→second and second→first).

The five canonical scenes echo the paper's: (0) the correction case — a ball on a box that stands right of
another ball (Table IV); (1) a cup in front of a cylinder with a plate on its right; (2) a tool in front of
a box, a cup behind it and a plate on its left; (3) the Table V scene — a ball on a box between two cups,
another ball in front; (4) the Table III scene — two cups, two balls, a box and a cylinder. Sizes 3, 3, 4, 5,
6: 37 pairs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ...errors import InputError, SimulationError
from ...tabletop_data import Axis, FrozenMap, Scene, SceneObject, ScenePair
from .camera import DepthCamera
from .formations import horizontal_half_extents
from .mjcf import Placement, quat_wxyz_from_yaw
from .objects import ObjectSpec, adjectives_of
from .relations import RelationConfig, axis_clearance_ok, true_axes
from .trials import TrialConfig, look_at_objects, measure_interaction, spatial_vector
from .world import TabletopWorld

__all__ = ["CANONICAL_SCENES", "SceneConfig", "Slot", "build_scene", "canonical_scene", "random_scene"]


@dataclass(frozen=True)
class SceneConfig:
    """Layout and acceptance parameters of test scenes (m, s)."""

    row_x_m: tuple[float, ...] = (0.50, 0.69, 0.88)
    col_y_m: tuple[float, ...] = (0.19, 0.0, -0.19)
    jitter_m: float = 0.012
    stack_jitter_m: float = 0.003
    settle_s: float = 1.5
    stack_probability: float = 0.35
    max_attempts: int = 30
    relations: RelationConfig = field(default_factory=RelationConfig)
    trial: TrialConfig = field(default_factory=TrialConfig)


@dataclass(frozen=True)
class Slot:
    """Where a scene object goes: a grid cell (row, col) or on top of the slot with index ``on``."""

    noun: str
    cell: tuple[int, int] | None = None
    on: int | None = None


# (row 0 is nearest the robot; col 0 is leftmost, i.e. largest y)
CANONICAL_SCENES: tuple[tuple[Slot, ...], ...] = (
    (Slot("box", (1, 1)), Slot("ball", on=0), Slot("ball", (1, 0))),
    (Slot("cylinder", (1, 1)), Slot("cup", (0, 1)), Slot("plate", (1, 2))),
    (Slot("box", (1, 1)), Slot("tool", (0, 1)), Slot("cup", (2, 1)), Slot("plate", (1, 0))),
    (Slot("box", (1, 1)), Slot("ball", on=0), Slot("cup", (1, 0)), Slot("cup", (1, 2)), Slot("ball", (0, 1))),
    (
        Slot("cup", (0, 0)),
        Slot("cup", (1, 2)),
        Slot("ball", (0, 2)),
        Slot("ball", (2, 0)),
        Slot("box", (1, 1)),
        Slot("cylinder", (2, 2)),
    ),
)


def _placements(
    specs: Sequence[ObjectSpec], slots: Sequence[Slot], rng: np.random.Generator, cfg: SceneConfig
) -> list[Placement]:
    wc = cfg.trial.world
    table = wc.table_height_m + cfg.trial.drop_height_m
    out: list[Placement | None] = [None] * len(slots)
    order = sorted(range(len(slots)), key=lambda k: slots[k].on is not None)
    for k in order:
        spec, slot = specs[k], slots[k]
        span = 0.3 if spec.noun == "tool" else np.pi / 4
        yaw = float(rng.uniform(-span, span))
        if slot.on is None:
            if slot.cell is None:
                raise InputError(f"slot {k} has neither a cell nor a support")
            r, c = slot.cell
            x = cfg.row_x_m[r] + float(rng.uniform(-1, 1)) * cfg.jitter_m
            y = cfg.col_y_m[c] + float(rng.uniform(-1, 1)) * cfg.jitter_m
            out[k] = Placement(spec, (x, y, table + spec.height_m / 2), quat_wxyz_from_yaw(yaw))
        else:
            base = out[slot.on]
            if base is None:
                raise InputError(f"slot {k} stands on slot {slot.on}, which stands on another object")
            jx, jy = rng.uniform(-1, 1, 2) * cfg.stack_jitter_m
            z = base.pos[2] + base.spec.height_m / 2 + 0.002 + spec.height_m / 2
            out[k] = Placement(spec, (base.pos[0] + jx, base.pos[1] + jy, z), quat_wxyz_from_yaw(yaw))
    return [p for p in out if p is not None]


def _fits(placements: Sequence[Placement], slots: Sequence[Slot], cfg: SceneConfig) -> bool:
    """Objects in neighbouring cells must not overlap (footprints with a 1 cm gap)."""
    for a in range(len(placements)):
        for b in range(a + 1, len(placements)):
            if slots[a].on == b or slots[b].on == a:
                continue
            pa, pb = placements[a], placements[b]
            hxa, hya = horizontal_half_extents(pa.spec, 2 * float(np.arcsin(pa.quat_wxyz[3])))
            hxb, hyb = horizontal_half_extents(pb.spec, 2 * float(np.arcsin(pb.quat_wxyz[3])))
            if abs(pa.pos[0] - pb.pos[0]) < hxa + hxb + 0.01 and abs(pa.pos[1] - pb.pos[1]) < hya + hyb + 0.01:
                return False
    return True


def build_scene(
    scene_id: str,
    specs: Sequence[ObjectSpec],
    slots: Sequence[Slot],
    seed: int,
    attempt: int,
    canonical: bool,
    config: SceneConfig | None = None,
) -> Scene | None:
    """Settle, check and measure one layout; None when it is not acceptable (see the module docstring)."""
    cfg = config or SceneConfig()
    rng = np.random.default_rng([seed, 0x5C, attempt])
    placements = _placements(specs, slots, rng, cfg)
    if not _fits(placements, slots, cfg):
        return None
    world = TabletopWorld(placements, cfg.trial.world)
    world.settle(cfg.settle_s)
    ids = [s.id for s in specs]
    (x0, x1), (y0, y1) = cfg.trial.world.workspace_x_m, cfg.trial.world.workspace_y_m
    for oid in ids:
        c = world.centre(oid)
        if not (x0 < c[0] < x1 and y0 < c[1] < y1):
            return None
    for k, slot in enumerate(slots):
        if slot.on is not None and true_axes(world, ids[k], ids[slot.on], cfg.relations)[Axis.VERTICAL] != "on":
            return None
    for a in range(len(ids)):
        for b in range(a + 1, len(ids)):
            if not axis_clearance_ok(world, ids[a], ids[b], cfg.relations):
                return None
    camera = DepthCamera(world, cfg.trial.noise)
    try:
        seen = look_at_objects(camera, rng, cfg.trial, ids)
    finally:
        camera.close()
    if set(seen) != set(ids):
        return None
    objects = []
    for spec in specs:
        inter = measure_interaction(spec, np.random.default_rng([seed, 0x1A, attempt, spec.id]), cfg.trial)
        c = world.centre(spec.id)
        objects.append(
            SceneObject(
                id=spec.id,
                noun=spec.noun,
                adjectives=FrozenMap(adjectives_of(spec)),
                position=(float(c[0]), float(c[1]), float(c[2])),
                entity=_frozen(np.concatenate([seen[spec.id], inter])),
            )
        )
    pairs = []
    for a in range(len(ids)):
        for b in range(a + 1, len(ids)):
            ia, ib = ids[a], ids[b]
            pairs.append(
                ScenePair(
                    first=ia,
                    second=ib,
                    axes=FrozenMap(true_axes(world, ia, ib, cfg.relations)),
                    features=_frozen(spatial_vector(seen[ia], seen[ib])),
                    features_reversed=_frozen(spatial_vector(seen[ib], seen[ia])),
                )
            )
    return Scene(scene_id, canonical, seed, tuple(objects), tuple(pairs))


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64).copy()
    a.flags.writeable = False
    return a


def canonical_scene(
    index: int, test_objects: Sequence[ObjectSpec], seed: int, config: SceneConfig | None = None
) -> Scene:
    """Canonical scene ``index`` (0–4) with test objects of the designed nouns drawn by ``seed``."""
    cfg = config or SceneConfig()
    slots = CANONICAL_SCENES[index]
    for attempt in range(cfg.max_attempts):
        rng = np.random.default_rng([seed, 0xCA, index, attempt])
        specs: list[ObjectSpec] = []
        for slot in slots:
            pool = [s for s in test_objects if s.noun == slot.noun and s not in specs]
            if not pool:
                raise InputError(f"canonical scene {index} needs another test {slot.noun}; the test set has too few")
            specs.append(pool[int(rng.integers(len(pool)))])
        scene = build_scene(f"canonical_{index}", specs, slots, seed + 1000 * index, attempt, True, cfg)
        if scene is not None:
            return scene
    raise SimulationError(f"canonical scene {index}: no acceptable layout in {cfg.max_attempts} attempts")


_SUPPORTS = ("box", "cylinder", "plate")


def random_scene(
    scene_id: str,
    test_objects: Sequence[ObjectSpec],
    seed: int,
    min_objects: int = 3,
    max_objects: int = 6,
    config: SceneConfig | None = None,
) -> Scene:
    """A generated scene: random test objects in random cells, sometimes one stacked on a flat-topped one."""
    cfg = config or SceneConfig()
    hi = min(max_objects, len(test_objects), len(cfg.row_x_m) * len(cfg.col_y_m))
    if not 2 <= min_objects <= hi:
        raise InputError(
            f"objects per scene must satisfy 2 <= min ({min_objects}) <= max ({max_objects}); only {hi} fit "
            f"({len(test_objects)} test objects, {len(cfg.row_x_m) * len(cfg.col_y_m)} grid cells)"
        )
    for attempt in range(cfg.max_attempts):
        rng = np.random.default_rng([seed, 0x6E, attempt])
        n = int(rng.integers(min_objects, hi + 1))
        pick = rng.choice(len(test_objects), size=n, replace=False)
        specs = [test_objects[int(k)] for k in pick]
        cells = rng.choice(len(cfg.row_x_m) * len(cfg.col_y_m), size=n, replace=False)
        slots = [
            Slot(s.noun, (int(c) // len(cfg.col_y_m), int(c) % len(cfg.col_y_m)))
            for s, c in zip(specs, cells, strict=True)
        ]
        if rng.random() < cfg.stack_probability:
            supports = [
                k for k, s in enumerate(specs) if s.noun == "plate" or (s.noun in _SUPPORTS and s.min_extent_m >= 0.04)
            ]
            tops = [k for k, s in enumerate(specs) if s.noun != "plate"]
            if supports and tops:
                b = supports[int(rng.integers(len(supports)))]
                cand = [k for k in tops if k != b]
                if cand:
                    t = cand[int(rng.integers(len(cand)))]
                    slots[t] = Slot(specs[t].noun, None, b)
        scene = build_scene(scene_id, specs, slots, seed, attempt, False, cfg)
        if scene is not None:
            return scene
    raise SimulationError(f"scene {scene_id}: no acceptable layout in {cfg.max_attempts} attempts (seed {seed})")
