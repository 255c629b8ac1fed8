"""Simulate an apartment run and record it as a rosbag through the ROS plugin's writer.

Topics (frames follow REP-103/REP-105):

- ``/tf_static`` (latched): ``base_link -> camera_link`` (the mast and the pitch) and
  ``camera_link -> camera_optical_frame`` (``quat_xyzw = (-0.5, 0.5, -0.5, 0.5)``);
- ``/tf``: ``odom -> base_link`` at ``tf_hz`` and ``map -> odom`` at ``map_odom_hz``
  (with ``odometry_drift`` off: exact odometry, identity ``map -> odom``);
- ``/detections``: ``vision_msgs/Detection3DArray`` in ``camera_optical_frame``, one per rendered frame
  (empty when nothing is detected): box centre and size, one hypothesis (class = vocabulary name in ROS 2
  bags, the shipped ``vocabulary`` label map's integer id in ROS 1 bags), logged ``detection_latency_s``
  after the image;
- ``/detections/vision_info`` (``vision_msgs/VisionInfo``, latched, once; homes only): its
  ``database_location`` names the shipped ``vocabulary`` label map, so a replay with home models maps the
  class names through the home vocabulary's identity map without a ``--label-map``;
- ``/camera/depth/points`` (optional): ``sensor_msgs/PointCloud2`` (x, y, z float32) of the depth image.

With ``RecordParams.detections = "2d"``, ``/detections`` is a ``vision_msgs/Detection2DArray`` instead,
with the depth image and its CameraInfo beside it (see :mod:`.record2d`).

The bag's form follows the path (``.mcap`` default, ``.db3``, ``.bag``, or a ROS 2 folder). TF runs half a
second past the last image so every detection can be transformed. Each frame: the robot is put at its
true pose, doors within ``door_open_radius_m`` opened, MuJoCo's kinematics and contacts updated (robot
contacts are counted: the path is collision-free, so they stay 0), then depth + segmentation rendered.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...errors import InputError
from ...ros.label_map import VISION_INFO_PREFIX, VISION_INFO_TOPIC, vocabulary_ids
from ...ros.msgdefs import DETECTION3D_ARRAY, POINTCLOUD2, TF_MESSAGE, VISION_INFO
from ...ros.msgs3d import detection3d_msg
from ...ros.tf_buffer import RigidTransform
from ...ros.writer import BagWriter, make_header, make_message, make_tf_message, make_transform
from ..mobile_base import Trajectory, camera_mount, planar_transform
from .camera import Frame, RgbdCamera
from .floorplan import Apartment
from .params import ApartmentKind, CameraParams, DriveParams, RecordParams, SensorParams
from .path import Route
from .sensing import Detector, SimDetection
from .world import ApartmentWorld

__all__ = ["FRAMES", "RecordResult", "frame_times", "record_run"]

FRAMES = {"map": "map", "odom": "odom", "base": "base_link", "camera": "camera_link", "optical": "camera_optical_frame"}
DETECTIONS_TOPIC = "/detections"
POINTS_TOPIC = "/camera/depth/points"
TF_TAIL_S = 0.5
UNKNOWN_CLASS_ID = 999


@dataclass
class RecordResult:
    """What one recording did: counts, the objects seen, robot contacts and MuJoCo warnings."""

    frames: int = 0
    messages: int = 0
    detections: int = 0
    door_detections: int = 0
    false_positives: int = 0
    confused: int = 0
    robot_contacts: int = 0
    duration_s: float = 0.0
    render_s: float = 0.0
    wall_s: float = 0.0
    detected_objects: set[int] = field(default_factory=set)
    labels: Counter[str] = field(default_factory=Counter)
    warnings: dict[str, int] = field(default_factory=dict)

    @property
    def real_time_factor(self) -> float:
        return self.duration_s / self.wall_s if self.wall_s > 0 else math.inf


def frame_times(trajectory: Trajectory, record: RecordParams, frames: int | None = None) -> np.ndarray:
    """Image times (s from the start): every ``1 / camera_hz``, or ``frames`` spread evenly over the path."""
    T = trajectory.duration_s
    if frames is None:
        return np.arange(0.0, T + 1e-9, 1.0 / record.camera_hz)
    if isinstance(frames, bool) or not isinstance(frames, int) or frames <= 0:
        raise InputError(f"frames must be a positive integer, got {frames!r}")
    return np.array([0.0]) if frames == 1 else np.linspace(0.0, T, frames)


class _Odometry:
    """Odometry and localisation: ``odom -> base_link`` and ``map -> odom`` at time t (see RecordParams)."""

    def __init__(self, trajectory: Trajectory, record: RecordParams, seed: int) -> None:
        self.traj = trajectory
        self.rp = record
        rng = np.random.default_rng([seed, 0x0D0])
        self.heading = float(rng.uniform(-math.pi, math.pi))
        self.sign = 1.0 if rng.random() < 0.5 else -1.0
        self.phase = rng.uniform(0, 2 * math.pi, size=3)
        self.omega = rng.uniform(0.03, 0.08, size=3)

    def T_odom_base(self, t: float) -> RigidTransform:
        x, y, yaw = self.traj.at(t)
        if not self.rp.odometry_drift:
            return planar_transform(x, y, yaw)
        s = self.traj.travelled_m(t)
        e = self.rp.drift_per_m * s
        return planar_transform(x + e * math.cos(self.heading), y + e * math.sin(self.heading),
                                yaw + self.sign * self.rp.drift_rad_per_m * s)  # fmt: skip

    def T_map_odom(self, t: float) -> RigidTransform:
        if not self.rp.odometry_drift:
            return RigidTransform()
        x, y, yaw = self.traj.at(t)
        ex, ey, eyaw = (a * math.sin(w * t + p) for a, w, p in
                        zip((self.rp.residual_m, self.rp.residual_m, self.rp.residual_rad), self.omega, self.phase,
                            strict=True))  # fmt: skip
        est = planar_transform(x + ex, y + ey, yaw + eyaw)
        return est.compose(self.T_odom_base(t).inverse())


def _detection_msg(store: Any, ros1: bool, ids: dict[str, int], stamp_ns: int, det: SimDetection) -> Any:
    cid: str | int = ids.get(det.label, UNKNOWN_CLASS_ID) if ros1 else det.label
    return detection3d_msg(store, stamp_ns, FRAMES["optical"], cid, det.score, det.position_m, det.size_m)


def _pointcloud_msg(store: Any, stamp_ns: int, frame: Frame, stride: int) -> Any:
    d = frame.depth_m[::stride, ::stride]
    vv, uu = np.nonzero(d > 0)
    z = d[vv, uu].astype(np.float64)
    u = uu * stride + (stride - 1) / 2
    v = vv * stride + (stride - 1) / 2
    pts = np.stack([(u + 0.5 - frame.cx) * z / frame.fx, (v + 0.5 - frame.cy) * z / frame.fy, z], axis=1)
    data = pts.astype(np.float32).view(np.uint8).reshape(-1)
    fields = [make_message(store, "sensor_msgs/msg/PointField", name=n, offset=4 * k, datatype=7, count=1)
              for k, n in enumerate("xyz")]  # fmt: skip
    n = len(pts)
    return make_message(store, POINTCLOUD2, header=make_header(store, stamp_ns, FRAMES["optical"]), height=1, width=n,
                        fields=fields, is_bigendian=False, point_step=12, row_step=12 * n, data=data,
                        is_dense=True)  # fmt: skip


def record_run(
    out: str | Path,
    apartment: Apartment,
    route: Route,
    *,
    camera: CameraParams | None = None,
    sensor: SensorParams | None = None,
    drive: DriveParams | None = None,
    record: RecordParams | None = None,
    frames: int | None = None,
    storage: str = "mcap",
    on_frame: Callable[[int, int], None] | None = None,
) -> RecordResult:
    """Drive ``route`` through ``apartment``, render, detect and write the bag ``out`` (atomically).

    ``on_frame(k, total)`` is called after each rendered frame (progress bars).
    """
    import time

    cam_p, drv, rp = camera or CameraParams(), drive or DriveParams(), record or RecordParams()
    wall0 = time.perf_counter()
    traj = route.trajectory
    times = frame_times(traj, rp, frames)
    world = ApartmentWorld(apartment, cam_p, drv)
    doors = {world.n_objects + d.id: d for d in apartment.doors}
    apartment_kind = apartment.params.kind
    detector = Detector(world.targets, sensor, cam_p, seed=apartment.seed, doors=doors,
                        vocabulary=apartment_kind.vocabulary)
    S = detector.sensor
    odo = _Odometry(traj, rp, apartment.seed)
    start_ns = round(rp.start_s * 1e9)
    end_s = traj.duration_s + TF_TAIL_S
    events: list[tuple[int, int, int, int]] = []  # (log ns, kind, stamp ns, frame index)
    for kind, hz in ((0, rp.tf_hz), (1, rp.map_odom_hz)):
        for k in range(math.floor(end_s * hz) + 1):
            stamp = start_ns + round(k * 1e9 / hz)
            events.append((stamp + 500_000 + kind * 1000, kind, stamp, -1))
    latency_ns = round(rp.detection_latency_s * 1e9)
    for k, t in enumerate(times):
        stamp = start_ns + round(float(t) * 1e9)
        events.append((stamp + latency_ns + 2000, 2, stamp, k))
    events.sort()
    res = RecordResult(duration_s=traj.duration_s)
    ids = vocabulary_ids(apartment_kind.vocabulary)
    T_base_link, T_link_opt = camera_mount(cam_p.mount_xyz_m, cam_p.pitch_rad)
    with RgbdCamera(world) as rgbd, BagWriter(out, storage=storage) as w:
        st = w.store
        ros1 = w.ros_version == 1
        c_static = w.add_topic("/tf_static", TF_MESSAGE, latched=True)
        c_tf = w.add_topic("/tf", TF_MESSAGE)
        rec2d = None
        if rp.detections == "2d":
            from .record2d import Recorder2D

            rec2d = Recorder2D(w, FRAMES["optical"], cam_p.width, cam_p.height, rgbd.fx, rp.depth_scale, ids,
                               UNKNOWN_CLASS_ID, apartment.seed, cam_p.depth_noise_at_1m_m)  # fmt: skip
        c_det = None if rec2d is not None else w.add_topic(DETECTIONS_TOPIC, DETECTION3D_ARRAY)
        c_pc = w.add_topic(POINTS_TOPIC, POINTCLOUD2) if rp.pointcloud else None
        static = [make_transform(st, FRAMES["base"], FRAMES["camera"], start_ns, T_base_link),
                  make_transform(st, FRAMES["camera"], FRAMES["optical"], start_ns, T_link_opt)]  # fmt: skip
        w.write(c_static, start_ns - 1_000_000, make_tf_message(st, static))
        res.messages += 1
        if apartment_kind is ApartmentKind.HOME:
            c_info = w.add_topic(VISION_INFO_TOPIC, VISION_INFO, latched=True)
            info = make_message(st, VISION_INFO, header=make_header(st, start_ns, FRAMES["optical"]),
                                method="semantic_map.sim.apartment home", database_location=VISION_INFO_PREFIX
                                + "vocabulary", database_version=1)  # fmt: skip
            w.write(c_info, start_ns - 500_000, info)
            res.messages += 1
        for log_ns, kind, stamp, _k in events:
            t = (stamp - start_ns) / 1e9
            if kind == 0:
                tr = make_transform(st, FRAMES["odom"], FRAMES["base"], stamp, odo.T_odom_base(t))
                w.write(c_tf, log_ns, make_tf_message(st, [tr]))
            elif kind == 1:
                tr = make_transform(st, FRAMES["map"], FRAMES["odom"], stamp, odo.T_map_odom(t))
                w.write(c_tf, log_ns, make_tf_message(st, [tr]))
            else:
                x, y, yaw = traj.at(t)
                world.set_pose(x, y, yaw)
                world.open_doors_near(x, y, drv.door_open_radius_m)
                world.forward()
                res.robot_contacts += world.robot_contacts()
                r0 = time.perf_counter()
                frame = rgbd.render()
                res.render_s += time.perf_counter() - r0
                near_door = any(math.hypot(d.position[0] - x, d.position[1] - y) < S.doorway_suppression_m
                                for d in apartment.doors)  # fmt: skip
                dets = detector.detect(frame, suppress_objects=near_door)
                if rec2d is not None:
                    res.messages += rec2d.write(log_ns, stamp, frame, dets) - 1
                else:
                    msgs = [_detection_msg(st, ros1, ids, stamp, d) for d in dets]
                    arr = make_message(st, DETECTION3D_ARRAY, header=make_header(st, stamp, FRAMES["optical"]),
                                       detections=msgs)  # fmt: skip
                    w.write(c_det, log_ns, arr)
                if c_pc is not None:
                    w.write(c_pc, log_ns + 1000, _pointcloud_msg(st, stamp, frame, rp.pointcloud_stride))
                    res.messages += 1
                res.frames += 1
                for d in dets:
                    res.detections += 1
                    res.labels[d.label] += 1
                    if d.target < 0:
                        res.false_positives += 1
                    elif d.target >= world.n_objects:
                        res.door_detections += 1
                    else:
                        res.detected_objects.add(d.target)
                    res.confused += d.confused
                if on_frame is not None:
                    on_frame(res.frames, len(times))
            res.messages += 1
    res.warnings = world.warnings()
    res.wall_s = time.perf_counter() - wall0
    return res
