"""Robot-regime test scenes: the table seen as the robot sees it (``evaluate tabletop --regime robot``).

Against the realistic regime (:func:`.scenes.realistic_scene_config`) a robot-regime scene

- is **segmented by the perception pipeline itself**: plane removal and DBSCAN, the path the training objects
  are seen through (:func:`semantic_map.perception.visual.perceive_frame` without instance masks), then the
  stack split (``stacks``), the cut of a cup from under what rests on its rim (``rims``,
  :func:`semantic_map.perception.rims.split_rims`), the cut of a plate out of what touches or rests on it
  (``plates``, :func:`semantic_map.perception.plates.split_plates`) and the concave-boundary split (``convexity``,
  :func:`semantic_map.perception.convexity.split_concave`), then the join of the pieces of one object
  (``amodal``, :func:`semantic_map.perception.amodal.join_pieces`: a partly hidden object seen on both sides
  of its occluder, a cup's handle behind or beside its wall), then the ball cut (``spheres``,
  :func:`semantic_map.perception.spheres.split_spheres`: a ball in a cup, on a plate or against another
  object, found by its sphere) and the cylinder cut (``cylinders``,
  :func:`semantic_map.perception.cylinders.split_cylinders`: an upright cylinder or cup against a neighbour or
  in a stack, found by its wall), and last the seam cut (``seams``, :func:`semantic_map.perception.seams.split_seams`:
  what rests on a flat-walled object, a box on a square cup or a ball in one, cut where the lower object's flat
  walls end). Touching objects, stacks and balls in cups the splits
  miss stay one segment, a piece the join misses stays a percept of its own;
  every segment is a percept (:class:`semantic_map.tabletop_data.percepts.PerceivedScene`), scored against
  the true objects by point-ownership majority (:mod:`semantic_map.web.percept_scoring`);
- **keeps partly occluded objects**: a layout is redrawn only when some object is hidden by more than
  ``max_hidden_fraction`` (default a half) of its silhouette, measured against a render of that object alone;
- holds **6-20 objects** (``min_objects``, ``max_objects``) on a wider stretch of the table, a cluttered one:
  objects set against one another, a stack, a ball dropped into a cup;
- has **Kinect v1 depth noise** (1.5 mm x depth², the realistic regime's);
- uses **unseen instances**: the objects of each run are a fresh catalogue (:func:`fresh_objects`, drawn by
  the run's seed: new sizes, materials, fills and rattles within each noun), never the training objects.

A segment made only of table points (plane-fit residue, no object pixel) is not a percept. The robot grasps
and shakes each object once (the object a percept mostly holds; all of a split object's fragments share that
measurement). The relation truth is that of the other regimes (:func:`.relations.true_axes` on the settled
world). Queries are drawn on the true objects (:func:`.queries.scene_queries`).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ...errors import InputError, SimulationError
from ...perception.amodal import AmodalJoin
from ...perception.convexity import ConvexSplit
from ...perception.cylinders import CylinderSplit
from ...perception.plates import PlateSplit
from ...perception.rims import RimSplit
from ...perception.seams import SeamSplit
from ...perception.spheres import SphereSplit
from ...perception.stacks import StackSplit
from ...perception.visual import perceive_frame
from ...tabletop_data import Axis, FrozenMap, Query, Scene, SceneObject, ScenePair
from ...tabletop_data.percepts import PerceivedScene
from ...vocabulary import load_tabletop_vocabulary
from .camera import DepthCamera
from .generate import scene_seed
from .layout import SceneConfig, Slot
from .objects import ObjectSpec, adjectives_of, build_catalogue
from .queries import scene_queries
from .relations import true_axes
from .scenes import free_slots, realistic_scene_config, settled_world
from .trials import measure_interaction, spatial_vector
from .world import TabletopWorld

__all__ = [
    "RobotRegime",
    "build_robot_scene",
    "fresh_objects",
    "generate_robot_scenes",
    "robot_regime",
    "robot_scene",
    "robot_scene_config",
    "visible_fractions",
]

_AWAY_M = 50.0  # where objects are parked while another is rendered alone (far outside the view)


@dataclass(frozen=True)
class RobotRegime:
    """Parameters of robot-regime scenes (see the module docstring); ``scene`` is the layout and sensing."""

    scene: SceneConfig = field(default_factory=lambda: robot_scene_config())
    min_objects: int = 6
    max_objects: int = 20
    max_hidden_fraction: float = 0.5
    stacks: StackSplit | None = field(default_factory=StackSplit)
    convexity: ConvexSplit | None = field(default_factory=ConvexSplit)
    amodal: AmodalJoin | None = field(default_factory=AmodalJoin)
    spheres: SphereSplit | None = field(default_factory=SphereSplit)
    cylinders: CylinderSplit | None = field(default_factory=CylinderSplit)
    rims: RimSplit | None = field(default_factory=RimSplit)
    plates: PlateSplit | None = field(default_factory=PlateSplit)
    seams: SeamSplit | None = field(default_factory=SeamSplit)

    def __post_init__(self) -> None:
        if not 2 <= self.min_objects <= self.max_objects:
            raise InputError(
                f"robot regime: objects per scene must satisfy 2 <= min ({self.min_objects}) <= max "
                f"({self.max_objects})"
            )
        if not 0.0 <= self.max_hidden_fraction < 1.0:
            raise InputError(f"robot regime: max_hidden_fraction must lie in [0, 1), got {self.max_hidden_fraction}")


def robot_scene_config(base: SceneConfig | None = None) -> SceneConfig:
    """The realistic regime's sensing and placement on a wider stretch of the table (room for 20 objects):
    free-standing footprints at least 1.5 cm apart (a little beyond the DBSCAN radius), 15 % of the objects set
    against another, a stack in half the scenes, a ball dropped into a fitting cup in a third."""
    cfg = realistic_scene_config(base)
    return replace(
        cfg,
        free_x_m=(0.44, 0.96),
        free_y_m=(-0.30, 0.30),
        min_gap_m=0.015,
        touch_probability=0.15,
        inside_probability=0.3,
        stack_probability=0.5,
        max_attempts=60,
    )


def robot_regime() -> RobotRegime:
    """The default robot regime."""
    return RobotRegime()


def fresh_objects(seed: int) -> tuple[ObjectSpec, ...]:
    """The 60 objects of a catalogue drawn for ``seed`` (never catalogue 0, the training objects')."""
    cat = 1 + int(np.random.SeedSequence([seed, 0xC47A]).generate_state(1)[0]) % (2**31 - 2)
    return build_catalogue(cat)


def visible_fractions(
    world: TabletopWorld, camera: DepthCamera, ids: Sequence[int], seen_ids: np.ndarray
) -> dict[int, float]:
    """Per object: its pixels in ``seen_ids`` (a frame's object ids) over its pixels rendered alone."""
    from . import _mujoco

    mj = _mujoco.mujoco
    qpos, qvel = world.data.qpos.copy(), world.data.qvel.copy()
    poses = {oid: world.pose(oid) for oid in ids}
    seen = Counter(np.asarray(seen_ids).ravel().tolist())
    out: dict[int, float] = {}
    try:
        for k, oid in enumerate(ids):
            world.set_pose(oid, (_AWAY_M + k, _AWAY_M, -_AWAY_M), (1.0, 0.0, 0.0, 0.0))
        for k, oid in enumerate(ids):
            world.set_pose(oid, *poses[oid])
            alone = int(np.count_nonzero(camera.render(None).object_ids == oid))
            world.set_pose(oid, (_AWAY_M + k, _AWAY_M, -_AWAY_M), (1.0, 0.0, 0.0, 0.0))
            out[oid] = seen.get(oid, 0) / alone if alone else 0.0
    finally:
        world.data.qpos[:] = qpos
        world.data.qvel[:] = qvel
        mj.mj_forward(world.model, world.data)
    return out


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64).copy()
    a.flags.writeable = False
    return a


