"""A simulated recording: a mobile base with a camera walks through a scene and detects what it sees.

Pure numpy (no MuJoCo: the camera sees box centres, not renders); :mod:`.bag` turns it into messages.
Frames (REP-103 / REP-105, see :mod:`semantic_map.sim.mobile_base`):

- ``map``: the world, z up; ``odom``: drifts slowly from ``map`` (``map -> odom`` is the localisation's
  correction); ``base_link``: the robot, x forward, y left, z up, at floor height;
- ``camera_link``: on a mast, x forward, pitched down by ``camera_pitch_rad`` (a rotation about +y);
- ``camera_optical_frame``: the REP-103 optical convention, z forward (into the image), x right, y down;
  ``T_camera_link_from_optical`` has ``quat_xyzw = (-0.5, 0.5, -0.5, 0.5)`` (``OPTICAL_FROM_LINK_XYZW``).

Visibility: an object is seen when its centre lies in the camera's field of view (``hfov``/``vfov``)
between ``min_range_m`` and ``max_range_m``, and in the room the robot stands in (walls occlude; a door is
seen from both of its rooms). While the robot passes a doorway (its base within ``doorway_m`` of a door)
it sees doors only, so every object is first seen from inside its own room: the mapping layer fixes an
object's place by the room the robot is in when the object is first seen. Seen objects are missed with
``miss_probability``, and measured with Gaussian noise of standard deviation
``noise_m + noise_per_m * range`` per axis in the optical frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...ros.tf_buffer import RigidTransform
from ...rotations import yaw_quat_xyzw
from ..mobile_base import Trajectory, camera_mount

__all__ = [
    "CameraModel",
    "Scene",
    "SceneDoor",
    "SceneObject",
    "SceneRoom",
    "WalkParams",
    "camera_transform",
    "odom_drift",
    "point_in_polygon",
    "room_of",
    "scene_targets",
    "see",
    "walk_trajectory",
]


@dataclass(frozen=True, slots=True)
class SceneRoom:
    name: str
    place_type: str
    polygon_xy: tuple[tuple[float, float], ...]


@dataclass(frozen=True, slots=True)
class SceneObject:
    id: int
    label: str
    position: tuple[float, float, float]  # box centre, map frame
    size_m: tuple[float, float, float]
    room: int


@dataclass(frozen=True, slots=True)
class SceneDoor:
    position: tuple[float, float, float]
    rooms: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class Scene:
    """Rooms, their objects and doors, and the walk: waypoints (xy) and where the robot turns a full circle."""

    rooms: tuple[SceneRoom, ...]
    objects: tuple[SceneObject, ...]
    doors: tuple[SceneDoor, ...]
    waypoints: tuple[tuple[float, float], ...]
    spin_at: tuple[int, ...] = ()


@dataclass(frozen=True)
class CameraModel:
    """An RGB-D camera on the base (defaults: a RealSense D435-like colour stream on a 1.2 m mast)."""

    hfov_rad: float = math.radians(69.0)
    vfov_rad: float = math.radians(42.0)
    min_range_m: float = 0.3
    max_range_m: float = 4.5
    mount_xyz_m: tuple[float, float, float] = (0.15, 0.0, 1.2)  # camera_link in base_link
    camera_pitch_rad: float = math.radians(12.0)  # nose down


@dataclass(frozen=True)
class WalkParams:
    """The walk and the detector. Rates in Hz, speeds in m/s and rad/s, times in s."""

    seed: int = 0
    start_s: float = 1_700_000_000.0
    speed_mps: float = 0.45
    yaw_rate_rps: float = 0.6
    detection_hz: float = 30.0
    tf_hz: float = 100.0
    map_odom_hz: float = 20.0
    detection_latency_s: float = 0.04
    miss_probability: float = 0.15
    noise_m: float = 0.01
    noise_per_m: float = 0.008
    score_range: tuple[float, float] = (0.55, 0.98)
    clutter_per_frame: float = 0.05  # expected detections per frame of a class the label map does not map
    drift_m: float = 0.05  # amplitude of the map -> odom drift
    drift_rad: float = 0.01
    pointcloud_hz: float = 0.0  # a sensor_msgs/PointCloud2 topic beside the detections (0: none)
    pointcloud_points: int = 20_000
    doorway_m: float = 0.6  # within this distance (xy) of a door the robot sees doors only

    def __post_init__(self) -> None:
        for name in ("speed_mps", "yaw_rate_rps", "detection_hz", "tf_hz", "map_odom_hz"):
            if not getattr(self, name) > 0:
                raise InputError(f"WalkParams.{name} must be > 0, got {getattr(self, name)!r}")


def point_in_polygon(x: float, y: float, poly: tuple[tuple[float, float], ...]) -> bool:
    inside = False
    n = len(poly)
    for k in range(n):
        (x1, y1), (x2, y2) = poly[k], poly[(k + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def room_of(scene: Scene, x: float, y: float) -> int | None:
    return next((i for i, r in enumerate(scene.rooms) if point_in_polygon(x, y, r.polygon_xy)), None)


def walk_trajectory(scene: Scene, params: WalkParams) -> Trajectory:
    """Turn in place towards each next waypoint, drive to it; a full turn at ``scene.spin_at``."""
    if len(scene.waypoints) < 2:
        raise InputError("a walk needs at least two waypoints")
    t, s, (x, y) = 0.0, 0.0, scene.waypoints[0]
    x1, y1 = scene.waypoints[1]
    yaw = math.atan2(y1 - y, x1 - x)
    keys = [(t, x, y, yaw, s)]

    def turn_to(target: float) -> None:
        nonlocal t, yaw
        d = (target - yaw + math.pi) % (2 * math.pi) - math.pi
        if abs(d) > 1e-9:
            t += abs(d) / params.yaw_rate_rps
            yaw += d
            keys.append((t, x, y, yaw, s))

    for i, (nx, ny) in enumerate(scene.waypoints):
        if i > 0:
            turn_to(math.atan2(ny - y, nx - x))
            t += math.hypot(nx - x, ny - y) / params.speed_mps
            s += math.hypot(nx - x, ny - y)
            x, y = nx, ny
            keys.append((t, x, y, yaw, s))
        if i in scene.spin_at:
            for _ in range(4):
                t += (math.pi / 2) / params.yaw_rate_rps
                yaw += math.pi / 2
                keys.append((t, x, y, yaw, s))
    return Trajectory.from_keys(keys)


def odom_drift(t: float, params: WalkParams) -> RigidTransform:
    """``T_map_from_odom`` at ``t`` (s from start): a smooth, seeded drift (few slow sinusoids)."""
    rng = np.random.default_rng(params.seed + 7919)
    ph = rng.uniform(0, 2 * math.pi, size=3)
    w = rng.uniform(0.02, 0.05, size=3)
    dx = params.drift_m * math.sin(w[0] * t + ph[0])
    dy = params.drift_m * math.sin(w[1] * t + ph[1])
    dyaw = params.drift_rad * math.sin(w[2] * t + ph[2])
    return RigidTransform((dx, dy, 0.0), yaw_quat_xyzw(dyaw))


def camera_transform(camera: CameraModel) -> tuple[RigidTransform, RigidTransform]:
    """(``T_base_link_from_camera_link``, ``T_camera_link_from_optical``): the two static transforms."""
    return camera_mount(camera.mount_xyz_m, camera.camera_pitch_rad)


def see(
    scene: Scene,
    camera: CameraModel,
    T_map_from_optical: RigidTransform,
    base_xy: tuple[float, float],
    rng: np.random.Generator,
    params: WalkParams,
    centres_m: np.ndarray,
    labels: tuple[str, ...],
    rooms: tuple[tuple[int, ...], ...],
) -> list[tuple[int, tuple[float, float, float], float]]:
    """What the camera detects: (target index, noisy position in the optical frame, score) per detection.

    ``centres_m`` (N, 3), ``labels`` and ``rooms`` (the rooms each entry is visible from) list the scene's
    objects and doors (see :func:`scene_targets`).
    """
    here = room_of(scene, *base_xy)
    in_doorway = any(math.hypot(d.position[0] - base_xy[0], d.position[1] - base_xy[1]) < params.doorway_m
                     for d in scene.doors)  # fmt: skip
    n_objects = len(scene.objects)
    T_inv = T_map_from_optical.inverse()
    p = T_inv.apply(centres_m)
    z = p[:, 2]
    rng_m = np.linalg.norm(p, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ok = (z > camera.min_range_m) & (rng_m < camera.max_range_m)
        ok &= np.abs(p[:, 0] / z) < math.tan(camera.hfov_rad / 2)
        ok &= np.abs(p[:, 1] / z) < math.tan(camera.vfov_rad / 2)
    out = []
    draws = rng.random(len(labels))  # one draw per target, whether seen or not: a stable random stream
    noise = rng.standard_normal((len(labels), 3))
    scores = rng.uniform(*params.score_range, size=len(labels))
    for i in np.flatnonzero(ok):
        if here is None or here not in rooms[i] or draws[i] < params.miss_probability:
            continue
        if in_doorway and i < n_objects:
            continue
        sigma = params.noise_m + params.noise_per_m * float(rng_m[i])
        q = p[i] + sigma * noise[i]
        out.append((int(i), (float(q[0]), float(q[1]), float(q[2])), float(round(scores[i], 3))))
    return out


def scene_targets(scene: Scene) -> tuple[np.ndarray, tuple[str, ...], tuple[tuple[int, ...], ...], np.ndarray]:
    """(centres (N, 3), labels, visible-from rooms, sizes (N, 3)) of the objects followed by the doors."""
    centres = [o.position for o in scene.objects] + [d.position for d in scene.doors]
    labels = tuple(o.label for o in scene.objects) + tuple("door" for _ in scene.doors)
    rooms = tuple((o.room,) for o in scene.objects) + tuple(d.rooms for d in scene.doors)
    sizes = [o.size_m for o in scene.objects] + [(0.9, 0.1, 2.0) for _ in scene.doors]
    return np.array(centres, dtype=float).reshape(-1, 3), labels, rooms, np.array(sizes, dtype=float).reshape(-1, 3)
