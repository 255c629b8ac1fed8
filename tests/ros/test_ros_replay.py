"""Replay: the same map from every form, detections where the scene has objects, and every way a
detection can be dropped counted under its reason."""

from __future__ import annotations

import json
import logging
import math
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest
from ros_fixtures import (
    T0_NS,
    det_array,
    expected_position,
    late_tf_bag,
    simple_bag,
    tf_msg,
    tiny_scene,
    toy_bundle,
    write_bag,
)

from semantic_map.errors import BagError, InputError
from semantic_map.ros import DropReason, ReplayStats, format_summary, iter_detections, map_document, replay
from semantic_map.ros.msgdefs import DETECTION3D_ARRAY, TF_MESSAGE

DESK = [("desk", 0.9, (1, 0, 0))]


def run(path, **kw):
    st = ReplayStats()
    smap = replay(path, models=toy_bundle(), stats=st, label_map=kw.pop("label_map", "vocabulary"), **kw)
    return smap, st


def test_every_form_gives_the_identical_map(tiny_bags):
    paths, _rec = tiny_bags
    texts = {form: json.dumps(map_document(run(p)[0]), sort_keys=True) for form, p in paths.items()}
    assert len(set(texts.values())) == 1, sorted(texts)


def test_tiny_walk_rooms_and_objects(tiny_bags):
    paths, rec = tiny_bags
    smap, st = run(paths["mcap"])
    scene = tiny_scene()
    assert rec.seen_objects == {o.id for o in scene.objects}
    assert Counter(o.label for o in smap.objects) == Counter(o.label for o in scene.objects)
    assert [p.type for p in smap.places] == ["office", "kitchen"]
    assert st.doors_used > 0 and st.poses > 0 and st.dropped[DropReason.UNMAPPED] > 0
    assert st.dropped_total == sum(st.dropped.values())
    assert st.detections_used + st.dropped_total == st.detections_seen


def test_map_frame_detections_lie_on_scene_objects(tiny_bags):
    """Oracle: every detection is near a scene object of its label (noise sigma <= 0.05 m here)."""
    paths, _ = tiny_bags
    scene = tiny_scene()
    dets = list(iter_detections(paths["ros1"], label_map="vocabulary"))
    assert dets and [d.stamp for d in dets] == sorted(d.stamp for d in dets)
    for d in dets:
        if d.label == "door":
            targets = [door.position for door in scene.doors]
        else:
            targets = [o.position for o in scene.objects if o.label == d.label]
        dist = min(float(np.linalg.norm(np.subtract(d.position, t))) for t in targets)
        assert dist < 0.25, (d, dist)


def test_interpolated_transform_places_the_detection_exactly(tmp_path):
    path = simple_bag(tmp_path / "s.mcap", frames=10)
    dets = list(iter_detections(path, label_map="vocabulary"))
    assert len(dets) == 11
    for d in dets:
        assert np.allclose(d.position, expected_position(round(d.stamp * 1e9)), atol=1e-9)


def test_trajectory_is_sampled_on_the_pose_period(tmp_path):
    path = simple_bag(tmp_path / "s.bag", frames=10)
    smap, st = run(path, pose_period_s=0.25)
    t = [p[0] for p in smap.trajectory]
    assert np.allclose(np.diff(t), 0.25, atol=1e-6) and st.poses == len(t) == 5  # 0 .. 1 s
    assert np.allclose([p[1] for p in smap.trajectory], [10 + (x - T0_NS / 1e9) for x in t], atol=1e-6)


def test_detections_before_any_transform_are_dropped_and_counted(tmp_path):
    path = simple_bag(tmp_path / "s.mcap", frames=5, det_before_tf=3)
    _, st = run(path)
    assert st.dropped[DropReason.TF_PAST] == 3
    assert st.detections_used == 6
    assert "tf_past 3" in format_summary(st)


