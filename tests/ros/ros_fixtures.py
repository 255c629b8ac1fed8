"""Helpers for the ROS tests (imported by tests/ros/test_ros_*.py): toy models, a tiny two-room scene,
and builders of small bags with exactly the messages a test needs."""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from semantic_map.concepts import ModelBundle, ModelSet, train_model_set
from semantic_map.records import LabelledObject, LabelledPlace
from semantic_map.ros.label_map import vocabulary_ids
from semantic_map.ros.msgdefs import DETECTION3D_ARRAY, TF_MESSAGE
from semantic_map.ros.tf_buffer import RigidTransform
from semantic_map.ros.writer import BagWriter, make_header, make_message, make_tf_message, make_transform
from semantic_map.rotations import yaw_quat_xyzw
from semantic_map.sim.walk import Scene, SceneDoor, SceneObject, SceneRoom, WalkParams
from semantic_map.vocabulary import load_places_vocabulary

SHARED_BAGS = Path(__file__).resolve().parents[3] / "shared" / "data" / "rosbags"
T0_NS = 1_700_000_000 * 1_000_000_000


@cache
def toy_model_set() -> ModelSet:
    """Concept and place models trained on 12 synthetic places built from the vocabulary's memberships."""
    voc = load_places_vocabulary()
    rng = np.random.default_rng(0)
    places = []
    for k in range(12):
        ptype = "office" if k % 2 == 0 else "kitchen"
        objs: list[LabelledObject] = []
        gid = 0
        for c in voc.concepts:
            if voc.concept_place[c] != ptype or rng.random() < 0.3:
                continue
            members = list(voc.core[c]) + [o for o in voc.optional[c] if rng.random() < 0.4]
            if len(voc.core[c]) == 1:
                members = members * 3
            for m in members:
                xyz = (float(rng.uniform(0, 5)), float(rng.uniform(0, 5)), 0.5)
                objs.append(LabelledObject(len(objs), m, xyz, gid, c))
            gid += 1
        places.append(LabelledPlace(f"p{k}", ptype, "train", tuple(objs)))
    return train_model_set(places)


def toy_bundle() -> ModelBundle:
    return toy_model_set().bundle("constrained")


def tiny_scene() -> Scene:
    """An office (x 0..5) and a kitchen (x 5..9), one door at (5, 2); 14 objects."""
    rooms = (
        SceneRoom("office", "office", ((0, 0), (5, 0), (5, 4), (0, 4))),
        SceneRoom("kitchen", "kitchen", ((5, 0), (9, 0), (9, 4), (5, 4))),
    )
    spec = [
        ("desk", (1.0, 3.5, 0.375), (1.6, 0.8, 0.75), 0), ("office_chair", (1.0, 2.8, 0.5), (0.6, 0.6, 1.0), 0),
        ("monitor", (1.0, 3.6, 0.97), (0.56, 0.2, 0.45), 0), ("keyboard", (1.0, 3.3, 0.77), (0.44, 0.14, 0.03), 0),
        ("mouse", (1.4, 3.3, 0.77), (0.07, 0.11, 0.04), 0), ("bookcase", (4.0, 3.7, 0.95), (0.9, 0.35, 1.9), 0),
        ("cupboard", (4.2, 0.3, 1.0), (1.0, 0.5, 2.0), 0), ("stove", (6.0, 3.6, 0.45), (0.6, 0.6, 0.9), 1),
        ("sink", (7.2, 3.6, 0.85), (0.6, 0.5, 0.2), 1), ("kettle", (6.6, 3.6, 0.99), (0.2, 0.2, 0.25), 1),
        ("dining_table", (7.5, 1.0, 0.37), (1.2, 0.8, 0.74), 1), ("chair", (7.0, 1.6, 0.43), (0.48, 0.5, 0.86), 1),
        ("chair", (8.0, 1.6, 0.43), (0.48, 0.5, 0.86), 1), ("fridge", (8.6, 3.5, 0.9), (0.6, 0.6, 1.8), 1),
    ]  # fmt: skip
    objects = tuple(SceneObject(i, lb, p, s, r) for i, (lb, p, s, r) in enumerate(spec))
    return Scene(rooms, objects, (SceneDoor((5.0, 2.0, 1.0), (0, 1)),),
                 ((1.0, 1.5), (2.5, 1.5), (4.0, 2.0), (6.0, 2.0), (7.0, 2.4)), spin_at=(1, 4))  # fmt: skip


