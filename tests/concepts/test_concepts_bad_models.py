"""Model files with bad numbers or types are refused at load, naming the field — not loaded with
RuntimeWarnings (NaN, negative, all-zero counts) nor failing later with a TypeError."""

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest

from semantic_map.concepts import ModelSet, shipped_models_path
from semantic_map.errors import DataFormatError

REPO = Path(__file__).resolve().parents[2]
SHIPPED = json.loads(shipped_models_path().read_text(encoding="utf-8"))
LAYER = ("variants", "constrained", "concepts")


def _doc(edit):
    doc = copy.deepcopy(SHIPPED)
    node = doc
    for key in LAYER:
        node = node[key]
    edit(doc, node)
    return doc


def _refused(doc) -> DataFormatError:
    with pytest.raises(DataFormatError) as err:
        ModelSet.from_json(json.dumps(doc), "m.json")
    assert "\n" not in str(err.value)
    return err.value


def _set(table, index, value):
    def edit(doc, layer):
        target = layer[table]
        for k in index[:-1]:
            target = target[k]
        target[index[-1]] = value

    return edit


@pytest.mark.parametrize(("table", "index", "value", "problem"), [
    ("count_pos", (0, 3), -2, "must be >= 0, got -2"),
    ("count_neg", (1, 0), -0.5, "must be >= 0, got -0.5"),
    ("n_pos", (2,), -1, "must be >= 0, got -1"),
    ("count_pos", (0, 3), "4", "must be a count, got '4'"),
    ("count_pos", (0, 3), True, "must be a count, got True"),
])
def test_bad_counts_name_the_table_and_entry(table, index, value, problem):
    err = _refused(_doc(_set(table, index, value)))
    assert err.field == f"variants.constrained.concepts.{table}" and problem in str(err)


def test_a_nan_count_in_the_file_is_refused():
    text = json.dumps(SHIPPED)
    assert '"n_pos": [33, ' in text
    text = text.replace('"n_pos": [33, ', '"n_pos": [NaN, ', 1)
    with pytest.raises(DataFormatError, match="NaN is not a JSON number"):
        ModelSet.from_json(text, "m.json")


def test_a_concept_with_its_counts_zeroed_is_refused():
    def zero_row(doc, layer):
        layer["count_pos"][0] = [0] * len(layer["count_pos"][0])

    err = _refused(_doc(zero_row))
    assert err.field == "variants.constrained.concepts.count_pos"
    assert "count_pos + count_neg of class 'work-space' differ from those of class 'storage-space'" in str(err)


def test_all_zero_counts_are_refused():
    def zero_all(doc, layer):
        for table in ("count_pos", "count_neg"):
            layer[table] = [[0] * len(row) for row in layer[table]]
        layer["n_pos"] = [0] * len(layer["n_pos"])
        layer["n_neg"] = [0] * len(layer["n_neg"])

    assert "no training exemplars" in str(_refused(_doc(zero_all)))


def test_n_pos_plus_n_neg_must_be_the_same_for_every_class():
    err = _refused(_doc(_set("n_pos", (1,), 99)))
    assert err.field == "variants.constrained.concepts.n_pos" and "exemplars" in str(err)


@pytest.mark.parametrize(("name", "value", "problem"), [
    ("kappa", "0.4", "expected a number, got '0.4'"),
    ("lam", None, "expected a number, got None"),
    ("constrained", "yes", "expected true or false, got 'yes'"),
    ("prior", "0.5", "expected a number or null, got '0.5'"),
    ("occurrence_mode", 3, "expected a string, got 3"),
    ("kappa", 7.0, "kappa must lie in [0, 1)"),
])
def test_hyperparameters_are_type_checked_with_the_field_name(name, value, problem):
    err = _refused(_doc(lambda doc, layer: layer["hyperparameters"].__setitem__(name, value)))
    assert err.field.startswith("variants.constrained.concepts.hyperparameters") and problem in str(err)


def test_unknown_hyperparameter_is_named():
    err = _refused(_doc(lambda doc, layer: layer["hyperparameters"].__setitem__("kapa", 0.4)))
    assert err.field == "variants.constrained.concepts.hyperparameters.kapa" and "unknown" in str(err)


@pytest.mark.parametrize("value", [5, "x", [1]])
def test_provenance_must_be_an_object(value):
    err = _refused(_doc(lambda doc, layer: doc.__setitem__("provenance", value)))
    assert err.field == "provenance" and "expected a JSON object" in str(err)


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "semantic_map", *args], capture_output=True, text=True,
                          timeout=120, cwd=cwd)


def _one_error_line(run) -> str:
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr and run.stderr.startswith("error: ")
    assert run.stderr.count("\n") == 1, run.stderr
    return run.stderr


@pytest.fixture()
def places(tmp_path):
    d = tmp_path / "places"
    d.mkdir()
    for name in ("office_01", "kitchen_01"):
        (d / f"{name}.json").write_bytes((REPO / "datasets" / "places" / f"{name}.json").read_bytes())
    return d


def test_evaluate_with_a_provenance_of_5_is_one_error_line(tmp_path, places):
    bad = tmp_path / "m.json"
    bad.write_text(json.dumps(dict(SHIPPED, provenance=5)))
    err = _one_error_line(_cli("evaluate", "places", "--data", str(places), "--models", str(bad), "--quiet"))
    assert "field 'provenance'" in err


def test_evaluate_with_models_a_folder_says_it_is_a_folder(tmp_path, places):
    err = _one_error_line(_cli("evaluate", "places", "--data", str(places), "--models", str(tmp_path), "--quiet"))
    assert "is a folder" in err and "does not exist" not in err


def test_replay_with_a_nan_count_is_one_error_line(tmp_path):
    bad = tmp_path / "m.json"
    text = json.dumps(SHIPPED)
    assert '"n_pos": [33, ' in text
    bad.write_text(text.replace('"n_pos": [33, ', '"n_pos": [NaN, ', 1))
    bag = REPO / "datasets" / "bags" / "office_kitchen.mcap"
    err = _one_error_line(_cli("replay", str(bag), "--models", str(bad), "--out", "out.json", "--quiet",
                               cwd=tmp_path))
    assert "NaN" in err and str(bad) in err
    assert not (tmp_path / "out.json").exists()
