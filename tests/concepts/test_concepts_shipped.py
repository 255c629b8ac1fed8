from pathlib import Path

import pytest

from semantic_map.concepts import TrainParams, load_model_set, shipped_models_path, train_model_set
from semantic_map.places_dataset import load_places

ROOT = Path(__file__).resolve().parents[2]


def test_packaged_copy_equals_place_models():
    assert shipped_models_path().read_text() == (ROOT / "place_models" / "office_kitchen.json").read_text()


def test_retraining_reproduces_the_shipped_file():
    places = load_places(ROOT / "datasets" / "places")
    command = "semantic-map train places --data datasets/places --out place_models/office_kitchen.json"
    again = train_model_set(places, TrainParams(), command=command)
    assert again.to_json() == shipped_models_path().read_text()


def test_shipped_models_load_with_both_variants():
    ms = load_model_set()
    assert set(ms.variants) == {"constrained", "distinctiveness"}
    b = ms.bundle()
    assert b.variant == "constrained"
    x = b.concepts.counts(["desk", "office_chair", "monitor", "keyboard", "mouse"])
    assert b.concepts.decide(x).label == "work-space"
    k = b.concepts.counts(["stove", "sink", "kettle"])
    assert b.concepts.decide(k).label == "cooking-space"


@pytest.mark.parametrize("variant", ["constrained", "distinctiveness"])
def test_kitchen_and_office_types(variant):
    b = load_model_set().bundle(variant)
    office = b.places.counts(["work-space", "work-space", "storage-space"])
    kitchen = b.places.counts(["cooking-space", "dining-space", "garbage-space"])
    assert b.places.decide(office).label == "office"
    assert b.places.decide(kitchen).label == "kitchen"
