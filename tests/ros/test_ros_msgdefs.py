"""Shipped message definitions: the ROS 1 MD5 sums equal upstream's, the ROS 2 layout is Humble's."""

from __future__ import annotations

from semantic_map.ros.msgdefs import DETECTION3D_ARRAY, TF_MESSAGE, TF_MESSAGE_ROS1_OLD, shipped_typestore

# md5sums of the upstream ROS 1 packages (vision_msgs 0.0.x on Noetic, tf2_msgs, tf)
UPSTREAM_MD5 = {
    "vision_msgs/msg/ObjectHypothesisWithPose": "fa1ab3bc7146f53921fa142d631d02db",
    "vision_msgs/msg/Detection3DArray": "05c51d9aea1fb4cfdc8effb94f197b6f",
    TF_MESSAGE: "94810edda583a504dfda3829e70d7eec",
    TF_MESSAGE_ROS1_OLD: "94810edda583a504dfda3829e70d7eec",
}


def fields(store, name):
    return [f for f, _ in store.fielddefs[name][1]]


def test_ros1_definitions_hash_like_upstream():
    store = shipped_typestore(1)
    for name, md5 in UPSTREAM_MD5.items():
        assert store.generate_msgdef(name)[1] == md5, name


def test_ros1_layout_has_int_ids_and_source_cloud():
    store = shipped_typestore(1)
    assert fields(store, "vision_msgs/msg/ObjectHypothesisWithPose") == ["id", "score", "pose"]
    assert fields(store, "vision_msgs/msg/Detection3D") == ["header", "results", "bbox", "source_cloud"]
    assert fields(store, "std_msgs/msg/Header") == ["seq", "stamp", "frame_id"]


def test_ros2_layout_is_humble():
    store = shipped_typestore(2)
    assert fields(store, "vision_msgs/msg/ObjectHypothesis") == ["class_id", "score"]
    assert fields(store, "vision_msgs/msg/ObjectHypothesisWithPose") == ["hypothesis", "pose"]
    assert fields(store, "vision_msgs/msg/Detection3D") == ["header", "results", "bbox", "id"]
    assert fields(store, DETECTION3D_ARRAY) == ["header", "detections"]
    assert store.hash_rihs01(DETECTION3D_ARRAY).startswith("RIHS01_")
