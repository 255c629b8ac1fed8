"""Places without true groups: Tables I–III are not scored on them (nothing to score against), Table IV is."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from semantic_map.concepts import load_model_set
from semantic_map.evaluation import evaluate_places, format_tables, has_truth_groups
from semantic_map.evaluation.tables import NO_TRUTH_LINE
from semantic_map.places_dataset import load_places, save_place
from semantic_map.records import LabelledPlace

ROOT = Path(__file__).resolve().parents[2]
NAMES = ("office_01", "office_02", "office_07", "kitchen_01", "kitchen_02", "kitchen_04")


def _no_groups(place: LabelledPlace) -> LabelledPlace:
    return replace(place, objects=tuple(replace(o, group=None, concept=None) for o in place.objects))


@pytest.fixture(scope="module")
def places() -> list[LabelledPlace]:
    return [p for p in load_places(ROOT / "datasets" / "places") if p.place_id in NAMES]


@pytest.fixture(scope="module")
def models():
    return load_model_set()


def test_without_truth_groups_only_table_iv_is_scored(places, models):
    truth = evaluate_places(places, models)
    bare = [_no_groups(p) for p in places]
    assert not any(has_truth_groups(p) for p in bare) and all(has_truth_groups(p) for p in places)
    report = evaluate_places(bare, models)
    assert not report.groups_scored and report.no_truth_groups == tuple(p.place_id for p in bare)
    assert report.places == truth.places  # Table IV does not need the true groups
    doc = report.to_dict()
    table4 = {k: v for k, v in doc["places"].items() if k not in ("confusion", "accuracy")}
    assert doc["clustering"] is None and doc["conceptualization"] is None and table4 == truth.places
    text = format_tables(report)
    assert text.startswith(NO_TRUTH_LINE + "\n")
    assert "TABLE IV" in text and "TABLE I " not in text and "TABLE II " not in text and "Incorrect" not in text


def test_mixed_data_scores_tables_i_to_iii_on_the_places_with_truth(places, models):
    mixed = [_no_groups(p) if p.place_id in ("office_02", "kitchen_04") else p for p in places]
    report = evaluate_places(mixed, models)
    with_truth = evaluate_places([p for p in places if p.place_id not in ("office_02", "kitchen_04")], models)
    assert report.groups_scored and report.no_truth_groups == ("kitchen_04", "office_02")
    assert report.clustering == with_truth.clustering
    assert report.conceptualization == with_truth.conceptualization
    assert report.places == evaluate_places(places, models).places
    assert report.clustering["total"] == sum(len(r.place.objects) for r in with_truth.results)
    text = format_tables(report)
    assert text.startswith("2 of 6 places have no truth groups (kitchen_04, office_02): Tables I–III count")
    assert "TABLE I " in text and "TABLE IV" in text


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "semantic_map", *args], capture_output=True, text=True, timeout=300)


def test_evaluate_places_command_without_truth_groups(places, tmp_path):
    data = tmp_path / "bare"
    data.mkdir()
    for p in places:
        save_place(_no_groups(p), data / f"{p.place_id}.json")
    out = tmp_path / "t.json"
    r = _run("evaluate", "places", "--data", str(data), "--models", str(ROOT / "place_models" / "office_kitchen.json"),
             "--json", str(out), "--quiet")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert NO_TRUTH_LINE in r.stdout.splitlines()
    assert "TABLE IV" in r.stdout and "TABLE I " not in r.stdout and "Singleton" not in r.stdout
    doc = json.loads(out.read_text())
    assert doc["clustering"] is None and doc["conceptualization"] is None
    assert doc["places"]["constrained"]["office"][1] == 3 and doc["no_truth_groups"] == sorted(NAMES)
    for command in (["evaluate", "places", "--quiet"], ["train", "places", "--out", str(tmp_path / "m.json")]):
        r = _run(*command, "--data", str(data))
        assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
        assert r.stderr.startswith(f"error: --data {str(data)!r} has no truth groups"), r.stderr
        assert "--models" in r.stderr
    assert not (tmp_path / "m.json").exists()
