import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PLACES = ROOT / "datasets" / "places"


def run(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "semantic_map", *args], capture_output=True, text=True, cwd=cwd, timeout=120
    )


@pytest.fixture()
def tiny_data(tmp_path):
    d = tmp_path / "places"
    d.mkdir()
    for name in ("office_01", "office_02", "office_07", "kitchen_01", "kitchen_02", "kitchen_04"):
        shutil.copy(PLACES / f"{name}.json", d / f"{name}.json")
    return d


def test_train_then_evaluate_without_retraining(tiny_data, tmp_path):
    model = tmp_path / "m.json"
    r = run("train", "places", "--data", str(tiny_data), "--out", str(model))
    assert r.returncode == 0, r.stderr
    doc = json.loads(model.read_text())
    assert doc["format"] == "semantic_map.models/1"
    assert sorted(doc["provenance"]["data"]["places"]) == ["kitchen_01", "kitchen_02", "office_01", "office_02"]
    out = tmp_path / "t.json"
    figs = tmp_path / "figs"
    r = run("evaluate", "places", "--data", str(tiny_data), "--models", str(model), "--json", str(out),
            "--figures", str(figs), "--quiet")
    assert r.returncode == 0, r.stderr
    assert "TABLE I " in r.stdout and "TABLE IV" in r.stdout and "paper" in r.stdout
    tables = json.loads(out.read_text())
    assert set(tables) == {"clustering", "conceptualization", "places", "no_truth_groups"}
    assert tables["no_truth_groups"] == []
    assert set(tables["clustering"]) == {"singleton", "fused_or_broken", "correct", "total"}
    n_objects = sum(len(json.loads(f.read_text())["objects"]) for f in tiny_data.iterdir())
    assert tables["clustering"]["total"] == n_objects
    assert sum(v for k, v in tables["clustering"].items() if k != "total") == n_objects
    for variant in ("distinctiveness", "constrained"):
        keys = {"incorrect", "not_classified", "multiple_acceptable", "correct"}
        assert set(tables["conceptualization"][variant]) == keys
        assert sum(tables["conceptualization"][variant].values()) == n_objects
        assert tables["places"][variant]["office"][1] == 3 and tables["places"][variant]["kitchen"][1] == 3
    pngs = sorted(p.name for p in figs.iterdir())
    assert pngs == sorted(f"{p.stem}.png" for p in tiny_data.iterdir())
    assert (figs / "office_01.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_missing_data_folder_is_a_clean_error(tmp_path):
    r = run("evaluate", "places", "--data", str(tmp_path / "nope"))
    assert r.returncode == 2
    assert r.stderr.startswith("error: --data") and "Traceback" not in r.stderr


def test_malformed_place_file_names_file_and_field(tiny_data):
    f = tiny_data / "office_01.json"
    doc = json.loads(f.read_text())
    del doc["objects"][2]["label"]
    f.write_text(json.dumps(doc))
    r = run("evaluate", "places", "--data", str(tiny_data), "--quiet")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "office_01.json" in r.stderr and "objects[2]" in r.stderr


def test_model_file_of_another_format_or_vocabulary(tiny_data, tmp_path):
    model = tmp_path / "m.json"
    assert run("train", "places", "--data", str(tiny_data), "--out", str(model)).returncode == 0
    doc = json.loads(model.read_text())
    model.write_text(json.dumps(dict(doc, format="semantic_map.models/9")))
    r = run("evaluate", "places", "--data", str(tiny_data), "--models", str(model))
    assert r.returncode == 2 and "field 'format'" in r.stderr and "Traceback" not in r.stderr
    model.write_text(json.dumps(dict(doc, vocabulary_digest="deadbeef")))
    r = run("evaluate", "places", "--data", str(tiny_data), "--models", str(model))
    assert r.returncode == 2 and "another vocabulary" in r.stderr


def test_usage_errors_exit_2():
    r = run("evaluate")
    assert r.returncode == 2 and "error:" in r.stderr
    r = run("train", "places")
    assert r.returncode == 2 and "--out" in r.stderr