def _attempt(
    scene_id: str, pool: Sequence[ObjectSpec], seed: int, attempt: int, regime: RobotRegime
) -> PerceivedScene | None:
    rng = np.random.default_rng([seed, 0x6E, attempt])
    n = int(rng.integers(regime.min_objects, min(regime.max_objects, len(pool)) + 1))
    specs = [pool[int(k)] for k in rng.choice(len(pool), size=n, replace=False)]
    slots = free_slots(specs, rng, regime.scene)
    return build_robot_scene(scene_id, specs, slots, seed, attempt, regime, rng)


def build_robot_scene(
    scene_id: str,
    specs: Sequence[ObjectSpec],
    slots: Sequence[Slot],
    seed: int,
    attempt: int,
    regime: RobotRegime,
    rng: np.random.Generator | None = None,
) -> PerceivedScene | None:
    """Settle, check, photograph and segment one layout; None when it is not acceptable (an object left the
    workspace, a designed stack fell, an object is hidden by more than ``max_hidden_fraction``)."""
    cfg = regime.scene
    rng = rng if rng is not None else np.random.default_rng([seed, 0x6E, attempt])
    world = settled_world(specs, slots, rng, cfg)
    if world is None:
        return None
    ids = [s.id for s in specs]
    by_id = {s.id: s for s in specs}
    camera = DepthCamera(world, cfg.trial.noise)
    try:
        frame = camera.render(np.random.default_rng([seed, 0xF0, attempt]))
        visible = visible_fractions(world, camera, ids, frame.object_ids)
    finally:
        camera.close()
    if min(visible.values()) < 1.0 - regime.max_hidden_fraction:
        return None
    seen = perceive_frame(
        frame.depth_m,
        frame.intrinsics,
        frame.T_robot_from_optical,
        None,
        cfg.trial.perception,
        stacks=regime.stacks,
        convexity=regime.convexity,
        amodal=regime.amodal,
        spheres=regime.spheres,
        cylinders=regime.cylinders,
        rims=regime.rims,
        plates=regime.plates,
        seams=regime.seams,
    )
    pixel_ids = frame.object_ids.ravel()
    labels, owners = [], []
    for label in sorted(seen.segments):
        own = Counter(int(t) for t in pixel_ids[seen.pixels[label]] if t >= 0)
        if own:
            labels.append(label)
            owners.append(own)
    truth_axes = {(a, b): true_axes(world, a, b, cfg.relations) for a in ids for b in ids if a != b}
    voc = load_tabletop_vocabulary()
    inter: dict[int, np.ndarray] = {}
    percepts = []
    majority = []
    for k, (label, own) in enumerate(zip(labels, owners, strict=True)):
        m = min(own, key=lambda t: (-own[t], t))
        majority.append(m)
        if m not in inter:
            inter[m] = measure_interaction(by_id[m], np.random.default_rng([seed, 0x1A, attempt, m]), cfg.trial)
        visual = seen.features[label]
        percepts.append(
            SceneObject(
                id=k,
                noun=by_id[m].noun,
                adjectives=FrozenMap(adjectives_of(by_id[m])),
                position=(float(visual[0]), float(visual[1]), float(visual[2])),
                entity=_frozen(np.concatenate([visual, inter[m]])),
            )
        )
    neither = FrozenMap({a: "neither" for a in Axis})
    p_pairs = []
    for a in range(len(percepts)):
        for b in range(a + 1, len(percepts)):
            va, vb = seen.features[labels[a]], seen.features[labels[b]]
            ma, mb = majority[a], majority[b]
            p_pairs.append(
                ScenePair(
                    a,
                    b,
                    neither if ma == mb else FrozenMap(truth_axes[(ma, mb)]),
                    _frozen(spatial_vector(va, vb)),
                    _frozen(spatial_vector(vb, va)),
                )
            )
    t_objects = []
    for oid in ids:
        c = world.centre(oid)
        spec = by_id[oid]
        t_objects.append(
            SceneObject(
                oid,
                spec.noun,
                FrozenMap(adjectives_of(spec)),
                (float(c[0]), float(c[1]), float(c[2])),
                _frozen(np.zeros(voc.entity_length)),
            )
        )
    zeros = _frozen(np.zeros(voc.spatial_length))
    t_pairs = [
        ScenePair(ids[a], ids[b], FrozenMap(truth_axes[(ids[a], ids[b])]), zeros, zeros)
        for a in range(len(ids))
        for b in range(a + 1, len(ids))
    ]
    return PerceivedScene(
        percepts=Scene(scene_id, False, seed, tuple(percepts), tuple(p_pairs)),
        truth=Scene(scene_id, False, seed, tuple(t_objects), tuple(t_pairs)),
        owners=FrozenMap({k: FrozenMap(dict(own)) for k, own in enumerate(owners)}),
        visible=FrozenMap(visible),
    )


