"""Write a simulated walk (:mod:`.scene`) as a bag in any of the three forms (:mod:`semantic_map.ros.writer`).

Topics: ``/tf_static`` (latched; ``base_link -> camera_link -> camera_optical_frame``), ``/tf``
(``odom -> base_link`` at ``tf_hz``, ``map -> odom`` at ``map_odom_hz``), ``/detections``
(``vision_msgs/Detection3DArray`` in ``camera_optical_frame`` at ``detection_hz``, one array per frame,
empty when nothing is seen), ``/detections/vision_info`` (``vision_msgs/VisionInfo``, latched, once) and
optionally ``/camera/depth/points`` (``sensor_msgs/PointCloud2``).
Class ids: ROS 2 bags carry the vocabulary names (``hypothesis.class_id``), ROS 1 bags the integer ids of
the shipped ``vocabulary`` label map (Noetic's ``int64 id``); the VisionInfo's ``database_location``
(``semantic_map/label_maps/vocabulary``) names that map, so a replay with the default label map reads the
ids right in every form. Clutter uses class ``person`` / id 999, which that map leaves unmapped. Stamps
are the simulated times; log (receive) times add a latency and never coincide across messages, so every
reader sees one order.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...ros.label_map import VISION_INFO_PREFIX, VISION_INFO_TOPIC, vocabulary_ids
from ...ros.msgdefs import DETECTION3D_ARRAY, POINTCLOUD2, TF_MESSAGE, VISION_INFO
from ...ros.msgs3d import detection3d_msg
from ...ros.writer import BagWriter, make_header, make_message, make_tf_message, make_transform
from ..mobile_base import planar_transform
from .scene import CameraModel, Scene, WalkParams, camera_transform, odom_drift, scene_targets, see, walk_trajectory

__all__ = ["CLUTTER_CLASS", "WalkRecord", "write_walk_bag"]

CLUTTER_CLASS = ("person", 999)
# VisionInfo.method: the name the walk's bags have carried from the start (kept so they stay byte-identical)
WALK_METHOD = "semantic_map.ros.synth walk"


@dataclass(frozen=True)
class WalkRecord:
    """What was written: counts, and which scene objects the camera saw at least once."""

    messages: int
    detection_frames: int
    detections: int
    seen_objects: frozenset[int]
    duration_s: float


def _detection(store: Any, ros1: bool, ids: dict[str, int], stamp_ns: int, frame: str, label: str,
               pos: tuple[float, float, float], score: float, size: np.ndarray) -> Any:  # fmt: skip
    cid: str | int = ids.get(label, CLUTTER_CLASS[1]) if ros1 else label
    return detection3d_msg(store, stamp_ns, frame, cid, score, pos, size)


def _pointcloud(store: Any, stamp_ns: int, frame: str, n: int, rng: np.random.Generator) -> Any:
    fields = [make_message(store, "sensor_msgs/msg/PointField", name=nm, offset=4 * k, datatype=7, count=1)
              for k, nm in enumerate(("x", "y", "z", "intensity"))]  # fmt: skip
    data = rng.standard_normal((n, 4)).astype(np.float32).view(np.uint8).reshape(-1)
    return make_message(store, POINTCLOUD2, header=make_header(store, stamp_ns, frame), height=1, width=n,
                        fields=fields, is_bigendian=False, point_step=16, row_step=16 * n, data=data,
                        is_dense=True)  # fmt: skip


def write_walk_bag(
    path: str | Path,
    scene: Scene,
    params: WalkParams = WalkParams(),
    camera: CameraModel = CameraModel(),
    *,
    storage: str = "mcap",
    compress: bool = False,
) -> WalkRecord:
    """Simulate the walk through ``scene`` and write it to ``path`` (form from the suffix, see BagWriter)."""
    traj = walk_trajectory(scene, params)
    rng = np.random.default_rng(params.seed)
    pc_rng = np.random.default_rng(params.seed + 1)
    centres, labels, rooms, sizes = scene_targets(scene)
    n_objects = len(scene.objects)
    T_base_link, T_link_opt = camera_transform(camera)
    T_base_opt = T_base_link.compose(T_link_opt)
    start_ns = round(params.start_s * 1e9)
    end_s = traj.duration_s
    ids = vocabulary_ids()
    events: list[tuple[int, int, int]] = []  # (log ns, kind, stamp ns): 0 tf, 1 map->odom, 2 detection, 3 cloud
    for kind, hz, latency_s in ((0, params.tf_hz, 0.0005), (1, params.map_odom_hz, 0.002),
                                (2, params.detection_hz, params.detection_latency_s),
                                (3, params.pointcloud_hz, 0.03)):  # fmt: skip
        if hz <= 0:
            continue
        for k in range(math.floor(end_s * hz) + 1):
            stamp = start_ns + round(k * 1e9 / hz)
            events.append((stamp + round(latency_s * 1e9) + kind, kind, stamp))
    events.sort()
    for a, b in itertools.pairwise(events):
        assert a[0] != b[0], "log times must be unique"
    n_msgs = n_frames = n_dets = 0
    seen: set[int] = set()
    with BagWriter(path, storage=storage, compress=compress) as w:
        st = w.store
        ros1 = w.ros_version == 1
        c_static = w.add_topic("/tf_static", TF_MESSAGE, latched=True)
        c_tf = w.add_topic("/tf", TF_MESSAGE)
        c_det = w.add_topic("/detections", DETECTION3D_ARRAY)
        c_info = w.add_topic(VISION_INFO_TOPIC, VISION_INFO, latched=True)
        c_pc = w.add_topic("/camera/depth/points", POINTCLOUD2) if params.pointcloud_hz > 0 else None
        static = [make_transform(st, "base_link", "camera_link", start_ns, T_base_link),
                  make_transform(st, "camera_link", "camera_optical_frame", start_ns, T_link_opt)]  # fmt: skip
        w.write(c_static, start_ns - 1_000_000, make_tf_message(st, static))
        info = make_message(st, VISION_INFO, header=make_header(st, start_ns, "camera_optical_frame"),
                            method=WALK_METHOD, database_location=VISION_INFO_PREFIX + "vocabulary",
                            database_version=1)  # fmt: skip
        w.write(c_info, start_ns - 500_000, info)
        n_msgs += 2
        for log_ns, kind, stamp in events:
            t = (stamp - start_ns) / 1e9
            x, y, yaw = traj.at(t)
            T_map_base = planar_transform(x, y, yaw)
            T_map_odom = odom_drift(t, params)
            if kind == 0:
                T_odom_base = T_map_odom.inverse().compose(T_map_base)
                msg = make_tf_message(st, [make_transform(st, "odom", "base_link", stamp, T_odom_base)])
                w.write(c_tf, log_ns, msg)
            elif kind == 1:
                msg = make_tf_message(st, [make_transform(st, "map", "odom", stamp, T_map_odom)])
                w.write(c_tf, log_ns, msg)
            elif kind == 2:
                T_map_opt = T_map_base.compose(T_base_opt)
                dets = see(scene, camera, T_map_opt, (x, y), rng, params, centres, labels, rooms)
                n_clutter = rng.poisson(params.clutter_per_frame)
                msgs = [_detection(st, ros1, ids, stamp, "camera_optical_frame", labels[i], pos, score, sizes[i])
                        for i, pos, score in dets]  # fmt: skip
                for _ in range(n_clutter):
                    pos = (float(rng.uniform(-1, 1)), float(rng.uniform(-0.5, 0.5)), float(rng.uniform(1, 4)))
                    name = CLUTTER_CLASS[0]
                    score = round(float(rng.uniform(0.4, 0.9)), 3)
                    msgs.append(_detection(st, ros1, ids, stamp, "camera_optical_frame", name, pos, score,
                                           np.array([0.5, 0.4, 1.7])))  # fmt: skip
                seen.update(i for i, _p, _s in dets if i < n_objects)
                arr = make_message(st, DETECTION3D_ARRAY, header=make_header(st, stamp, "camera_optical_frame"),
                                   detections=msgs)  # fmt: skip
                w.write(c_det, log_ns, arr)
                n_frames += 1
                n_dets += len(msgs)
            elif c_pc is not None:
                w.write(c_pc, log_ns, _pointcloud(st, stamp, "camera_optical_frame", params.pointcloud_points, pc_rng))
            n_msgs += 1
    return WalkRecord(n_msgs, n_frames, n_dets, frozenset(seen), end_s)
