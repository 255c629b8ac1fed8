"""tools/make_robot_calibration.py: one robot-regime scene of the default model's training objects -> a
calibration file whose percepts name the training object they show; a dataset whose catalogue cannot be rebuilt
is refused."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from semantic_map.tabletop_data import default_training_dir, load_tabletop_dataset
from semantic_map.web.robot_calibration import CALIBRATION_FORMAT, load_calibration_file

ROOT = Path(__file__).resolve().parents[2]


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    tool = ROOT / "tools" / "make_robot_calibration.py"
    return subprocess.run([sys.executable, str(tool), *args], capture_output=True, text=True, check=False)


def test_the_tool_writes_percepts_of_training_objects_and_their_pairs(tmp_path: Path) -> None:
    out, serial = tmp_path / "robot_calibration.json", tmp_path / "serial.json"
    r = _run("--seeds", "5001", "5002", "--scenes", "1", "--out", str(out), "--jobs", "2")
    assert r.returncode == 0, r.stderr
    assert _run("--seeds", "5001", "5002", "--scenes", "1", "--out", str(serial)).returncode == 0
    assert out.read_text() == serial.read_text()  # two processes write the file one does
    doc = json.loads(out.read_text())
    assert doc["format"] == CALIBRATION_FORMAT and doc["seeds"] == [5001, 5002]
    calibration = load_calibration_file(out)
    percepts = calibration.percepts
    progress = [json.loads(line) for line in r.stdout.splitlines()]
    assert len(percepts) == progress[-1]["percepts"] > 0 and len(calibration.pairs) == progress[-1]["pairs"] > 0
    train = {o.id: o for o in load_tabletop_dataset(default_training_dir()).split("train")}
    assert len(train) == 225  # datasets/tabletop_large: 50 objects per noun, 75 of them test objects
    for p in percepts:
        assert p.object_id in train and train[p.object_id].noun == p.noun
        assert p.entity.shape == (91,) and np.all(np.isfinite(p.entity))
    # pairs join percepts of one seed's scene, never across seeds
    first_seed = progress[0]["percepts"]
    assert all((q.first < first_seed) == (q.second < first_seed) for q in calibration.pairs)
    # the committed file is the tool's output over its default seeds, 5 scenes each: seed 5001's first scene
    # begins it, percepts and pairs
    committed = load_calibration_file(ROOT / "datasets" / "tabletop" / "robot_calibration.json")
    assert all(p.object_id in train for p in committed.percepts)
    assert [p.entity.tolist() for p in committed.percepts[:first_seed]] == [
        p.entity.tolist() for p in percepts[:first_seed]
    ]
    n_pairs = progress[0]["pairs"]
    assert committed.pairs[:n_pairs] == calibration.pairs[:n_pairs]
    bad = _run("--seeds", "5001", "--out", str(tmp_path / "bad.json"), "--jobs", "0")
    assert bad.returncode == 2 and "--jobs must be >= 1" in bad.stderr and not (tmp_path / "bad.json").exists()


def test_a_dataset_whose_catalogue_differs_is_refused(tmp_path: Path) -> None:
    src = ROOT / "datasets" / "tabletop"
    bad = tmp_path / "data"
    bad.mkdir()
    for f in src.glob("*.json"):
        if f.name != "robot_calibration.json":
            doc = json.loads(f.read_text())
            if f.name == "manifest.json":
                doc["seed"] = 7  # another catalogue: its ids name other nouns
            (bad / f.name).write_text(json.dumps(doc))
    tool = ROOT / "tools" / "make_robot_calibration.py"
    r = subprocess.run(
        [
            sys.executable,
            str(tool),
            "--train",
            str(bad),
            "--seeds",
            "5001",
            "--scenes",
            "1",
            "--out",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 2 and "is not the training split of" in r.stderr, r.stderr
    assert not (tmp_path / "o").exists()
