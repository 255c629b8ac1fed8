"""The direct decoders equal rosbags' generic deserialisation followed by the generic extraction."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import BagError
from semantic_map.ros.depth import depth_units_of_image
from semantic_map.ros.depth_match import Box2D, boxes_from_array
from semantic_map.ros.detections import detections_from_array, stamp_ns
from semantic_map.ros.fastdecode import (
    decode_detections,
    decode_detections2d,
    decode_image,
    decode_tf,
    decoder_for,
    layout_matches,
)
from semantic_map.ros.msgdefs import (
    DETECTION2D_ARRAY,
    DETECTION3D_ARRAY,
    IMAGE,
    TF_MESSAGE,
    TF_MESSAGE_ROS1_OLD,
    shipped_typestore,
)
from semantic_map.ros.tf_buffer import transforms_of
from semantic_map.ros.writer import make_header, make_message

f64 = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64), st.just(0.0))
name = st.text(st.characters(codec="utf-8", exclude_characters="\x00"), max_size=6)
stamp = st.integers(0, 2**31 - 1).map(lambda s: s * 1_000_000_000 + 123)


def same(a, b):
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or a == b
    if isinstance(a, tuple | list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    return a == b


@st.composite
def detection_array(draw, ros):
    store = shipped_typestore(ros)
    dets = []
    for _ in range(draw(st.integers(0, 3))):
        results = []
        for _ in range(draw(st.integers(0, 3))):
            if ros == 2:
                inner = make_message(store, "vision_msgs/msg/ObjectHypothesis", class_id=draw(name), score=draw(f64))
                h = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose", hypothesis=inner)
            else:
                h = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose",
                                 id=draw(st.integers(-(2**63), 2**63 - 1)), score=draw(f64))  # fmt: skip
            h.pose.pose.position.x, h.pose.pose.position.y = draw(f64), draw(f64)
            h.pose.covariance[3] = 7.0
            results.append(h)
        d = make_message(store, "vision_msgs/msg/Detection3D", results=results,
                         header=make_header(store, draw(st.sampled_from([0, 5_000_000_001])), draw(name)))  # fmt: skip
        d.bbox.center.position.x, d.bbox.center.position.z = draw(f64), draw(f64)
        d.bbox.size.y = draw(st.sampled_from([0.0, 0.5]))
        if ros == 2:
            d.id = draw(name)
        else:
            d.source_cloud.height, d.source_cloud.data = 2, bytes(draw(st.binary(max_size=9)))
            d.source_cloud.fields = [make_message(store, "sensor_msgs/msg/PointField", name=draw(name), count=1)]
        dets.append(d)
    return make_message(store, DETECTION3D_ARRAY, header=make_header(store, draw(stamp), draw(name)), detections=dets)


def serialise(store, ros, msg, msgtype):
    return bytes(store.serialize_ros1(msg, msgtype) if ros == 1 else store.serialize_cdr(msg, msgtype))


def deserialise(store, ros, raw, msgtype):
    return store.deserialize_ros1(raw, msgtype) if ros == 1 else store.deserialize_cdr(raw, msgtype)


@pytest.mark.parametrize("ros", [1, 2])
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_detections_decode_like_rosbags(ros, data):
    store = shipped_typestore(ros)
    msg = data.draw(detection_array(ros))
    if ros == 1:
        for d in msg.detections:
            d.source_cloud.data = np.frombuffer(bytes(d.source_cloud.data), dtype=np.uint8)
    raw = serialise(store, ros, msg, DETECTION3D_ARRAY)
    expect = detections_from_array(deserialise(store, ros, raw, DETECTION3D_ARRAY))
    got = decode_detections(raw, ros)
    assert got[1] == expect[1] and len(got[0]) == len(expect[0])
    for a, b in zip(got[0], expect[0], strict=True):
        assert same((a.class_id, a.score, a.position_m, a.frame_id, a.stamp_ns),
                    (b.class_id, b.score, b.position_m, b.frame_id, b.stamp_ns))  # fmt: skip


@pytest.mark.parametrize(("ros", "msgtype"), [(1, TF_MESSAGE), (1, TF_MESSAGE_ROS1_OLD), (2, TF_MESSAGE)])
@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_tf_decodes_like_rosbags(ros, msgtype, data):
    store = shipped_typestore(ros)
    trs = []
    for _ in range(data.draw(st.integers(0, 3))):
        tr = make_message(store, "geometry_msgs/msg/TransformStamped", child_frame_id=data.draw(name),
                          header=make_header(store, data.draw(stamp), data.draw(name)))  # fmt: skip
        tr.transform.translation.x, tr.transform.rotation.w = data.draw(f64), data.draw(f64)
        trs.append(tr)
    raw = serialise(store, ros, make_message(store, msgtype, transforms=trs), msgtype)
    assert same(decode_tf(raw, ros), transforms_of(deserialise(store, ros, raw, msgtype)))


def test_layouts_other_than_the_shipped_one_are_not_decoded_directly():
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    foxy = get_typestore(Stores.ROS2_FOXY)
    foxy.register(get_types_from_msg("string id\nfloat64 score\ngeometry_msgs/PoseWithCovariance pose",
                                     "vision_msgs/msg/ObjectHypothesisWithPose"))  # fmt: skip
    box = "geometry_msgs/Pose center\ngeometry_msgs/Vector3 size"
    foxy.register(get_types_from_msg(box, "vision_msgs/msg/BoundingBox3D"))
    foxy.register(get_types_from_msg("std_msgs/Header header\nObjectHypothesisWithPose[] results\nBoundingBox3D bbox\n"
                                     "sensor_msgs/PointCloud2 source_cloud\nbool is_tracking\nstring tracking_id",
                                     "vision_msgs/msg/Detection3D"))  # fmt: skip
    foxy.register(get_types_from_msg("std_msgs/Header header\nDetection3D[] detections", DETECTION3D_ARRAY))
    assert not layout_matches(foxy, DETECTION3D_ARRAY, 2)
    assert layout_matches(shipped_typestore(2), DETECTION3D_ARRAY, 2)
    assert layout_matches(shipped_typestore(1), TF_MESSAGE_ROS1_OLD, 1)
    with pytest.raises(ValueError, match="little-endian"):
        decode_detections(b"\x00\x00\x00\x00", 2)


@st.composite
def detection2d_array(draw, ros):
    store = shipped_typestore(ros)
    dets = []
    for _ in range(draw(st.integers(0, 3))):
        results = []
        for _ in range(draw(st.integers(0, 3))):
            if ros == 2:
                inner = make_message(store, "vision_msgs/msg/ObjectHypothesis", class_id=draw(name), score=draw(f64))
                h = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose", hypothesis=inner)
            else:
                h = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose",
                                 id=draw(st.integers(-(2**63), 2**63 - 1)), score=draw(f64))  # fmt: skip
            h.pose.pose.position.x, h.pose.covariance[5] = draw(f64), 3.0
            results.append(h)
        d = make_message(store, "vision_msgs/msg/Detection2D", results=results,
                         header=make_header(store, draw(st.sampled_from([0, 5_000_000_001])), draw(name)))  # fmt: skip
        c = d.bbox.center
        if ros == 2:
            c.position.x, c.position.y, c.theta = draw(f64), draw(f64), draw(f64)
            d.id = draw(name)
        else:
            c.x, c.y, c.theta = draw(f64), draw(f64), draw(f64)
            img = d.source_img
            img.height, img.encoding, img.step = 3, draw(name), 7
            img.data = np.frombuffer(bytes(draw(st.binary(max_size=9))), dtype=np.uint8)
        d.bbox.size_x, d.bbox.size_y = draw(f64), draw(f64)
        dets.append(d)
    return make_message(store, DETECTION2D_ARRAY, header=make_header(store, draw(stamp), draw(name)), detections=dets)


@pytest.mark.parametrize("ros", [1, 2])
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_detections2d_decode_like_rosbags(ros, data):
    store = shipped_typestore(ros)
    raw = serialise(store, ros, data.draw(detection2d_array(ros)), DETECTION2D_ARRAY)
    expect = boxes_from_array(deserialise(store, ros, raw, DETECTION2D_ARRAY))
    got = decode_detections2d(raw, ros)
    assert got[1:] == expect[1:] and len(got[0]) == len(expect[0])
    for a, b in zip(got[0], expect[0], strict=True):
        assert same(tuple(getattr(a, f) for f in Box2D.__slots__), tuple(getattr(b, f) for f in Box2D.__slots__))


def test_detection2d_layouts_are_decoded_directly_only_when_shipped():
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    assert decoder_for(shipped_typestore(2), DETECTION2D_ARRAY, 2) is not None
    assert decoder_for(shipped_typestore(1), DETECTION2D_ARRAY, 1) is not None
    foxy = get_typestore(Stores.ROS2_FOXY)  # vision_msgs 3.x: geometry_msgs/Pose2D centre, no ObjectHypothesis
    foxy.register(get_types_from_msg("string id\nfloat64 score\ngeometry_msgs/PoseWithCovariance pose",
                                     "vision_msgs/msg/ObjectHypothesisWithPose"))  # fmt: skip
    foxy.register(get_types_from_msg("geometry_msgs/Pose2D center\nfloat64 size_x\nfloat64 size_y",
                                     "vision_msgs/msg/BoundingBox2D"))  # fmt: skip
    foxy.register(get_types_from_msg("std_msgs/Header header\nObjectHypothesisWithPose[] results\nBoundingBox2D bbox\n"
                                     "sensor_msgs/Image source_img\nbool is_tracking\nstring tracking_id",
                                     "vision_msgs/msg/Detection2D"))  # fmt: skip
    foxy.register(get_types_from_msg("std_msgs/Header header\nDetection2D[] detections", DETECTION2D_ARRAY))
    assert decoder_for(foxy, DETECTION2D_ARRAY, 2) is None
    with pytest.raises(ValueError, match="little-endian"):
        decode_detections2d(b"\x00\x00\x00\x00", 2)


@pytest.mark.parametrize("ros", [1, 2])
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_images_decode_like_rosbags_and_give_the_same_depth_pixels(ros, data):
    store = shipped_typestore(ros)
    h, w = data.draw(st.integers(0, 4)), data.draw(st.integers(0, 5))
    encoding = data.draw(st.sampled_from(["16UC1", "32FC1", "mono16", data.draw(name)]))
    itemsize = 4 if encoding == "32FC1" else 2
    step = w * itemsize + data.draw(st.sampled_from([0, 0, 3, 4]))  # padded rows, whole pixels or not
    pixels = bytes(data.draw(st.binary(min_size=h * step, max_size=h * step)))
    msg = make_message(store, IMAGE, header=make_header(store, data.draw(stamp), data.draw(name)), height=h,
                       width=w, encoding=encoding, is_bigendian=data.draw(st.sampled_from([0, 1])), step=step,
                       data=np.frombuffer(pixels, dtype=np.uint8))  # fmt: skip
    raw = serialise(store, ros, msg, IMAGE)
    expect = deserialise(store, ros, raw, IMAGE)
    t_ns, frame, got = decode_image(raw, ros)
    assert (t_ns, frame) == (stamp_ns(expect.header.stamp), expect.header.frame_id)
    assert (got.height, got.width, got.encoding, got.is_bigendian, got.step) == (
        expect.height, expect.width, expect.encoding, expect.is_bigendian, expect.step)  # fmt: skip
    assert bytes(got.data) == bytes(expect.data) == pixels
    try:
        want = depth_units_of_image(expect)
    except BagError as exc:
        with pytest.raises(BagError, match=re.escape(str(exc))):
            depth_units_of_image(got)
    else:
        have = depth_units_of_image(got)
        assert have[1] == want[1] and have[0].dtype == want[0].dtype
        np.testing.assert_array_equal(have[0], want[0])


def test_image_layouts_are_decoded_directly_and_a_short_message_is_refused():
    assert decoder_for(shipped_typestore(2), IMAGE, 2) is not None
    assert decoder_for(shipped_typestore(1), IMAGE, 1) is not None
    store = shipped_typestore(2)
    msg = make_message(store, IMAGE, header=make_header(store, 0, "cam"), height=1, width=2, encoding="16UC1",
                       step=4, data=np.arange(4, dtype=np.uint8))  # fmt: skip
    raw = serialise(store, 2, msg, IMAGE)
    assert bytes(decode_image(raw, 2)[2].data) == bytes([0, 1, 2, 3])
    with pytest.raises(ValueError, match="image data of 4 bytes runs past"):
        decode_image(raw[:-2], 2)
