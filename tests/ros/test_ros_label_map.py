"""Label maps: shipped COCO-80 (category ids and 0..79 indices), the vocabulary map, user files."""

from __future__ import annotations

import json

import pytest

from semantic_map.errors import DataFormatError
from semantic_map.ros.label_map import LabelMap, load_label_map, normalise_key
from semantic_map.vocabulary import load_places_vocabulary


def test_coco80_by_name_and_category_id():
    m = load_label_map("coco80")
    assert m.resolve("bottle") == m.resolve(44) == m.resolve("44") == "bottle"
    assert m.resolve("wine glass") == m.resolve(46) == "drinking_glass"
    assert m.resolve("Dining Table") == m.resolve(67) == "dining_table"
    assert m.resolve("tv") == m.resolve(72) == "monitor"
    assert m.resolve("refrigerator") == m.resolve(82) == "fridge"
    assert m.resolve("person") is None and m.resolve(1) is None  # left out: unmapped
    assert m.resolve(45) is None  # no COCO category 45


def test_coco80_index_variant_uses_contiguous_ids():
    m = load_label_map("coco80-index")
    assert m.resolve(39) == "bottle"  # index 39 = category 44
    assert m.resolve(44) == "cutlery"  # index 44 = spoon
    assert m.resolve("bottle") == "bottle"


def test_every_coco_target_is_a_vocabulary_type():
    voc = load_places_vocabulary()
    for target in load_label_map("coco80").entries.values():
        assert target in voc.object_types


def test_vocabulary_map_covers_every_type_and_the_door():
    voc = load_places_vocabulary()
    m = load_label_map("vocabulary")
    assert [m.resolve(i) for i in range(len(voc.object_types))] == list(voc.object_types)
    assert m.resolve(100) == "door"


def test_passthrough_of_vocabulary_names_can_be_turned_off(tmp_path):
    m = load_label_map("coco80")
    assert m.resolve("stove") == "stove" and m.resolve("door") == "door"
    p = tmp_path / "m.json"
    p.write_text(json.dumps({"format": "semantic_map.label_map/1", "passthrough": False, "map": {"7": "desk"}}))
    m2 = load_label_map(p)
    assert m2.resolve(7) == "desk" and m2.resolve("stove") is None


def test_yaml_flat_map_with_null(tmp_path):
    p = tmp_path / "labels.yaml"
    p.write_text("0: monitor\n'coffee mug': mug\nperson: null\n")
    m = load_label_map(p)
    assert m.resolve("0") == "monitor" and m.resolve("coffee-mug") == "mug"
    assert "person" in m.entries and m.resolve("person") is None


def test_classes_form_with_custom_id_field(tmp_path):
    p = tmp_path / "c.json"
    doc = {"format": "semantic_map.label_map/1", "id_field": "k",
           "classes": [{"name": "Stove Top", "k": 3, "type": "stove"}]}  # fmt: skip
    p.write_text(json.dumps(doc))
    m = load_label_map(p)
    assert m.resolve(3) == m.resolve("stove_top") == "stove"


def test_bad_target_names_the_file_key_and_nearest(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps({"5": "monitr"}))
    with pytest.raises(DataFormatError, match=r"bad\.json.*'5'.*'monitr'.*monitor"):
        load_label_map(p)


def test_bad_files(tmp_path):
    with pytest.raises(DataFormatError, match=r"no such label map file.*coco80"):
        load_label_map(tmp_path / "missing.yaml")
    p = tmp_path / "x.json"
    p.write_text("{not json")
    with pytest.raises(DataFormatError, match=r"(?i)not valid json"):
        load_label_map(p)
    p.write_text(json.dumps({"format": "other/1", "map": {}}))
    with pytest.raises(DataFormatError, match="format"):
        load_label_map(p)
    p.write_text("{}")
    with pytest.raises(DataFormatError, match="maps no class"):
        load_label_map(p)


def test_normalise_key():
    assert normalise_key(7) == normalise_key("007") == normalise_key(7.0) == "7"
    assert normalise_key(" Wine-Glass ") == "wine_glass"
    assert isinstance(load_label_map(LabelMap({"a": "desk"})), LabelMap)


# ---------------------------------------------------------------- malformed label-map files are refused with the field
def test_passthrough_must_be_a_boolean(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_text('format: semantic_map.label_map/1\npassthrough: "false"\nmap: {7: desk}\n')
    with pytest.raises(DataFormatError, match=r"field 'passthrough': expected true or false, got 'false'"):
        load_label_map(p)
    p.write_text("format: semantic_map.label_map/1\npassthrough: false\nmap: {7: desk}\n")
    assert load_label_map(p).passthrough is False


@pytest.mark.parametrize(
    ("name", "text", "needle"),
    [
        ("m.yaml", "7: desk\n8: chair\n7: monitor\n",
         r"field '7': appears twice in one mapping \(line 3, first at line 1\)"),
        ("m.yaml", "format: semantic_map.label_map/1\nmap:\n  cup: mug\n  cup: drinking_glass\n",
         r"field 'cup': appears twice in one mapping \(line 4, first at line 3\)"),
        ("m.json", '{"7": "desk", "7": "chair"}', r"field '7': appears twice"),
    ],
)  # fmt: skip
def test_duplicate_keys_are_refused(tmp_path, name, text, needle):
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(DataFormatError, match=needle):
        load_label_map(p)


def test_a_label_map_that_is_not_utf8_is_a_format_error(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_bytes(b"7: d\xe9sk\n")
    with pytest.raises(DataFormatError, match=r"not UTF-8 text"):
        load_label_map(p)


def test_a_fifo_is_no_label_map(tmp_path):
    import os

    p = tmp_path / "m.yaml"
    os.mkfifo(p)
    with pytest.raises(DataFormatError, match=r"not a regular file"):
        load_label_map(p)  # must not block


def test_an_oversized_label_map_is_refused(tmp_path, monkeypatch):
    import semantic_map.ros.label_map as lm

    monkeypatch.setattr(lm, "MAX_LABEL_MAP_BYTES", 10)
    p = tmp_path / "m.yaml"
    p.write_text("7: desk\n8: chair\n")
    with pytest.raises(DataFormatError, match=r"is 17 bytes, more than the 10 a label map may have"):
        load_label_map(p)


def test_a_yaml_syntax_error_is_one_line(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_text("7: desk\n  8: [chair\n")
    with pytest.raises(DataFormatError, match=r"m.yaml:2:\d+: field '<document>': not valid YAML: ") as e:
        load_label_map(p)
    assert "\n" not in str(e.value)