def robot_scene(
    scene_id: str, objects: Sequence[ObjectSpec], seed: int, regime: RobotRegime | None = None
) -> PerceivedScene:
    """One robot-regime scene of objects drawn from ``objects`` (redrawn until acceptable)."""
    reg = regime or RobotRegime()
    if len(objects) < reg.min_objects:
        raise InputError(
            f"a robot-regime scene needs at least {reg.min_objects} objects to draw from, got {len(objects)}"
        )
    for attempt in range(reg.scene.max_attempts):
        scene = _attempt(scene_id, objects, seed, attempt, reg)
        if scene is not None:
            return scene
    raise SimulationError(f"scene {scene_id}: no acceptable layout in {reg.scene.max_attempts} attempts (seed {seed})")


def generate_robot_scenes(
    seed: int,
    n_scenes: int,
    *,
    objects: Sequence[ObjectSpec] | None = None,
    queries_per_scene: int = 20,
    regime: RobotRegime | None = None,
) -> tuple[tuple[PerceivedScene, ...], tuple[Query, ...]]:
    """``n_scenes`` robot-regime scenes of the fresh objects of ``seed`` (default) and their queries on the true
    objects; scene ``k`` is ``"robot_<seed>_<k>"``; same arguments, same scenes."""
    objs = tuple(objects) if objects is not None else fresh_objects(seed)
    scenes: list[PerceivedScene] = []
    queries: list[Query] = []
    for k in range(n_scenes):
        s_seed = scene_seed(seed, k)
        scene = robot_scene(f"robot_{seed}_{k:03d}", objs, s_seed, regime)
        scenes.append(scene)
        queries += scene_queries(scene.truth, queries_per_scene, np.random.default_rng([s_seed, 0x9E]))
    return tuple(scenes), tuple(queries)