def tiny_walk_params(seed: int = 1) -> WalkParams:
    return WalkParams(seed=seed, detection_hz=10.0, tf_hz=50.0, map_odom_hz=10.0, speed_mps=0.6, yaw_rate_rps=0.9)


# ------------------------------------------------------------------------------------ hand-made bags
def tf_msg(store: Any, parent: str, child: str, stamp_ns: int, xyz: Sequence[float] = (0, 0, 0),
           yaw: float = 0.0) -> Any:  # fmt: skip
    T = RigidTransform((float(xyz[0]), float(xyz[1]), float(xyz[2])), yaw_quat_xyzw(yaw))
    return make_tf_message(store, [make_transform(store, parent, child, stamp_ns, T)])


def det_array(store: Any, stamp_ns: int, frame: str, dets: Sequence[tuple[object, float, Sequence[float]]]) -> Any:
    """A Detection3DArray of the store's layout; ``dets`` = (class id, score, position)."""
    ros2 = "hypothesis" in {f for f, _ in store.fielddefs["vision_msgs/msg/ObjectHypothesisWithPose"][1]}
    out = []
    for cid, score, pos in dets:
        if ros2:
            inner = make_message(store, "vision_msgs/msg/ObjectHypothesis", class_id=str(cid), score=float(score))
            hyp = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose", hypothesis=inner)
        else:
            num = vocabulary_ids().get(cid, 999) if isinstance(cid, str) else int(cid)  # type: ignore[call-overload]
            hyp = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose", id=num, score=float(score))
        header = make_header(store, stamp_ns, frame)
        d = make_message(store, "vision_msgs/msg/Detection3D", header=header, results=[hyp])
        d.bbox.center.position.x, d.bbox.center.position.y, d.bbox.center.position.z = (float(v) for v in pos)
        d.bbox.size.x = d.bbox.size.y = d.bbox.size.z = 0.2
        out.append(d)
    return make_message(store, DETECTION3D_ARRAY, header=make_header(store, stamp_ns, frame), detections=out)


def write_bag(path: Path, messages: Sequence[tuple[str, str, int, Any]], storage: str = "mcap") -> Path:
    """Write ``(topic, msgtype, log time ns, message-or-builder)`` entries; a builder is ``f(store)``."""
    with BagWriter(path, storage=storage) as w:
        conns: dict[str, Any] = {}
        for topic, msgtype, t_ns, msg in messages:
            if topic not in conns:
                conns[topic] = w.add_topic(topic, msgtype, latched=topic == "/tf_static")
            w.write(conns[topic], t_ns, msg(w.store) if callable(msg) else msg)
    return path