def test_nan_transform_is_rejected_and_the_neighbours_interpolate(tmp_path):
    path = simple_bag(tmp_path / "s.mcap", frames=5, nan_tf_at=3)
    _, st = run(path)
    assert st.tf_rejected == 1 and st.detections_used == 6
    assert "1 TF transforms rejected" in format_summary(st)


def test_unmapped_low_and_bad_scores_empty_arrays(tmp_path):
    msgs = [("/tf_static", TF_MESSAGE, T0_NS - 5, lambda s: tf_msg(s, "map", "camera", T0_NS))]
    dets = [("desk", 0.9, (1, 0, 0)), ("person", 0.9, (1, 0, 0)), ("monitor", 0.1, (1, 0, 0)),
            ("mouse", 1.5, (1, 0, 0)), ("keyboard", 0.8, (math.nan, 0, 0))]  # fmt: skip
    for k in range(4):
        t = T0_NS + k * 100_000_000
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 1, lambda s, t=t: det_array(s, t, "camera", dets)))
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 2, lambda s, t=t: det_array(s, t, "camera", [])))
    path = write_bag(tmp_path / "s.mcap", msgs)
    _, st = run(path, min_score=0.3)
    assert st.empty_arrays == 4 and st.detection_messages == 8 and st.detections_seen == 20
    assert st.dropped == Counter({DropReason.UNMAPPED: 4, DropReason.LOW_SCORE: 4, DropReason.BAD_SCORE: 4,
                                  DropReason.NON_FINITE: 4})  # fmt: skip
    assert st.unmapped_classes == Counter({"person": 4}) and st.detections_used == 4
    line = format_summary(st)
    assert "unmapped_class 4 [person: 4]" in line and "4 of 20 detections used" in line and "4 empty" in line


def test_missing_chain_times_out_and_the_end_of_bag_is_counted(tmp_path):
    msgs = [("/tf", TF_MESSAGE, T0_NS + k * 10**8, lambda s, k=k: tf_msg(s, "map", "base_link", T0_NS + k * 10**8))
            for k in range(30)]  # fmt: skip
    # the camera is in the TF, but under a root that never connects to the map (an unknown frame is
    # counted as unknown_frame: tests/ros/test_ros_bad_input.py)
    msgs.append(("/tf_static", TF_MESSAGE, T0_NS - 5, lambda s: tf_msg(s, "rig", "camera", T0_NS)))
    for k in range(20):
        t = T0_NS + k * 10**8
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 7, lambda s, t=t: det_array(s, t, "camera", DESK)))
    msgs.sort(key=lambda m: m[2])
    path = write_bag(tmp_path / "s.bag", msgs)
    _, st = run(path, tf_wait_s=0.35)
    # arrays wait 0.35 s after arrival; the last ones are still waiting when the bag ends at 2.9 s
    assert st.dropped[DropReason.TF_TIMEOUT] + st.dropped[DropReason.END_OF_BAG] == 20
    assert st.dropped[DropReason.END_OF_BAG] == 0 and st.detections_used == 0
    _, st = run(path, tf_wait_s=5.0)
    assert st.dropped[DropReason.END_OF_BAG] == 20


def test_odom_fallback_warns_and_explicit_frame_must_exist(tmp_path, caplog):
    path = simple_bag(tmp_path / "s.mcap", frames=5, map_frame="odom_root")
    with pytest.raises(BagError, match=r"frame 'world' is not in the bag's TF tree.*odom_root.*--map-frame"):
        run(path, map_frame="world")
    _, st = run(path, map_frame="odom_root")
    assert st.map_frame == "odom_root" and st.detections_used == 6
    only_odom = tmp_path / "o.mcap"
    msgs = [("/tf_static", TF_MESSAGE, T0_NS - 5, lambda s: tf_msg(s, "base_link", "camera", T0_NS))]
    for k in range(5):
        t = T0_NS + k * 10**8
        msgs.append(("/tf", TF_MESSAGE, t + 1, lambda s, t=t, k=k: tf_msg(s, "odom", "base_link", t, (k / 10, 0, 0))))
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 2, lambda s, t=t: det_array(s, t, "camera", DESK)))
    write_bag(only_odom, msgs)
    with caplog.at_level(logging.WARNING, logger="semantic_map.ros"):
        _, st = run(only_odom)
    assert st.map_frame == "odom" and st.detections_used == 5
    assert any("using 'odom'" in r.getMessage() for r in caplog.records)


