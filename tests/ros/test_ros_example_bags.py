"""Acceptance on datasets/bags: the office + kitchen walk in every form replays to the identical map, each
room gets its type, and the fused object count is within 10 % of the scene's objects."""

from __future__ import annotations

import json
import math
from collections import Counter
from functools import cache
from pathlib import Path

import pytest

from semantic_map.ros import ReplayStats, map_document, replay
from semantic_map.ros.reader import BagReader

BAGS = Path(__file__).resolve().parents[2] / "datasets" / "bags"
PLACES = Path(__file__).resolve().parents[2] / "datasets" / "places"
FORMS = ("office_kitchen.bag", "office_kitchen.mcap", "office_kitchen_sqlite3")

pytestmark = pytest.mark.skipif(not (BAGS / "office_kitchen_truth.json").is_file(), reason="no example bags")


@cache
def models():
    """The shipped models when they exist, else models trained on datasets/places (the same recipe)."""
    from semantic_map.concepts.bundle import shipped_models_path

    if shipped_models_path().is_file():
        return None
    if not PLACES.is_dir():
        pytest.skip("neither shipped models nor datasets/places")
    from semantic_map.concepts import train_model_set
    from semantic_map.places_dataset import load_places

    return train_model_set(load_places(PLACES)).bundle("constrained")


@cache
def replayed(path: Path) -> tuple[str, ReplayStats]:
    st = ReplayStats()
    smap = replay(path, models=models(), stats=st, label_map="vocabulary")
    return json.dumps(map_document(smap), sort_keys=True), st


def test_every_form_replays_to_the_identical_map():
    texts = {name: replayed(BAGS / name)[0] for name in FORMS}
    assert len(set(texts.values())) == 1
    with BagReader(BAGS / "office_kitchen_sqlite3") as bag:
        assert bag.message_count == replayed(BAGS / "office_kitchen.mcap")[1].messages_read


def test_rooms_are_typed_and_objects_counted():
    truth = json.loads((BAGS / "office_kitchen_truth.json").read_text())
    doc = json.loads(replayed(BAGS / "office_kitchen.mcap")[0])
    assert [p["type"] for p in doc["places"]] == [r["type"] for r in truth["rooms"]] == ["office", "kitchen"]
    n_truth = len(truth["objects"])
    assert abs(len(doc["objects"]) - n_truth) <= 0.1 * n_truth
    # every fused object is of a label the scene has, in no larger number than the scene has it
    have, want = Counter(o["label"] for o in doc["objects"]), Counter(o["label"] for o in truth["objects"])
    assert not have - want
    # each place holds the objects of its room (a fused object's room: its nearest scene object's)
    by_group = {g["id"]: g for g in doc["groups"]}
    objs = {o["id"]: o for o in doc["objects"]}

    def room(o):
        same = [t for t in truth["objects"] if t["label"] == o["label"]]
        return min(same, key=lambda t: math.dist(t["position"], o["position"]))["room"]

    for place_index, place in enumerate(doc["places"]):
        members = [objs[i] for gid in place["groups"] for i in by_group[gid]["objects"]]
        assert members and all(room(o) == place_index for o in members)


@pytest.mark.parametrize("name", FORMS)
def test_every_form_replays_right_with_the_default_label_map(name):
    st = ReplayStats()
    smap = replay(BAGS / name, models=models(), stats=st)  # no label_map: the bag's VisionInfo names it
    assert st.label_map == "vocabulary"
    assert [p.type for p in smap.places] == ["office", "kitchen"]
    assert json.dumps(map_document(smap), sort_keys=True) == replayed(BAGS / name)[0]


def test_the_committed_scene_is_what_the_tool_builds_today():
    """The bags' scene (rooms, objects) is the one ``tools/make_example_bags.py`` picks from the current layout
    model: a layout change that would make the command write other bags fails here, not silently."""
    import importlib.util

    tool_py = BAGS.parents[1] / "tools" / "make_example_bags.py"
    spec = importlib.util.spec_from_file_location("make_example_bags", tool_py)
    assert spec is not None and spec.loader is not None
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    truth = json.loads((BAGS / "office_kitchen_truth.json").read_text())
    scene, info = tool.build_scene(truth["walk"]["seed"], 1.0)  # the command of datasets/bags/README.md: defaults
    assert info["office_id"] == truth["layout"]["office_id"] and info["kitchen_id"] == truth["layout"]["kitchen_id"]
    built = [(o.label, [round(float(v), 6) for v in o.position]) for o in scene.objects]
    committed = [(o["label"], [round(float(v), 6) for v in o["position"]]) for o in truth["objects"]]
    assert built == committed
