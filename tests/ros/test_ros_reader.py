"""The bag reader: every real bag in shared/data/rosbags, the three forms we write, damaged files."""

from __future__ import annotations

import shutil

import pytest
from ros_fixtures import SHARED_BAGS, simple_bag, simple_bag_count

from semantic_map.errors import BagError
from semantic_map.ros.msgdefs import TF_MESSAGE, TF_MESSAGE_ROS1_OLD
from semantic_map.ros.reader import BagReader
from semantic_map.ros.tf_buffer import TfBuffer, TfStatus

REAL = [
    "rosbag2_talker_sqlite3", "rosbag2_talker_mcap", "rosbag2_cdr_test_sqlite3", "robot_localization/test1.bag",
    "rosbagjs/example.bag", "rosbag2_talker_mcap/talker.mcap", "rosbag2_talker_sqlite3/talker.db3",
    "rosbag2_cdr_test_sqlite3/cdr_test_0.db3",
]  # fmt: skip
needs_shared = pytest.mark.skipif(not SHARED_BAGS.is_dir(), reason="../shared/data/rosbags is absent")


@needs_shared
@pytest.mark.parametrize("name", REAL)
def test_every_real_bag_reads_every_message(name):
    with BagReader(SHARED_BAGS / name) as bag:
        expected = bag.message_count
        got = sum(1 for _ in bag.messages())
        assert expected > 0 and got == expected
        assert not bag.undecodable and not bag.unknown_types
        assert all(t.msgtype.count("/msg/") == 1 for t in bag.topics)


@needs_shared
def test_talker_folder_with_stub_definitions_decodes_through_the_shipped_ones():
    with BagReader(SHARED_BAGS / "rosbag2_talker_sqlite3") as bag:
        logs = [m.msg for m in bag.messages(["/rosout"])]
        assert len(logs) == 10 and all(isinstance(x.msg, str) and x.msg for x in logs)
        assert bag.fallback_types == {"rcl_interfaces/msg/Log"}


@needs_shared
def test_rosbagjs_old_tf_and_static_tf_load_into_the_buffer():
    tf = TfBuffer(cache_time_s=1000.0)
    with BagReader(SHARED_BAGS / "rosbagjs" / "example.bag") as bag:
        types = {t.name: t.msgtype for t in bag.topics}
        assert types["/tf"] == TF_MESSAGE_ROS1_OLD and types["/tf_static"] == TF_MESSAGE
        kept = n = 0
        last = 0
        for m in bag.messages(["/tf", "/tf_static"]):
            n += len(m.msg.transforms)
            kept += tf.add_tf_message(m.msg, static=m.topic == "/tf_static")
            last = max([last] + [tr.header.stamp.sec * 10**9 + tr.header.stamp.nanosec for tr in m.msg.transforms])
    assert n > 2000 and kept == n
    frames = tf.frames
    assert {"world", "turtle1", "turtle2"} <= frames
    res = tf.lookup("world", "turtle1", last - 10**8)
    assert res.status is TfStatus.OK and res.transform is not None


@pytest.mark.parametrize(("name", "storage"), [("a.bag", ""), ("a.mcap", ""), ("a.db3", ""), ("m_dir", "mcap"),
                                             ("s_dir", "sqlite3")])  # fmt: skip
def test_our_forms_read_back(tmp_path, name, storage):
    path = simple_bag(tmp_path / name, frames=5, storage=storage or "mcap")
    with BagReader(path) as bag:
        assert bag.kind == {"a.bag": "ros1", "a.mcap": "ros2-mcap", "a.db3": "ros2-db3"}.get(name, "ros2-dir")
        assert {t.name for t in bag.topics} == {"/tf", "/tf_static", "/detections"}
        assert sum(1 for _ in bag.messages()) == bag.message_count == simple_bag_count(5)


def test_folder_without_metadata_reads_its_storage_file(tmp_path):
    path = simple_bag(tmp_path / "a_dir", frames=5)
    (path / "metadata.yaml").unlink()
    with BagReader(path) as bag:
        assert bag.message_count == simple_bag_count(5)


@pytest.mark.parametrize("name", ["a.bag", "a.mcap", "a.db3"])
@pytest.mark.parametrize("damage", ["half", "empty", "junk", "garbage"])
def test_damaged_bags_raise_bag_error_naming_the_file(tmp_path, name, damage):
    path = simple_bag(tmp_path / name, frames=150)
    data = path.read_bytes()
    mid = len(data) // 2
    path.write_bytes({"half": data[:mid], "empty": b"", "junk": b"not a bag " * 20,
                      "garbage": data[:mid] + bytes(range(256)) * 40 + data[mid + 10240:]}[damage])  # fmt: skip
    with pytest.raises(BagError, match=rf"{name}.*(truncated or corrupt|truncated, corrupt)"), BagReader(path) as bag:
        for _ in bag.messages():
            pass


def test_unknown_paths(tmp_path):
    with pytest.raises(BagError, match="does not exist"):
        BagReader(tmp_path / "nope.bag")
    (tmp_path / "x.txt").write_text("hi")
    with pytest.raises(BagError, match=r"suffix '\.txt'.*\.bag.*\.mcap"):
        BagReader(tmp_path / "x.txt")
    (tmp_path / "emptydir").mkdir()
    with pytest.raises(BagError, match=r"without metadata\.yaml"):
        BagReader(tmp_path / "emptydir").open()


def test_type_without_any_definition_is_skipped_and_counted(tmp_path):
    """A ROS 2 folder whose metadata names a type nobody defines (definitions stripped)."""
    src = simple_bag(tmp_path / "b_dir", frames=3, storage="sqlite3")
    import apsw

    db = next(src.glob("*.db3"))
    con = apsw.Connection(str(db))
    con.execute("DELETE FROM message_definitions")
    con.execute("UPDATE topics SET type='my_msgs/msg/Secret' WHERE name='/detections'")
    con.close()
    meta = src / "metadata.yaml"
    meta.write_text(meta.read_text().replace("vision_msgs/msg/Detection3DArray", "my_msgs/msg/Secret"))
    with BagReader(src) as bag:
        assert bag.unknown_types == {"/detections": "my_msgs/msg/Secret"}
        n = sum(1 for _ in bag.messages())
        assert n == bag.message_count - bag.undecodable["/detections"] and bag.undecodable["/detections"] == 4
    shutil.rmtree(src)