def test_no_detection_topic_names_what_the_bag_has(tmp_path):
    path = write_bag(tmp_path / "t.mcap", [("/tf", TF_MESSAGE, T0_NS, lambda s: tf_msg(s, "map", "base_link", T0_NS))])
    expect = r"no vision_msgs/msg/Detection3DArray topic; its topics are: /tf \(tf2_msgs/msg/TFMessage, 1\)"
    with pytest.raises(BagError, match=expect):
        run(path)
    with pytest.raises(BagError, match=r"topic '/tf' carries tf2_msgs/msg/TFMessage, not vision_msgs"):
        run(path, detections_topic="/tf")
    with pytest.raises(BagError, match=r"no topic '/nope'"):
        run(path, detections_topic="/nope")


def test_bad_options():
    with pytest.raises(InputError, match="unknown replay option"):
        list(iter_detections("x.bag", min_scor=0.1))
    with pytest.raises(InputError, match="min_score must lie in"):
        list(iter_detections("x.bag", min_score=2))
    with pytest.raises(InputError, match="tf_wait_s"):
        list(iter_detections("x.bag", tf_wait_s=0))


def test_bag_without_definitions_uses_the_shipped_ones(tmp_path):
    import apsw

    path = simple_bag(tmp_path / "s_dir", frames=5, storage="sqlite3")
    con = apsw.Connection(str(next(path.glob("*.db3"))))
    con.execute("DELETE FROM message_definitions")
    con.close()
    dets = list(iter_detections(path, label_map="vocabulary"))
    assert len(dets) == 6 and all(np.allclose(d.position, expected_position(round(d.stamp * 1e9))) for d in dets)


