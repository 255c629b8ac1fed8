"""Place files: round trip, every malformed case with its message, and the committed dataset itself."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

from semantic_map.errors import DataFormatError
from semantic_map.layout.dataset import DEFAULT_SEED, generate_dataset
from semantic_map.places_dataset import (
    PLACE_FORMAT,
    load_place,
    load_places,
    place_from_json,
    place_to_json,
    save_place,
)
from semantic_map.records import LabelledObject, LabelledPlace
from semantic_map.vocabulary import load_places_vocabulary

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / "datasets" / "places"
VOCAB = load_places_vocabulary()


def _doc() -> dict[str, Any]:
    return {
        "format": PLACE_FORMAT, "place_id": "office_x", "place_type": "office", "split": "train",
        "polygon": [[0.0, 0.0], [3.0, 0.0], [3.0, 4.0], [0.0, 4.0]],
        "objects": [
            {"id": 0, "label": "desk", "position": [1.0, 0.5, 0.375], "group": 0, "concept": "work-space"},
            {"id": 1, "label": "monitor", "position": [1.0, 0.4, 0.98], "group": 0, "concept": "work-space"},
            {"id": 2, "label": "cupboard", "position": [2.5, 3.7, 1.0], "group": 1, "concept": "storage-space"},
            {"id": 3, "label": "pot_plant", "position": [0.2, 3.8, 0.4], "group": None, "concept": None},
        ],
    }


def _write(tmp_path: Path, doc: Any, name: str = "office_x.json") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(doc) if not isinstance(doc, str) else doc, encoding="utf-8")
    return path


def test_round_trip(tmp_path: Path) -> None:
    path = _write(tmp_path, _doc())
    place = load_place(path)
    assert place.place_id == "office_x" and place.split == "train"
    assert place.objects[3] == LabelledObject(3, "pot_plant", (0.2, 3.8, 0.4), None, None)
    assert place.polygon_xy == ((0.0, 0.0), (3.0, 0.0), (3.0, 4.0), (0.0, 4.0))
    out = tmp_path / "copy" / "office_x.json"
    save_place(place, out)
    assert load_place(out) == place
    assert place_to_json(load_place(out)) == out.read_text(encoding="utf-8")  # canonical text is stable
    assert [p.name for p in out.parent.iterdir()] == ["office_x.json"]  # no temporary file left


def test_polygon_is_optional_and_empty_places_round_trip() -> None:
    doc = _doc()
    del doc["polygon"]
    doc["objects"] = []
    place = place_from_json(json.dumps(doc))
    assert place.polygon_xy is None and place.objects == ()
    assert place_from_json(place_to_json(place)) == place


def test_string_and_integer_ids_are_kept_as_given(tmp_path: Path) -> None:
    doc = _doc()
    for obj, oid, gid in zip(doc["objects"], ["desk_1", 7, "3", "plant"], ["g2", "g2", 0, None], strict=True):
        obj["id"], obj["group"] = oid, gid
    place = load_place(_write(tmp_path, doc))
    assert [(o.id, o.group) for o in place.objects] == [("desk_1", "g2"), (7, "g2"), ("3", 0), ("plant", None)]
    assert json.loads(place_to_json(place))["objects"] == doc["objects"]  # the string "3" stays a string
    assert place_from_json(place_to_json(place)) == place
    dup = copy.deepcopy(doc)
    dup["objects"][3]["id"] = "desk_1"
    with pytest.raises(DataFormatError, match=r"objects\[3\].id.*duplicate id 'desk_1' \(first at objects\[0\]\)"):
        load_place(_write(tmp_path, dup))
    clash = copy.deepcopy(doc)
    clash["objects"][2]["group"] = "g2"
    with pytest.raises(DataFormatError, match=r"group 'g2' has concept 'storage-space' here but 'work-space'"):
        load_place(_write(tmp_path, clash))


def _set(path: list[Any], value: Any) -> dict[str, Any]:
    doc = _doc()
    target: Any = doc
    for key in path[:-1]:
        target = target[key]
    if value is _DELETE:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return doc


_DELETE = object()

BAD = [
    (["format"], "semantic_map.place/0", "format", "expected 'semantic_map.place/1', got 'semantic_map.place/0'"),
    (["format"], _DELETE, "format", "missing"),
    (["place_id"], _DELETE, "place_id", "missing"),
    (["place_type"], _DELETE, "place_type", "missing"),
    (["split"], _DELETE, "split", "missing"),
    (["objects"], _DELETE, "objects", "missing"),
    (["objects", 2, "position"], _DELETE, "objects[2].position", "missing"),
    (["objects", 1, "concept"], _DELETE, "objects[1].concept", "missing"),
    (["place_id"], 7, "place_id", "expected a non-empty string, got 7"),
    (["split"], "validation", "split", "expected 'train' or 'test', got 'validation'"),
    (["objects"], {"a": 1}, "objects", "expected a list of objects"),
    (["objects", 1], [1, 2], "objects[1]", "expected a JSON object"),
    (["objects", 1, "id"], "", "objects[1].id", "expected an integer or a non-empty string, got ''"),
    (["objects", 1, "id"], True, "objects[1].id", "expected an integer or a non-empty string, got True"),
    (["objects", 1, "id"], 1.0, "objects[1].id", "expected an integer or a non-empty string, got 1.0"),
    (["objects", 1, "id"], None, "objects[1].id", "expected an integer or a non-empty string, got None"),
    (["objects", 1, "id"], [1], "objects[1].id", "expected an integer or a non-empty string, got [1]"),
    (["objects", 3, "position"], [1.0, 2.0], "objects[3].position", "as 3 numbers"),
    (["objects", 3, "position"], [1.0, "2", 3.0], "objects[3].position", "expected numbers"),
    (["objects", 0, "label"], 5, "objects[0].label", "expected a non-empty string"),
    (["objects", 0, "label"], "dessk", "objects[0].label", "unknown object type 'dessk'; nearest names: desk"),
    (["objects", 0, "concept"], "work_space", "objects[0].concept",
     "unknown concept 'work_space'; nearest names: work-space"),
    (["objects", 0, "concept"], 3, "objects[0].concept", "expected a concept name or null, got 3"),
    (["place_type"], "ofice", "place_type", "unknown place type 'ofice'; nearest names: office"),
    (["objects", 2, "id"], 1, "objects[2].id", "duplicate id 1 (first at objects[1])"),
    (["objects", 1, "concept"], "meeting-space", "objects[1].concept",
     "group 0 has concept 'meeting-space' here but 'work-space' at objects[0]"),
    (["objects", 3, "group"], 4, "objects[3].concept", "object has a group but no concept"),
    (["objects", 3, "concept"], "work-space", "objects[3].group", "object has a concept but no group"),
    (["objects", 2, "group"], 0.0, "objects[2].group", "expected a group id (an integer or a non-empty string) or "
     "null, got 0.0"),
    (["objects", 2, "group"], "", "objects[2].group", "expected a group id (an integer or a non-empty string)"),
    (["objects", 2, "group"], False, "objects[2].group", "expected a group id (an integer or a non-empty string)"),
    (["objects", 2, "colour"], "red", "objects[2].colour", "unknown field"),
    (["origin"], [0, 0], "origin", "unknown field"),
    (["polygon"], [[0, 0], [1, 0]], "polygon", "at least 3"),
]


@pytest.mark.parametrize(("path", "value", "field", "problem"), BAD, ids=[f"{b[2]}:{b[3][:30]}" for b in BAD])
def test_malformed_files_name_the_file_and_field(tmp_path: Path, path: list[Any], value: Any, field: str,
                                                 problem: str) -> None:
    file = _write(tmp_path, _set(path, value))
    with pytest.raises(DataFormatError) as info:
        load_place(file)
    message = str(info.value)
    assert info.value.path == str(file) and info.value.field == field
    assert message.startswith(f"{file}: field {field!r}: ")
    assert problem in message
    assert "\n" not in message


@pytest.mark.parametrize(("text", "problem"), [
    ("{not json", "not valid JSON"),
    ("[1, 2]", "expected a JSON object, got list"),
    ('{"format": "semantic_map.place/1", "format": "semantic_map.place/1"}', "appears twice"),
])
def test_not_a_place_document(tmp_path: Path, text: str, problem: str) -> None:
    file = _write(tmp_path, text)
    with pytest.raises(DataFormatError, match=problem) as info:
        load_place(file)
    assert str(file) in str(info.value)


def test_unreadable_and_missing_files(tmp_path: Path) -> None:
    with pytest.raises(DataFormatError, match="no such place file"):
        load_place(tmp_path / "nope.json")
    (tmp_path / "bin.json").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(DataFormatError, match="is not UTF-8 text"):
        load_place(tmp_path / "bin.json")


def test_saving_a_bad_place_fails_and_writes_nothing(tmp_path: Path) -> None:
    bad = LabelledPlace("p", "office", "train", (LabelledObject(0, "desk", (float("nan"), 0.0, 0.0), None, None),))
    with pytest.raises(DataFormatError, match=r"objects\[0\].position.*finite"):
        save_place(bad, tmp_path / "p.json")
    unknown = LabelledPlace("p", "office", "train", (LabelledObject(0, "sofa", (0.0, 0.0, 0.0), None, None),))
    with pytest.raises(DataFormatError, match=r"objects\[0\].label.*unknown object type 'sofa'"):
        place_to_json(unknown)
    assert list(tmp_path.iterdir()) == []


def test_load_places_sorts_and_checks_names(tmp_path: Path) -> None:
    for pid in ("kitchen_b", "office_a", "kitchen_a"):
        doc = _set(["place_id"], pid)
        _write(tmp_path, doc, f"{pid}.json")
    (tmp_path / "README.md").write_text("not a place", encoding="utf-8")
    assert [p.place_id for p in load_places(tmp_path)] == ["kitchen_a", "kitchen_b", "office_a"]
    _write(tmp_path, _set(["place_id"], "office_z"), "office_y.json")
    with pytest.raises(DataFormatError, match=r"office_y\.json: field 'place_id': 'office_z' does not match"):
        load_places(tmp_path)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(DataFormatError, match="holds no place files"):
        load_places(empty)
    with pytest.raises(DataFormatError, match="not a directory"):
        load_places(tmp_path / "missing")


# --- the committed dataset --------------------------------------------------------------------------

@pytest.fixture(scope="module")
def committed() -> list[LabelledPlace]:
    if not DATA.is_dir():
        pytest.skip("datasets/places is not in this checkout")
    return load_places(DATA)


def _kitchen_cupboard(place: LabelledPlace, obj: object) -> bool:
    """A kitchen's base or wall cabinet: a cupboard of a storage-space in a kitchen."""
    return (place.place_type == "kitchen" and getattr(obj, "label", None) == "cupboard"
            and getattr(obj, "concept", None) == "storage-space")


