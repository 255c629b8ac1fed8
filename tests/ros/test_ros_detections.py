"""Detection3DArray in the ROS 2 Humble and ROS 1 Noetic layouts -> sensor-frame detections."""

from __future__ import annotations

import math

import pytest

from semantic_map.ros.detections import PositionSource, best_hypothesis, detections_from_array
from semantic_map.ros.msgdefs import DETECTION3D_ARRAY, shipped_typestore
from semantic_map.ros.writer import make_header, make_message


def hyp(store, cid, score, pose_x=0.0):
    if "hypothesis" in {f for f, _ in store.fielddefs["vision_msgs/msg/ObjectHypothesisWithPose"][1]}:
        inner = make_message(store, "vision_msgs/msg/ObjectHypothesis", class_id=str(cid), score=score)
        h = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose", hypothesis=inner)
    else:
        h = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose", id=int(cid), score=score)
    h.pose.pose.position.x = pose_x
    return h


@pytest.mark.parametrize("ros", [1, 2])
def test_best_hypothesis_and_box_centre(ros):
    store = shipped_typestore(ros)
    d = make_message(store, "vision_msgs/msg/Detection3D", header=make_header(store, 0, ""),
                     results=[hyp(store, 3, 0.4), hyp(store, 7, 0.8), hyp(store, 9, 0.8)])  # fmt: skip
    d.bbox.center.position.x, d.bbox.size.x = 1.5, 0.2
    arr = make_message(store, DETECTION3D_ARRAY, header=make_header(store, 5_000_000_123, "cam"), detections=[d])
    dets, empty = detections_from_array(arr)
    assert empty == 0 and len(dets) == 1
    (x,) = dets
    assert (x.class_id, x.score, x.frame_id, x.stamp_ns) == ("7", 0.8, "cam", 5_000_000_123)  # first of the tie
    assert x.position_m == (1.5, 0.0, 0.0)


def test_position_falls_back_to_hypothesis_pose_without_a_box():
    store = shipped_typestore(2)
    d = make_message(store, "vision_msgs/msg/Detection3D", results=[hyp(store, "mug", 0.9, pose_x=2.5)])
    arr = make_message(store, DETECTION3D_ARRAY, header=make_header(store, 1, "cam"), detections=[d])
    assert detections_from_array(arr)[0][0].position_m == (2.5, 0.0, 0.0)
    assert detections_from_array(arr, PositionSource.BBOX)[0][0].position_m == (0.0, 0.0, 0.0)
    d.bbox.size.x = 1.0
    d.bbox.center.position.y = 4.0
    assert detections_from_array(arr, PositionSource.HYPOTHESIS)[0][0].position_m == (2.5, 0.0, 0.0)
    assert detections_from_array(arr)[0][0].position_m == (0.0, 4.0, 0.0)


def test_detection_header_overrides_array_header_and_empty_results_count():
    store = shipped_typestore(2)
    d1 = make_message(store, "vision_msgs/msg/Detection3D", header=make_header(store, 9, "other"),
                      results=[hyp(store, "a", 0.5)])  # fmt: skip
    d2 = make_message(store, "vision_msgs/msg/Detection3D", results=[])
    arr = make_message(store, DETECTION3D_ARRAY, header=make_header(store, 1, "cam"), detections=[d1, d2])
    dets, empty = detections_from_array(arr)
    assert empty == 1 and (dets[0].frame_id, dets[0].stamp_ns) == ("other", 9)
    assert best_hypothesis(d2) is None


def test_nan_is_flagged():
    store = shipped_typestore(2)
    d = make_message(store, "vision_msgs/msg/Detection3D", results=[hyp(store, "a", 0.5)])
    d.bbox.size.x, d.bbox.center.position.z = 1.0, math.nan
    arr = make_message(store, DETECTION3D_ARRAY, detections=[d])
    assert not detections_from_array(arr)[0][0].finite
