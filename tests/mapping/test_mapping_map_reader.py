"""Reading the JSON map file (semantic_map.mapping.map_reader): the round trip and the format check."""

import json

import pytest
from mapping_models import bundle

from semantic_map.errors import DataFormatError
from semantic_map.mapping import SemanticMap
from semantic_map.mapping.map_reader import map_from_json
from semantic_map.mapping.serialization import MAP_FORMAT, READABLE_FORMATS, map_to_json
from semantic_map.records import Detection

MODELS = bundle()


def _map() -> SemanticMap:
    smap = SemanticMap(MODELS)
    for k, (label, x) in enumerate((("desk", 0.0), ("desk", 0.05), ("chair", 0.6), ("monitor", 0.1))):
        smap.add(Detection(label, (x, 0.2 * k, 0.0), stamp=float(k)))
    return smap


def test_what_is_written_reads_back_to_the_same_text() -> None:
    text = map_to_json(_map())
    back = map_from_json(text, MODELS, source="m.json")
    assert map_to_json(back) == text
    assert len(back) == len(_map())


def test_a_format_it_cannot_read_is_named_with_the_ones_it_can() -> None:
    doc = json.loads(map_to_json(_map()))
    assert doc["format"] == MAP_FORMAT
    doc["format"] = "semantic_map.map/9"
    with pytest.raises(DataFormatError) as err:
        map_from_json(json.dumps(doc), MODELS, source="m.json")
    message = str(err.value)
    assert "semantic_map.map/9" in message and "m.json" in message
    assert all(f in message for f in READABLE_FORMATS)


@pytest.mark.parametrize(
    ("edit", "field", "problem"),
    [
        (lambda doc: doc.update(objects={"a": 1}), "objects", "expected a list, got dict"),
        (lambda doc: doc["objects"][0].update(id=True), "objects[0].id", "expected an integer, got True"),
        (lambda doc: doc["objects"][0].update(label=3), "objects[0].label", "expected a string, got 3"),
    ],
)
def test_a_field_of_the_wrong_kind_is_named(edit, field, problem) -> None:  # type: ignore[no-untyped-def]
    doc = json.loads(map_to_json(_map()))
    edit(doc)
    with pytest.raises(DataFormatError) as err:
        map_from_json(json.dumps(doc), MODELS, source="m.json")
    assert field in str(err.value) and problem in str(err.value)