def test_committed_dataset_matches_the_protocol(committed: list[LabelledPlace]) -> None:
    types = Counter(p.place_type for p in committed)
    assert types == {"office": 11, "kitchen": 8}
    # the paper's 991 objects, and the kitchens' base and wall cabinets on top (cupboards, storage-space)
    assert sum(1 for p in committed for o in p.objects if not _kitchen_cupboard(p, o)) == 991
    assert all(sum(_kitchen_cupboard(p, o) for o in p.objects) >= 1 for p in committed if p.place_type == "kitchen")
    assert {o.label for p in committed for o in p.objects} == set(VOCAB.object_types)
    assert {o.concept for p in committed for o in p.objects} - {None} == set(VOCAB.concepts)
    tests = Counter(p.place_type for p in committed if p.split == "test")
    assert tests == {"office": 2, "kitchen": 2}
    for p in committed:
        assert {o.concept for o in p.objects if not _kitchen_cupboard(p, o)} - {None} <= {
            c for c in VOCAB.concepts if VOCAB.concept_place[c] == p.place_type}
    train_concepts = Counter(c for p in committed if p.split == "train" for c in {o.concept for o in p.objects})
    assert all(train_concepts[c] >= 2 for c in VOCAB.concepts)  # every concept model has positive exemplars


