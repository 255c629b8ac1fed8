"""Subprocess tests of ``evaluate tabletop --regime robot``."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from test_web_cli import needs_data
from test_web_cli import run as run_cli


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return run_cli(*args, timeout_s=600)  # a robot-regime evaluation renders and segments its scenes


def test_robot_regime_needs_a_seed() -> None:
    r = run("evaluate", "tabletop", "--regime", "robot")
    assert r.returncode == 2
    assert r.stderr.startswith("error:") and "--seed" in r.stderr and "Traceback" not in r.stderr


def test_saved_scenes_need_their_files(tmp_path: Path) -> None:
    r = run("evaluate", "tabletop", "--robot-scenes", str(tmp_path))
    assert r.returncode == 2 and "robot_scenes.json" in r.stderr and "simulate tabletop --regime robot" in r.stderr
    r = run("evaluate", "tabletop", "--robot-scenes", str(tmp_path), "--seed", "3")
    assert r.returncode == 2 and "give one of them" in r.stderr


@needs_data
def test_robot_regime_scores_percepts_against_the_true_objects(tmp_path: Path) -> None:
    # seed 262: its first scene holds 6 objects (the fewest the regime draws), so the runs stay short
    sim = run(
        "simulate", "tabletop", "--regime", "robot", "--seed", "262", "--generated-scenes", "1",
        "--queries-per-scene", "20", "--out", str(tmp_path / "robot"),
    )  # fmt: skip
    assert sim.returncode == 0, sim.stderr
    assert {p.name for p in (tmp_path / "robot").iterdir()} == {
        "robot_scenes.json", "robot_queries.json", "robot_manifest.json"
    }  # fmt: skip
    out, saved = tmp_path / "robot.json", tmp_path / "saved.json"
    fresh = ("--seed", "262", "--scenes", "1", "--regime", "robot")
    r = run("evaluate", "tabletop", *fresh, "--json", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert "fresh robot scenes from seed 262" in r.stdout
    doc = json.loads(out.read_text())
    assert doc["source"]["regime"] == "robot"
    assert 6 <= doc["objects"] <= 20 and doc["relations"] == doc["objects"] * (doc["objects"] - 1) // 2
    seg = doc["segmentation"]
    assert set(seg) == {"percepts", "merged", "fragments", "unmatched"}
    # every percept hosts an object, or is a fragment; a merged percept hosts two or more
    assert seg["percepts"] - seg["fragments"] <= doc["objects"] - seg["merged"] - seg["unmatched"]
    assert doc["counts"]["web"]["nouns"] == doc["objects"]
    # the committed calibration percepts record their objects: every exclusive group gets a temperature
    temps = doc["calibration_temperatures"]
    assert doc["calibration_percepts"] > 0
    assert set(temps) == {"nouns", "hard|soft", "noisy|silent", "tall|short", "thin|thick", "round|edgy"}
    assert all(0.05 <= t <= 20.0 for t in temps.values())
    assert 0.0 <= doc["calibration_clique_weight"] <= 2.0  # fitted on the same readings
    # the committed file's pairs of one-object percepts teach the four horizontal relations' laws
    assert doc["calibration_relation_pairs"] > 1000
    assert doc["calibration_relation_laws"] == ["behind", "in_front_of", "left", "right"]
    r = run("evaluate", "tabletop", "--robot-scenes", str(tmp_path / "robot"), "--json", str(saved), "--quiet")
    assert r.returncode == 0, r.stderr
    back = json.loads(saved.read_text())
    assert back["counts"] == doc["counts"] and back["segmentation"] == seg  # the saved scenes are the fresh ones
    # a robot-regime record answers questions on what the robot perceived, with the calibrated detectors
    scenes_file = tmp_path / "robot" / "robot_scenes.json"
    record = json.loads(scenes_file.read_text())[0]
    percept_ids = sorted(o["id"] for o in record["percepts"]["objects"])
    answer = tmp_path / "answer.json"
    r = run("query", "How many objects are on the table?", "--scene", str(scenes_file), "--json", str(answer))
    assert r.returncode == 0, r.stderr
    head = f"robot-regime scene {record['id']}: {len(percept_ids)} percepts"
    assert f"{head}; nouns and adjectives calibrated" in r.stdout
    got = json.loads(answer.read_text())
    assert got["query"]["kind"] == "count" and got["answer"]["kind"] == "count"
    assert got["answer"]["value"] == len(percept_ids) and got["answer"]["objects"] == percept_ids
    assert sorted(o["id"] for o in got["scene"]["objects"]) == percept_ids and got["scene"]["id"] == record["id"]
    r = run("query", "Is there a ball?", "--scene", str(scenes_file), "--no-robot-calibration")
    assert r.returncode == 0, r.stderr
    assert f"{head}\n" in r.stdout


def test_a_robot_record_without_percepts_is_refused(tmp_path: Path) -> None:
    bad = tmp_path / "robot_scenes.json"
    bad.write_text(json.dumps([{"id": "robot_1_000", "percepts": [1, 2], "truth": {}}]))
    r = run("query", "Is there a ball?", "--scene", str(bad))
    assert r.returncode == 2 and r.stderr.startswith("error:") and "Traceback" not in r.stderr
    assert "percepts" in r.stderr and "expected the perceived scene" in r.stderr