def simple_bag(path: Path, *, frames: int = 20, det_before_tf: int = 0, nan_tf_at: int | None = None,
               base: str = "base_link", map_frame: str = "map", labels: Sequence[object] = ("desk",),
               empty_every: int = 0, storage: str = "mcap") -> Path:  # fmt: skip
    """A robot moving along +x at 1 m/s; TF map->odom (static-ish, 10 Hz), odom->base (20 Hz), static
    base->camera at (0, 0, 1); one detection array (10 Hz) of ``labels`` 2 m ahead of the camera (in the
    camera frame, x forward). ``det_before_tf`` arrays come before the first transform."""
    msgs: list[tuple[str, str, int, Any]] = []
    msgs.append(("/tf_static", TF_MESSAGE, T0_NS - 10_000, lambda s: tf_msg(s, base, "camera", T0_NS, (0, 0, 1))))
    for k in range(det_before_tf):
        t = T0_NS - (det_before_tf - k) * 100_000_000
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 1000,
                     lambda s, t=t: det_array(s, t, "camera", [(lb, 0.9, (2, 0, 0)) for lb in labels])))  # fmt: skip
    for k in range(frames * 2 + 1):
        t = T0_NS + k * 50_000_000
        x = k * 0.05
        if nan_tf_at is not None and k == nan_tf_at:
            msgs.append(("/tf", TF_MESSAGE, t + 10, lambda s, t=t: tf_msg(s, "odom", base, t, (math.nan, 0, 0))))
        else:
            msgs.append(("/tf", TF_MESSAGE, t + 10, lambda s, t=t, x=x: tf_msg(s, "odom", base, t, (x, 0, 0))))
        if k % 2 == 0:
            msgs.append(("/tf", TF_MESSAGE, t + 20, lambda s, t=t: tf_msg(s, map_frame, "odom", t, (10, 0, 0))))
            if empty_every and (k // 2) % empty_every == 0:
                msgs.append(("/detections", DETECTION3D_ARRAY, t + 30, lambda s, t=t: det_array(s, t, "camera", [])))
            else:
                dets = [(lb, 0.9, (2, 0, 0)) for lb in labels]
                msgs.append(("/detections", DETECTION3D_ARRAY, t + 30,
                             lambda s, t=t, d=dets: det_array(s, t, "camera", d)))  # fmt: skip
    msgs.sort(key=lambda m: m[2])
    return write_bag(path, msgs, storage)


def simple_bag_count(frames: int, det_before_tf: int = 0) -> int:
    """Messages :func:`simple_bag` writes."""
    return 1 + det_before_tf + (2 * frames + 1) + 2 * (frames + 1)


def expected_position(stamp_ns: int) -> tuple[float, float, float]:
    """Where :func:`simple_bag` puts its detection in the map frame at ``stamp_ns``."""
    x = (stamp_ns - T0_NS) / 1e9  # 1 m/s
    return (10.0 + x + 2.0, 0.0, 1.0)


def identity() -> RigidTransform:
    return RigidTransform()


def late_tf_bag(path: Path, walk: Path, *, delay_s: float = 10.0, early_arrays: int = 20) -> Path:
    """A copy of the walk bag ``walk`` as a recorder started ``delay_s`` before the robot's stack writes it:
    ``/tf_static`` at the recorder's start, ``/tf`` and the walk's detections from ``delay_s`` later, and
    ``early_arrays`` detection arrays (one desk each, 10 Hz) in between, before any ``/tf`` — they can never
    be placed in the map. Same form as ``path``'s suffix."""
    from semantic_map.ros.reader import BagReader

    with BagReader(walk) as bag:
        start_ns = bag.start_ns
        rec_start_ns = start_ns - round(delay_s * 1e9)
        with BagWriter(path, storage="mcap") as w:
            conns: dict[str, Any] = {}
            early_left = early_arrays
            for m in bag.messages():
                if m.topic not in conns:
                    conns[m.topic] = w.add_topic(m.topic, m.msgtype, latched=m.topic == "/tf_static")
                if m.topic == "/tf_static":  # logged (and stamped) when the recorder starts
                    for tr in m.msg.transforms:
                        tr.header.stamp = make_header(w.store, rec_start_ns, "").stamp
                    w.write(conns[m.topic], rec_start_ns, m.msg)
                    if early_left and "/detections" not in conns:
                        conns["/detections"] = w.add_topic("/detections", DETECTION3D_ARRAY)
                    for k in range(early_left):
                        t = rec_start_ns + (k + 1) * 100_000_000
                        w.write(conns["/detections"], t + 1000,
                                det_array(w.store, t, "camera_optical_frame", [("desk", 0.9, (0, 0, 2))]))  # fmt: skip
                    early_left = 0
                    continue
                w.write(conns[m.topic], m.log_time_ns, m.msg)
    return path
