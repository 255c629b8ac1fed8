"""Test scenes: 3–6 test objects on the table, settled, photographed, with every pair's true relations.

Objects stand where the scene's layout puts them (:mod:`.layout`): on a 3 x 3 grid clear of the relation
margins (the clean regime, :class:`SceneConfig` default) or anywhere on the table, touching, a ball sometimes
dropped into a cup (:func:`realistic_scene_config`); either may stack one object on another. A layout whose
footprints overlap, that left the workspace, whose designed stack fell, whose settled offsets come within
``clearance_m`` of a margin (when ``require_clearance``), or where the camera misses an object is redrawn
(attempt ``k`` draws from its own seeds, ``[seed, ..., k]``).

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
from dataclasses import replace

import numpy as np

from ...errors import InputError, SimulationError
from ...tabletop_data import Axis, FrozenMap, Scene, SceneObject, ScenePair
from .camera import DepthCamera
from .layout import Layout, SceneConfig, Slot, ball_fits_cup, fits, place_slots
from .objects import ObjectSpec, adjectives_of
from .relations import axis_clearance_ok, true_axes
from .trials import look_at_objects, measure_interaction, spatial_vector
from .world import TabletopWorld

__all__ = [
    "CANONICAL_SCENES",
    "Layout",
    "SceneConfig",
    "Slot",
    "build_scene",
    "canonical_scene",
    "random_scene",
    "realistic_scene_config",
]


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


def settled_world(
    specs: Sequence[ObjectSpec], slots: Sequence[Slot], rng: np.random.Generator, cfg: SceneConfig
) -> TabletopWorld | None:
    """Place ``specs`` in ``slots`` and let the world settle; None when the layout does not fit, an object left
    the workspace or a designed stack fell."""
    placements = place_slots(specs, slots, rng, cfg)
    if placements is None or not fits(placements, slots, cfg):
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
    return world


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
    world = settled_world(specs, slots, rng, cfg)
    if world is None:
        return None
    ids = [s.id for s in specs]
    if cfg.require_clearance:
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


def realistic_scene_config(base: SceneConfig | None = None) -> SceneConfig:
    """The realistic regime over ``base`` (default :class:`SceneConfig`): free placement with no clearance
    redraw, 40 % of objects set against another, footprints only 3 mm apart otherwise, a stack in half the
    scenes (cups and tools may carry things too), a ball dropped into a cup when one fits (60 %), and depth
    noise at the Kinect v1's figure (sigma 1.5 mm x depth^2, Khoshelham & Elberink 2012) instead of the
    quieter default sensor."""
    cfg = base or SceneConfig()
    trial = replace(cfg.trial, noise=replace(cfg.trial.noise, noise_std_at_1m_m=0.0015))
    return replace(
        cfg,
        layout=Layout.FREE,
        min_gap_m=0.003,
        touch_probability=0.4,
        inside_probability=0.6,
        stack_probability=0.5,
        support_nouns=("box", "cylinder", "plate", "cup", "tool"),
        require_clearance=False,
        trial=trial,
    )


def _stack_slots(specs: Sequence[ObjectSpec], slots: list[Slot], rng: np.random.Generator, cfg: SceneConfig) -> None:
    """Put one object on a flat-topped support (in place)."""
    supports = [
        k
        for k, s in enumerate(specs)
        if s.noun in cfg.support_nouns and (s.noun == "plate" or s.min_extent_m >= cfg.min_support_extent_m)
    ]
    tops = [k for k, s in enumerate(specs) if s.noun != "plate"]
    if supports and tops:
        b = supports[int(rng.integers(len(supports)))]
        cand = [k for k in tops if k != b]
        if cand:
            t = cand[int(rng.integers(len(cand)))]
            slots[t] = Slot(specs[t].noun, None, b)


def free_slots(specs: Sequence[ObjectSpec], rng: np.random.Generator, cfg: SceneConfig) -> list[Slot]:
    slots = []
    for k, s in enumerate(specs):
        touch = int(rng.integers(k)) if k and rng.random() < cfg.touch_probability else None
        slots.append(Slot(s.noun, free=True, touch=touch))
    if rng.random() < cfg.stack_probability:
        _stack_slots(specs, slots, rng, cfg)
    if rng.random() < cfg.inside_probability:
        busy = {k for k, sl in enumerate(slots) if sl.on is not None} | {sl.on for sl in slots if sl.on is not None}
        pairs = [
            (b, c)
            for b in range(len(specs))
            for c in range(len(specs))
            if b not in busy and c not in busy and ball_fits_cup(specs[b], specs[c], cfg)
        ]
        if pairs:
            b, c = pairs[int(rng.integers(len(pairs)))]
            slots[b] = Slot(specs[b].noun, inside=c)
    return slots


def random_scene(
    scene_id: str,
    test_objects: Sequence[ObjectSpec],
    seed: int,
    min_objects: int = 3,
    max_objects: int = 6,
    config: SceneConfig | None = None,
) -> Scene:
    """A generated scene: random test objects in random cells (``grid``) or spots (``free``), sometimes one
    stacked on a flat-topped one, in the free layout sometimes a ball in a cup."""
    cfg = config or SceneConfig()
    cells = len(cfg.row_x_m) * len(cfg.col_y_m)
    hi = min(max_objects, len(test_objects), cells if cfg.layout is Layout.GRID else len(test_objects))
    if not 2 <= min_objects <= hi:
        raise InputError(
            f"objects per scene must satisfy 2 <= min ({min_objects}) <= max ({max_objects}); only {hi} fit "
            f"({len(test_objects)} test objects, {cells} grid cells)"
        )
    for attempt in range(cfg.max_attempts):
        rng = np.random.default_rng([seed, 0x6E, attempt])
        n = int(rng.integers(min_objects, hi + 1))
        pick = rng.choice(len(test_objects), size=n, replace=False)
        specs = [test_objects[int(k)] for k in pick]
        if cfg.layout is Layout.FREE:
            slots = free_slots(specs, rng, cfg)
        else:
            chosen = rng.choice(cells, size=n, replace=False)
            slots = [
                Slot(s.noun, (int(c) // len(cfg.col_y_m), int(c) % len(cfg.col_y_m)))
                for s, c in zip(specs, chosen, strict=True)
            ]
            if rng.random() < cfg.stack_probability:
                _stack_slots(specs, slots, rng, cfg)
        scene = build_scene(scene_id, specs, slots, seed, attempt, False, cfg)
        if scene is not None:
            return scene
    raise SimulationError(f"scene {scene_id}: no acceptable layout in {cfg.max_attempts} attempts (seed {seed})")
