"""The replay output writer shared by ``replay`` and ``replay-batch``."""

from __future__ import annotations

import json
from pathlib import Path

from semantic_map import Detection, SemanticMap
from semantic_map.ros import ReplayStats
from semantic_map.ros.outputs import ReplayOutputs, bag_stem, default_outputs, write_replay_outputs


def _map() -> SemanticMap:
    smap = SemanticMap()
    for k in range(3):
        smap.add(Detection("monitor", (1.0 + 0.01 * k, 2.0, 0.9), score=0.9))
    smap.add(Detection("keyboard", (1.1, 1.8, 0.75), score=0.8))
    return smap


def test_default_outputs_are_named_after_the_bag(tmp_path: Path) -> None:
    bag = tmp_path / "walk.mcap"
    bag.write_bytes(b"")
    assert bag_stem(bag) == "walk"
    folder = tmp_path / "out"
    got = default_outputs(bag, folder, markers=False)
    assert got == ReplayOutputs(folder / "walk_map.json", None, folder / "walk_map.png")
    ros2 = tmp_path / "walk_sqlite3"
    ros2.mkdir()
    (ros2 / "metadata.yaml").write_text("")
    (ros2 / "walk_sqlite3_0.db3").write_bytes(b"x")
    assert bag_stem(ros2) == "walk_sqlite3"


def test_only_the_asked_outputs_are_written_and_the_map_carries_the_frame(tmp_path: Path) -> None:
    stats = ReplayStats()
    stats.map_frame = "odom"
    out = tmp_path / "m.json"
    written = write_replay_outputs(tmp_path / "walk.mcap", _map(), stats, ReplayOutputs(map_json=out))
    assert written == [out]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.json"]
    doc = json.loads(out.read_text())
    assert doc["frame"] == "odom"
    assert sorted(o["label"] for o in doc["objects"]) == ["keyboard", "monitor"]
