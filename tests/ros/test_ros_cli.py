"""`python -m semantic_map replay` end to end, and its bad-input exits.

The command module is ``semantic_map.cli.replay``; until the lead adds it to COMMAND_MODULES the test
runs the same main() with the module appended (the subprocess path stays the same otherwise).
"""

from __future__ import annotations

import json
import subprocess
import sys

from ros_fixtures import T0_NS, late_tf_bag, tf_msg, write_bag

from semantic_map.cli import COMMAND_MODULES
from semantic_map.ros.markers import MARKER_TOPIC
from semantic_map.ros.msgdefs import TF_MESSAGE
from semantic_map.ros.reader import BagReader

MODULE = "semantic_map.cli.replay"


def cli(*args, cwd=None):
    if MODULE in COMMAND_MODULES:
        cmd = [sys.executable, "-m", "semantic_map", *args]
    else:  # not registered yet: the same main() with the module appended
        code = (f"import sys, semantic_map.cli as c; c.COMMAND_MODULES = (*c.COMMAND_MODULES, {MODULE!r}); "
                "raise SystemExit(c.main(sys.argv[1:]))")  # fmt: skip
        cmd = [sys.executable, "-c", code, *args]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, timeout=120)


def test_replay_writes_map_markers_and_png_named_after_the_bag(tiny_bags, toy_models_file, tmp_path):
    paths, _ = tiny_bags
    r = cli("replay", str(paths["ros1"]), "--label-map", "vocabulary", "--models", str(toy_models_file),
            "--min-score", "0.2", "--quiet", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert {p.name for p in tmp_path.iterdir()} == {"walk_map.json", "walk_markers.mcap", "walk_map.png"}
    assert "replay [" not in r.stderr  # --quiet: no progress bar
    summary = [ln for ln in r.stdout.splitlines() if ln.startswith("replay:")]
    assert len(summary) == 1
    doc = json.loads((tmp_path / "walk_map.json").read_text())
    assert doc["format"] == "semantic_map.map/2" and doc["frame"] == "map"
    for key in ("objects", "groups", "places", "trajectory"):
        assert doc[key], key
    assert {"id", "label", "position", "sightings", "group"} <= set(doc["objects"][0])
    assert {"id", "concept", "outcome", "posterior", "objects"} <= set(doc["groups"][0])
    assert {"id", "type", "posterior", "groups"} <= set(doc["places"][0])
    assert len(doc["trajectory"][0]) == 4
    assert f"{len(doc['objects'])} objects, {len(doc['groups'])} groups, {len(doc['places'])} places" in summary[0]
    with BagReader(tmp_path / "walk_markers.mcap") as bag:
        assert [t.name for t in bag.topics] == [MARKER_TOPIC]
    assert (tmp_path / "walk_map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_only_the_outputs_asked_for(tiny_bags, toy_models_file, tmp_path):
    paths, _ = tiny_bags
    out = tmp_path / "sub" / "m.json"
    r = cli("replay", str(paths["mcap"]), "--out", str(out), "--label-map", "vocabulary",
            "--models", str(toy_models_file), cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert json.loads(out.read_text())["objects"]
    assert {p.name for p in tmp_path.iterdir()} == {"sub"}
    assert "replay [" in r.stderr  # the progress bar


def test_bad_inputs_exit_2_without_traceback(tmp_path):
    no_det = write_bag(tmp_path / "tf_only.mcap", [("/tf", TF_MESSAGE, T0_NS, lambda s: tf_msg(s, "map", "b", T0_NS))])
    broken = tmp_path / "broken.bag"
    broken.write_bytes(b"#ROSBAG V2.0\n" + b"\0" * 50)
    cases = [
        (["replay", str(no_det)],
         "no vision_msgs/msg/Detection3DArray topic; its topics are: /tf (tf2_msgs/msg/TFMessage, 1)"),
        (["replay", str(tmp_path / "missing.bag")], "does not exist"),
        (["replay", str(broken)], "cannot open bag"),
    ]
    for args, needle in cases:
        r = cli(*args, "--out", str(tmp_path / "x.json"))
        assert r.returncode == 2, (args, r.stderr)
        assert "Traceback" not in r.stderr and needle in r.stderr, (args, r.stderr)
        assert not (tmp_path / "x.json").exists()


def test_replay_and_replay_batch_of_a_bag_whose_tf_starts_late(tiny_bags, toy_models_file, tmp_path):
    """/tf begins 10 s after the bag (and after /tf_static): both commands type an office and a kitchen, and
    report the arrays that came before any transform as dropped."""
    paths, _ = tiny_bags
    runs = tmp_path / "runs"
    runs.mkdir()
    late = late_tf_bag(runs / "late.mcap", paths["mcap"], early_arrays=20)
    out = tmp_path / "late_map.json"
    r = cli("replay", str(late), "--out", str(out), "--label-map", "vocabulary", "--models", str(toy_models_file),
            "--quiet")  # fmt: skip
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    assert [p["type"] for p in doc["places"]] == ["office", "kitchen"]
    assert doc["frame"] == "map"
    assert "dropped (tf_timeout 20;" in r.stdout, r.stdout  # the tiny walk itself drops none for TF
    batch = tmp_path / "batch"
    r = subprocess.run([sys.executable, "-m", "semantic_map", "replay-batch", str(runs), "--workers", "1",
                        "--out", str(batch), "--label-map", "vocabulary", "--models", str(toy_models_file),
                        "--no-png", "--quiet"], capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "ok      late_mcap: " in r.stdout and "places (office, kitchen)" in r.stdout, r.stdout
