import json
import subprocess
import sys
from pathlib import Path

import pytest

from semantic_map.layout.home import generate_homes
from semantic_map.places_dataset import save_place
from semantic_map.vocabulary import load_home_vocabulary

ROOT = Path(__file__).resolve().parents[2]


def run(*args):
    return subprocess.run([sys.executable, "-m", "semantic_map", *args], capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def homes(tmp_path_factory):
    d = tmp_path_factory.mktemp("homes")
    vocab = load_home_vocabulary()
    for p in generate_homes(seed=5, counts={t: 4 for t in vocab.place_types}, test_fraction=0.25):
        save_place(p, d / f"{p.place_id}.json", vocab)
    return d


def test_train_without_bedrooms_then_bedrooms_are_unknown(homes, tmp_path):
    model = tmp_path / "m.json"
    r = run("train", "places", "--data", str(homes), "--out", str(model),
            "--place-types", "office", "kitchen", "living_room", "bathroom", "dining_room", "corridor")
    assert r.returncode == 0, r.stderr
    doc = json.loads(model.read_text())
    assert doc["variants"]["constrained"]["places"]["classes"] == [
        "office", "kitchen", "living_room", "bathroom", "dining_room", "corridor"]
    assert doc["provenance"]["parameters"]["place_types"][0] == "office"
    assert "bedroom" in " ".join(doc["provenance"]["data"]["places"])  # bedrooms still train the concepts
    rule = doc["variants"]["distinctiveness"]["place_rule"]  # home data: the unknown test's stray floor
    assert (rule["stray_share"], rule["unknown_stray_share"]) == (0.0, 0.2)
    # and telling evidence: a counter-run needs a counter or a cabinet, not knives alone
    assert doc["provenance"]["parameters"]["place_telling_evidence"] is True
    assert "countertop" in rule["telling_types"]["counter-run"] and "knife" not in rule["telling_types"]["counter-run"]
    out = tmp_path / "e.json"
    r = run("evaluate", "places", "--data", str(homes), "--models", str(model), "--json", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert "PLACES  true type x typed type" in r.stdout and "unknown" in r.stdout
    places = json.loads(out.read_text())["places"]
    conf = places["confusion"]
    assert set(conf["bedroom"]) == {"office", "kitchen", "living_room", "bathroom", "dining_room", "corridor",
                                    "unknown"}
    assert sum(conf["bedroom"].values()) == 4
    assert conf["bedroom"]["unknown"] >= 3
    assert places["accuracy"]["bedroom"] == 0.0
    assert "constrained" in places and "distinctiveness" in places  # Table IV stays


def test_evaluate_the_shipped_home_model_by_name(homes):
    r = run("evaluate", "places", "--data", str(homes), "--models", "home", "--split", "test", "--quiet")
    assert r.returncode == 0, r.stderr
    assert "7 places (split test)" in r.stdout and "model home (home.json)" in r.stdout
    assert "TABLE I " in r.stdout  # the files carry groups


def test_an_unknown_place_type_is_one_error_line(homes, tmp_path):
    r = run("train", "places", "--data", str(homes), "--out", str(tmp_path / "m.json"), "--place-types", "bedrom")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines()[-1].startswith("error: unknown place type 'bedrom'; nearest names: bedroom")


def test_an_unknown_model_name_is_one_error_line(homes):
    r = run("evaluate", "places", "--data", str(homes), "--models", "hom")
    assert r.returncode == 2 and "error: model file 'hom' does not exist" in r.stderr


def test_place_types_help_says_what_becomes_of_the_other_rooms():
    r = run("train", "places", "--help")
    assert "their groups still train the concept layer" in " ".join(r.stdout.split())


def test_shipped_home_model_is_the_place_models_copy():
    assert (ROOT / "place_models" / "home.json").read_text() == (
        ROOT / "semantic_map" / "data" / "models" / "home.json").read_text()
