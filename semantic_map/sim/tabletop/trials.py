"""Per-object trials: look at it, grasp it, shake it (entity vector 91), apply every behaviour (effects 66).

One world per object (the object alone at the workspace centre, tools present). The visual features come
from the simulated depth camera through :func:`semantic_map.perception.visual.perceive_frame` (DBSCAN
segments; the largest is the object). Every behaviour starts from the same settled state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import SimulationError
from ...perception.haptic import trace_stats
from ...perception.pointcloud import PerceptionConfig
from ...perception.visual import perceive_frame
from ...tabletop_data import spatial_vector
from ...vocabulary import load_tabletop_vocabulary
from .behaviours import BehaviourConfig, apply_behaviour
from .camera import DepthCamera, SensorNoise
from .mjcf import Placement, WorldConfig, quat_wxyz_from_yaw
from .objects import ObjectSpec
from .robot import Robot, RobotConfig
from .sound import ShakeConfig, audio_features
from .world import TabletopWorld

__all__ = [
    "ObjectMeasurement",
    "TrialConfig",
    "home_placement",
    "interaction_features",
    "look",
    "look_at_objects",
    "measure_interaction",
    "measure_object",
    "spatial_vector",
]


@dataclass(frozen=True)
class TrialConfig:
    """Everything a trial needs, with defaults."""

    world: WorldConfig = field(default_factory=WorldConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    noise: SensorNoise = field(default_factory=SensorNoise)
    robot: RobotConfig = field(default_factory=RobotConfig)
    behaviours: BehaviourConfig = field(default_factory=BehaviourConfig)
    shake: ShakeConfig = field(default_factory=ShakeConfig)
    settle_s: float = 0.5
    drop_height_m: float = 0.001  # objects are placed this far above their support
    home_region_m: tuple[float, float] = (0.12, 0.15)  # half sizes (x, y) of the region objects are measured in
    grasp_jitter_m: float = 0.002  # scene re-measurements: approach offset (uniform ±, x, y and height)


@dataclass(frozen=True)
class ObjectMeasurement:
    """The entity vector (91) and effect vectors (66 per verb) of one object."""

    object_id: int
    entity: np.ndarray
    effects: dict[str, np.ndarray]


def home_placement(spec: ObjectSpec, config: TrialConfig, rng: np.random.Generator | None = None) -> Placement:
    """Where an object is measured alone: the table centre, or (with ``rng``) a uniform draw in
    ``home_region_m`` around it, so positions vary over the training set as they do over scenes."""
    cx = config.world.table_centre_x_m - 0.02
    cy = 0.0
    if rng is not None:
        cx += float(rng.uniform(-1, 1)) * config.home_region_m[0]
        cy += float(rng.uniform(-1, 1)) * config.home_region_m[1]
    return Placement(
        spec,
        (cx, cy, config.world.table_height_m + spec.height_m / 2 + config.drop_height_m),
        quat_wxyz_from_yaw(spec.yaw_rad),
    )


def look(
    camera: DepthCamera, rng: np.random.Generator, config: TrialConfig, object_id: int | None = None
) -> np.ndarray:
    """Render and perceive; the visual 66 of the largest DBSCAN segment (``object_id`` only for messages)."""
    frame = camera.render(rng, labels=False)
    seen = perceive_frame(frame.depth_m, frame.intrinsics, frame.T_robot_from_optical, None, config.perception)
    if not seen.segments:
        raise SimulationError(f"object {object_id}: the camera sees no object above the table")
    label = max(seen.segments, key=lambda k: (len(seen.segments[k].points), -k))
    return seen.features[label]


def look_at_objects(
    camera: DepthCamera, rng: np.random.Generator, config: TrialConfig, object_ids: list[int]
) -> dict[int, np.ndarray]:
    """Render once and perceive every listed object's visual 66 from its instance-labelled segment.

    Objects the camera does not see well enough (fewer than ``min_segment_points``) are missing.
    """
    frame = camera.render(rng)
    seen = perceive_frame(
        frame.depth_m,
        frame.intrinsics,
        frame.T_robot_from_optical,
        frame.object_ids,
        config.perception,
        set(object_ids),
    )
    return dict(seen.features)


def interaction_features(
    robot: Robot, spec: ObjectSpec, rng: np.random.Generator, config: TrialConfig, jitter: bool = False
) -> np.ndarray:
    """Audio 13 | haptic 6 | proprioceptive 6 from a grasp and a shake (``jitter``: perturb the approach)."""
    offset = (0.0, 0.0)
    dz = 0.0
    phase = 0.0
    if jitter:
        j = config.grasp_jitter_m
        offset = (float(rng.uniform(-j, j)), float(rng.uniform(-j, j)))
        dz = float(rng.uniform(-j, j))
        phase = float(rng.uniform(0, 2 * np.pi))
    trace = robot.grasp(spec.id, offset_xy=offset, height_offset_m=dz)
    haptic = trace_stats(trace.force_n)
    proprio = trace_stats(trace.joint_m)
    audio = audio_features(robot, spec, rng, config.shake, phase_rad=phase)
    return np.concatenate([audio, haptic, proprio])


def measure_object(spec: ObjectSpec, seed: int, config: TrialConfig | None = None) -> ObjectMeasurement:
    """All trials of one object; deterministic in (spec, seed, config)."""
    cfg = config or TrialConfig()
    rng = np.random.default_rng([seed, spec.id, 0xE7])
    world = TabletopWorld([home_placement(spec, cfg, rng)], cfg.world, tools=True)
    robot = Robot(world, cfg.robot)
    world.settle(cfg.settle_s)
    qpos0, qvel0 = world.data.qpos.copy(), world.data.qvel.copy()
    camera = DepthCamera(world, cfg.noise)
    try:
        visual = look(camera, rng, cfg, spec.id)
        inter = interaction_features(robot, spec, rng, cfg)
        entity = np.concatenate([visual, inter])
        effects = {}
        for verb in load_tabletop_vocabulary().verbs:
            _restore(world, qpos0, qvel0)
            apply_behaviour(robot, spec.id, verb, cfg.behaviours)
            _check_on_table(world, spec.id, verb)
            effects[verb] = look(camera, rng, cfg, spec.id) - visual
    finally:
        camera.close()
    return ObjectMeasurement(spec.id, entity, effects)


def measure_interaction(spec: ObjectSpec, rng: np.random.Generator, config: TrialConfig | None = None) -> np.ndarray:
    """A fresh grasp and shake of the object alone (approach jittered by ``rng``): audio | haptic | proprio."""
    cfg = config or TrialConfig()
    world = TabletopWorld([home_placement(spec, cfg, rng)], cfg.world, tools=True)
    world.settle(cfg.settle_s)
    return interaction_features(Robot(world, cfg.robot), spec, rng, cfg, jitter=True)


def _check_on_table(world: TabletopWorld, object_id: int, what: str) -> None:
    c = world.centre(object_id)
    (x0, x1), (y0, y1) = world.config.workspace_x_m, world.config.workspace_y_m
    if not (x0 <= c[0] <= x1 and y0 <= c[1] <= y1 and c[2] > world.config.table_height_m - 0.01):
        raise SimulationError(f"object {object_id} left the table during {what!r} (centre {np.round(c, 3).tolist()})")


def _restore(world: TabletopWorld, qpos: np.ndarray, qvel: np.ndarray) -> None:
    from . import _mujoco

    mj = _mujoco.mujoco
    mj.mj_resetData(world.model, world.data)
    world.data.qpos[:] = qpos
    world.data.qvel[:] = qvel
    for oid in list(world._held):
        world.release(oid)
    Robot(world).park()
    mj.mj_forward(world.model, world.data)