def test_foxy_layout_from_the_bags_own_definitions(tmp_path):
    """vision_msgs 2.x (Foxy/Galactic): string id and score on the hypothesis itself, tracking fields."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    from semantic_map.ros.writer import BagWriter, make_header, make_message

    store = get_typestore(Stores.ROS2_FOXY)
    for text, name in [
        ("string id\nfloat64 score\ngeometry_msgs/PoseWithCovariance pose", "ObjectHypothesisWithPose"),
        ("geometry_msgs/Pose center\ngeometry_msgs/Vector3 size", "BoundingBox3D"),
        ("std_msgs/Header header\nObjectHypothesisWithPose[] results\nBoundingBox3D bbox\n"
         "sensor_msgs/PointCloud2 source_cloud\nbool is_tracking\nstring tracking_id", "Detection3D"),
        ("std_msgs/Header header\nDetection3D[] detections", "Detection3DArray"),
    ]:  # fmt: skip
        store.register(get_types_from_msg(text, f"vision_msgs/msg/{name}"))
    path = tmp_path / "foxy.mcap"
    with BagWriter(path, store=store) as w:
        c_tf = w.add_topic("/tf_static", TF_MESSAGE, latched=True)
        c_det = w.add_topic("/objects", DETECTION3D_ARRAY)
        w.write(c_tf, T0_NS, tf_msg(store, "map", "cam", T0_NS, (1, 2, 3)))
        for k in range(3):
            t = T0_NS + k * 10**8
            h = make_message(store, "vision_msgs/msg/ObjectHypothesisWithPose", id="mug", score=0.7)
            h.pose.pose.position.x = 0.5
            d = make_message(store, "vision_msgs/msg/Detection3D", header=make_header(store, t, "cam"), results=[h])
            w.write(c_det, t + 5, make_message(store, DETECTION3D_ARRAY, header=make_header(store, t, "cam"),
                                               detections=[d]))  # fmt: skip
    st = ReplayStats()
    dets = list(iter_detections(path, stats=st))
    assert [(d.label, d.position, d.score) for d in dets] == [("mug", (1.5, 2.0, 3.0), 0.7)] * 3
    assert st.detections_topic == "/objects"


@pytest.mark.parametrize("form", ["mcap", "ros1"])
def test_tf_that_starts_late_still_makes_the_map(tiny_bags, tmp_path, form):
    """The recorder started 10 s before the robot's stack: /tf_static at the start, /tf (map, odom,
    base_link) 10 s later. The frame is in the bag's TF, so the bag replays into the same map as the walk
    itself; the arrays logged before any /tf are dropped and counted."""
    paths, _rec = tiny_bags
    late = late_tf_bag(tmp_path / ("late.mcap" if form == "mcap" else "late.bag"), paths[form], early_arrays=20)
    smap, st = run(late)
    assert st.map_frame == "map"
    assert [p.type for p in smap.places] == ["office", "kitchen"]
    ref, ref_st = run(paths[form])
    assert json.dumps(map_document(smap), sort_keys=True) == json.dumps(map_document(ref), sort_keys=True)
    assert st.dropped[DropReason.TF_TIMEOUT] == ref_st.dropped[DropReason.TF_TIMEOUT] + 20
    assert st.detections_used == ref_st.detections_used
    assert st.detections_used + st.dropped_total == st.detections_seen


def test_map_frame_that_appears_late_is_preferred_to_odom(tmp_path):
    """odom -> base_link from the start, map -> odom only after 6 s: the map frame is 'map', not the odom
    fallback; the detections before map -> odom are counted, those after it are used."""
    msgs = [("/tf_static", TF_MESSAGE, T0_NS - 5, lambda s: tf_msg(s, "base_link", "camera", T0_NS))]
    for k in range(100):
        t = T0_NS + k * 10**8
        msgs.append(("/tf", TF_MESSAGE, t + 1, lambda s, t=t, k=k: tf_msg(s, "odom", "base_link", t, (k / 10, 0, 0))))
        if k >= 60:
            msgs.append(("/tf", TF_MESSAGE, t + 2, lambda s, t=t: tf_msg(s, "map", "odom", t, (10, 0, 0))))
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 3, lambda s, t=t: det_array(s, t, "camera", DESK)))
    path = write_bag(tmp_path / "s.mcap", msgs)
    _, st = run(path)
    assert st.map_frame == "map"
    assert st.detections_used == 40 and st.dropped_total == 60
    assert st.dropped[DropReason.TF_TIMEOUT] + st.dropped[DropReason.TF_PAST] == 60
    with pytest.raises(BagError, match=r"frame 'world' is not in the bag's TF tree \(frames seen: base_link, "
                                       r"camera, map, odom\)"):  # fmt: skip
        run(path, map_frame="world")


def test_replaying_with_the_shipped_models_imports_neither_scikit_learn_nor_scipy(tiny_bags):
    """A saved model is plain tables at inference: loading both shipped files and replaying a bag with one
    (its rooms typed by it) leaves scikit-learn unimported — a user's replay does not pay its import (about
    2 s) — and scipy too (its first import costs about half a second; the replay needs none of it)."""
    paths, _ = tiny_bags
    code = (
        "import sys\n"
        "from semantic_map.concepts import SHIPPED_MODELS, load_model_set\n"
        "from semantic_map.ros import replay\n"
        "sets = [load_model_set(name) for name in SHIPPED_MODELS]\n"
        f"smap = replay({str(paths['mcap'])!r}, models=sets[0].bundle(), label_map='vocabulary')\n"
        "print([p.type for p in smap.places], sorted({m.split('.')[0] for m in sys.modules} & {'sklearn', 'scipy'}))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip().splitlines()[-1] == "['office', 'kitchen'] []", out.stdout + out.stderr
