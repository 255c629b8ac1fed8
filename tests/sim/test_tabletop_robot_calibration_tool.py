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
from semantic_map.web.robot_calibration import CALIBRATION_FORMAT, load_calibration

ROOT = Path(__file__).resolve().parents[2]


def test_the_tool_writes_percepts_of_training_objects(tmp_path: Path) -> None:
    out = tmp_path / "robot_calibration.json"
    tool = ROOT / "tools" / "make_robot_calibration.py"
    r = subprocess.run(
        [sys.executable, str(tool), "--seeds", "5001", "--scenes", "1", "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    assert doc["format"] == CALIBRATION_FORMAT and doc["seeds"] == [5001]
    percepts = load_calibration(out)
    assert len(percepts) == json.loads(r.stdout.splitlines()[-1])["percepts"] > 0
    train = {o.id: o for o in load_tabletop_dataset(default_training_dir()).split("train")}
    assert len(train) == 225  # datasets/tabletop_large: 50 objects per noun, 75 of them test objects
    for p in percepts:
        assert p.object_id in train and train[p.object_id].noun == p.noun
        assert p.entity.shape == (91,) and np.all(np.isfinite(p.entity))
    # the committed file is the tool's output over its default seeds: its percepts carry objects too
    committed = load_calibration(ROOT / "datasets" / "tabletop" / "robot_calibration.json")
    assert all(p.object_id in train for p in committed)
    assert [p.entity.tolist() for p in committed[: len(percepts)]] == [p.entity.tolist() for p in percepts]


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