def test_committed_dataset_is_small(committed: list[LabelledPlace]) -> None:
    assert sum(f.stat().st_size for f in DATA.iterdir()) < 400_000


def test_committed_dataset_regenerates_exactly(tmp_path: Path, committed: list[LabelledPlace]) -> None:
    out = tmp_path / "places"
    subprocess.run([sys.executable, str(REPO / "tools" / "make_places_dataset.py"), "--seed", str(DEFAULT_SEED),
                    "--out", str(out)], check=True, cwd=tmp_path, capture_output=True)
    made = sorted(p.name for p in out.iterdir())
    assert made == sorted(p.name for p in DATA.iterdir())
    for name in made:
        assert (out / name).read_bytes() == (DATA / name).read_bytes(), f"{name} differs"
    # --check compares instead of writing: a changed file is reported, exit 1
    (out / "office_03.json").write_text((DATA / "office_03.json").read_text().replace('"train"', '"test"'))
    res = subprocess.run([sys.executable, str(REPO / "tools" / "make_places_dataset.py"), "--check",
                          "--out", str(out)], cwd=tmp_path, capture_output=True, text=True)
    assert res.returncode == 1 and "differs" in res.stderr and "office_03.json" in res.stderr


def test_another_seed_gives_another_dataset(committed: list[LabelledPlace]) -> None:
    other = [r.place for r in generate_dataset(DEFAULT_SEED + 1)]
    assert sum(1 for p in other for o in p.objects if not _kitchen_cupboard(p, o)) == 991
    assert [place_to_json(p) for p in other] != [place_to_json(p) for p in committed]
    same = copy.deepcopy(committed[0])
    assert place_to_json(same) == (DATA / f"{same.place_id}.json").read_text(encoding="utf-8")
