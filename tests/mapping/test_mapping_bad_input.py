"""Bad input to the mapping API ends in one InputError / DataFormatError naming the value, never an
OverflowError, ValueError or AttributeError from deep inside."""

import json

import pytest
from mapping_models import bundle

from semantic_map.errors import DataFormatError, InputError
from semantic_map.mapping import SemanticMap
from semantic_map.records import Detection

MODELS = bundle()


def test_two_adds_at_1_7e308_are_refused_at_the_boundary():
    smap = SemanticMap(MODELS)
    with pytest.raises(InputError, match=r"beyond ±1e\+06 m"):
        smap.add(Detection("desk", (1.7e308, 0.0, 0.0)))
    with pytest.raises(InputError, match=r"beyond ±1e\+06 m"):
        Detection("desk", (0.0, -1e308, 0.0))
    assert len(smap) == 0


def test_a_huge_integer_position_is_an_input_error():
    with pytest.raises(InputError, match="position must be a coordinate in metres of float range, got an integer"):
        Detection("desk", (10**400, 0, 0))


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"stamp": "x"}, "stamp must be a time in seconds, got 'x'"),
    ({"stamp": float("inf")}, "stamp must be finite"),
    ({"score": "high"}, "score must be a number in [0, 1], got 'high'"),
    ({"score": float("nan")}, "score must be finite"),
    ({"covariance_m2": ("a",) * 9}, "covariance_m2 must be 9 finite numbers"),
])
def test_bad_scores_stamps_and_covariances_are_input_errors(kwargs, message):
    with pytest.raises(InputError) as err:
        Detection("desk", (0.0, 0.0, 0.0), **kwargs)
    assert message in str(err.value)


def test_add_and_add_many_refuse_what_is_not_a_detection():
    smap = SemanticMap(MODELS)
    with pytest.raises(InputError, match=r"add_many\(\) takes Detection records; item 1 is a tuple"):
        smap.add_many([Detection("desk", (0.0, 0.0, 0.0)), ("desk", (0.0, 0.0, 0.0))])
    with pytest.raises(InputError, match=r"add\(\) takes a Detection, got dict"):
        smap.add({"label": "desk"})  # type: ignore[arg-type]
    assert len(smap) == 1  # the good detection before the bad one was added


def test_a_pose_beyond_the_bound_is_refused():
    smap = SemanticMap(MODELS)
    with pytest.raises(InputError, match="beyond"):
        smap.add_pose(0.0, (1e300, 0.0, 0.0))


def _doc():
    smap = SemanticMap(MODELS)
    smap.add(Detection("desk", (0.0, 0.0, 0.7), 0.9, 1.0))
    smap.add(Detection("desk", (0.05, 0.0, 0.7), 0.8, 2.0))
    return json.loads(smap.to_json())


@pytest.mark.parametrize(("key", "value", "field", "problem"), [
    ("max_score", 5.0, "objects[0].max_score", "must lie in [0, 1], got 5.0"),
    ("last_stamp", 0.5, "objects[0].last_stamp", "before first_stamp 1.0"),
    ("position", [1.7e308, 0.0, 0.0], "objects[0].position[0]", "beyond"),
])
def test_from_json_checks_ranges(key, value, field, problem):
    doc = _doc()
    doc["objects"][0][key] = value
    with pytest.raises(DataFormatError) as err:
        SemanticMap.from_json(json.dumps(doc), MODELS, source="m.json")
    assert err.value.field == field and problem in str(err.value)


def test_from_json_of_json_nested_100000_deep():
    with pytest.raises(DataFormatError, match="nests 100000 levels deep"):
        SemanticMap.from_json("[" * 100_000 + "]" * 100_000, MODELS, source="m.json")


def test_save_to_a_folder_names_the_folder_not_a_temporary_file(tmp_path):
    smap = SemanticMap(MODELS)
    with pytest.raises(IsADirectoryError) as err:
        smap.save(tmp_path)
    assert err.value.filename == str(tmp_path) and ".tmp" not in str(err.value)
    assert list(tmp_path.iterdir()) == []
