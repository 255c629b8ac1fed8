"""tools/make_robot_calibration.py: one robot-regime scene of the training objects -> a calibration file whose
percepts name the training object they show."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from semantic_map.sim.tabletop.objects import build_catalogue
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
    train = {s.id: s for s in build_catalogue(0) if s.split == "train"}
    for p in percepts:
        assert p.object_id in train and train[p.object_id].noun == p.noun
        assert p.entity.shape == (91,) and np.all(np.isfinite(p.entity))
    # the committed file is the tool's output over its default seeds: its percepts carry objects too
    committed = load_calibration(ROOT / "datasets" / "tabletop" / "robot_calibration.json")
    assert all(p.object_id in train for p in committed)
    assert [p.entity.tolist() for p in committed[: len(percepts)]] == [p.entity.tolist() for p in percepts]
