import json
from importlib import resources

import pytest

from semantic_map.errors import DataFormatError, InputError
from semantic_map.ros.label_map import _SENSE_RE, SHIPPED_LABEL_MAP_FILES, load_label_map, normalise_key
from semantic_map.vocabulary import load_vocabulary


def _doc(fname):
    return json.loads(resources.files("semantic_map").joinpath("data", "label_maps", fname).read_text())


@pytest.mark.parametrize("key", sorted(SHIPPED_LABEL_MAP_FILES))
def test_every_mapped_name_is_a_type_of_the_maps_vocabulary(key):
    vocabulary, name = key
    lm = load_label_map(name, vocabulary=vocabulary)
    assert lm.vocabulary == vocabulary
    types = set(load_vocabulary(vocabulary).object_types)
    bad = {k: v for k, v in lm.entries.items() if v is not None and v != "door" and v not in types}
    assert bad == {}


def test_every_lvis_synonym_maps_as_its_category():
    lm = load_label_map("lvis")
    for c in _doc("lvis.json")["classes"]:
        for name in (c["name"], *c["synonyms"]):
            assert lm.resolve(name) == c["type"], name
        assert lm.resolve(c["id"]) == c["type"]


def test_lvis_names_are_unique_across_categories():
    seen = {}
    for c in _doc("lvis.json")["classes"]:
        for name in (c["name"], *c["synonyms"]):
            key = normalise_key(name)
            assert seen.setdefault(key, c["type"]) == c["type"], f"{name} maps to two types"


def test_lvis_bare_words_only_where_unambiguous():
    lm = load_label_map("lvis")
    assert lm.resolve("mouse_(computer_equipment)") == "mouse"
    assert lm.resolve("Mouse (computer equipment)") == "mouse"
    assert lm.resolve("speaker") == "speaker"
    # every bare-word key comes from one mapped sense, and equals that sense's type
    doc = _doc("lvis.json")
    senses = {}
    for c in doc["classes"]:
        for name in (c["name"], *c["synonyms"]):
            bare = _SENSE_RE.sub("", normalise_key(name))
            senses.setdefault(bare, set()).add(c["type"])
    for key, target in lm.entries.items():
        if key in senses:
            assert target in senses[key]


def test_lvis_leaves_out_near_kinds_and_parts():
    lm = load_label_map("lvis")
    for name in ("blackboard", "duffel_bag", "headboard", "soap", "person", "dog", "car_(automobile)"):
        assert lm.resolve(name) is None, name
    assert lm.resolve("couch") == "sofa" and lm.resolve("washbasin") == "sink"
    assert lm.resolve("television_set") == "tv" and lm.resolve("cupboard") == "cabinet"


def test_coco80_for_home_and_for_places_differ_where_the_vocabularies_do():
    home, places = load_label_map("coco80", vocabulary="home"), load_label_map("coco80")
    assert home.resolve("tv") == "tv" and places.resolve("tv") == "monitor"
    assert home.resolve("couch") == "sofa" and places.resolve("couch") is None
    assert home.resolve(63) == "sofa"  # official COCO id of couch
    assert load_label_map("coco80-index", vocabulary="home").resolve(57) == "sofa"  # contiguous index
    assert home.resolve("person") is None


def test_a_map_for_another_vocabulary_is_an_error():
    with pytest.raises(InputError, match="maps to the home vocabulary, but the models use the places one"):
        load_label_map("lvis", vocabulary="places")


def test_a_user_map_may_target_the_home_vocabulary(tmp_path):
    f = tmp_path / "m.json"
    f.write_text(json.dumps({"format": "semantic_map.label_map/1", "vocabulary": "home", "map": {"Couch": "sofa"}}))
    lm = load_label_map(f)
    assert lm.vocabulary == "home" and lm.resolve("couch") == "sofa"
    f.write_text(json.dumps({"format": "semantic_map.label_map/1", "map": {"Couch": "sofa"}}))
    with pytest.raises(DataFormatError, match="'sofa' is neither an object type of the places vocabulary"):
        load_label_map(f)
