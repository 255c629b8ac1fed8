"""Object and group ids as the place files give them: strings, integers or both evaluate to the same tables
as the same places with integer ids, relabelled in the same order (the order ties are broken in)."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from semantic_map.concepts import load_model_set, train_model_set
from semantic_map.evaluation import ClusterCase, cluster_cases, evaluate_places
from semantic_map.places_dataset import load_places, save_place
from semantic_map.records import LabelledObject, LabelledPlace, ObjectId, id_order_key

ROOT = Path(__file__).resolve().parents[2]
PLACES = ROOT / "datasets" / "places"


def _relabel(places: list[LabelledPlace], obj: object, grp: object) -> list[LabelledPlace]:
    """Every object id i -> obj(i), every group id g -> grp(g)."""
    return [
        replace(p, objects=tuple(replace(o, id=obj(o.id), group=None if o.group is None else grp(o.group))  # type: ignore[operator]
                                 for o in p.objects))
        for p in places
    ]


def _strings(places: list[LabelledPlace]) -> list[LabelledPlace]:
    # zero-padded, so the strings sort as the integers did
    return _relabel(places, lambda i: f"obj_{i:03d}", lambda g: f"g{g:02d}")


def _mixed(places: list[LabelledPlace]) -> list[LabelledPlace]:
    # small ids stay integers, the others become strings: integers order before strings
    return _relabel(places, lambda i: i if i < 20 else f"o{i:03d}", lambda g: g if g < 3 else f"group_{g:02d}")


@pytest.fixture(scope="module")
def places() -> list[LabelledPlace]:
    return load_places(PLACES)


@pytest.fixture(scope="module")
def int_report(places):
    return evaluate_places(places, load_model_set())


@pytest.mark.parametrize("relabel", [_strings, _mixed])
def test_relabelled_ids_give_the_same_tables(places, int_report, relabel, tmp_path):
    relabelled = relabel(places)
    kinds = {type(o.id) for p in relabelled for o in p.objects} | {type(o.group) for p in relabelled
                                                                     for o in p.objects if o.group is not None}
    assert str in kinds and (relabel is _strings) == (int not in kinds)
    for p in relabelled:  # through the files: what the files say is what is evaluated
        save_place(p, tmp_path / f"{p.place_id}.json")
    loaded = load_places(tmp_path)
    assert loaded == relabelled
    report = evaluate_places(loaded, load_model_set())
    assert report.to_dict() == int_report.to_dict()
    for ours, theirs in zip(report.results, int_report.results, strict=True):  # the ids are the file's own
        assert list(ours.assignment) == [o.id for o in ours.place.objects]
        assert list(ours.assignment.values()) == list(theirs.assignment.values())


def test_models_trained_on_string_ids_equal_those_trained_on_integers(places):
    ints = json.loads(train_model_set(places).to_json())
    mixed = json.loads(train_model_set(_mixed(places)).to_json())
    for doc in (ints, mixed):
        doc["provenance"]["data"].pop("digest")  # the digest covers the ids themselves
    assert mixed == ints


def test_ties_are_broken_in_id_order():
    assert sorted([12, "chair_9", 0, "chair_10", 7, "g2"], key=id_order_key) == [0, 7, 12, "chair_10", "chair_9",
                                                                                   "g2"]
    # predicted group 8 holds one object of true group "b", one of true group 5, one of "a": a three-way tie
    # goes to 5 (integers before strings); 5's majority predicted group is 8, so they match
    objs: list[LabelledObject] = []
    for oid, gid in (("x", "b"), (3, 5), ("y", "a"), ("z", 5), (4, "a"), (1, "b")):
        objs.append(LabelledObject(oid, "mug", (0.0, 0.0, 0.0), gid, "c"))
    place = LabelledPlace("p", "kitchen", "train", tuple(objs))
    predicted: dict[ObjectId, int] = {"x": 8, 3: 8, "y": 8, "z": 9, 4: 10, 1: 11}
    cases = cluster_cases(place, predicted)
    assert cases[3] is ClusterCase.CORRECT
    assert cases["x"] is ClusterCase.FUSED_OR_BROKEN and cases["y"] is ClusterCase.FUSED_OR_BROKEN
    # with "a" and "b" alone in the tie, "a" wins (code-point order)
    objs2 = [o for o in objs if o.group != 5]
    place2 = LabelledPlace("p", "kitchen", "train", tuple(objs2))
    cases2 = cluster_cases(place2, {"x": 8, "y": 8, 4: 10, 1: 11})
    assert cases2["y"] is ClusterCase.CORRECT and cases2["x"] is ClusterCase.FUSED_OR_BROKEN


def test_evaluate_places_command_on_string_ids(places, tmp_path):
    small = [p for p in places if p.place_id in ("office_01", "kitchen_01")]
    for name, version in (("ints", small), ("strings", _strings(small))):
        (tmp_path / name).mkdir()
        for p in version:
            save_place(p, tmp_path / name / f"{p.place_id}.json")
    outs = {}
    for name in ("ints", "strings"):
        figures = ["--figures", str(tmp_path / "figs")] if name == "strings" else []
        r = subprocess.run([sys.executable, "-m", "semantic_map", "evaluate", "places", "--data", str(tmp_path / name),
                            "--models", str(ROOT / "place_models" / "office_kitchen.json"),
                            "--json", str(tmp_path / f"{name}.json"), *figures, "--quiet"],
                           capture_output=True, text=True, timeout=300)  # fmt: skip
        assert r.returncode == 0, r.stderr
        tables = r.stdout[: r.stdout.index("wrote")]
        outs[name] = (tables.replace(str(tmp_path / name), "DATA"), json.loads((tmp_path / f"{name}.json").read_text()))
    assert outs["strings"] == outs["ints"]
    assert sorted(p.name for p in (tmp_path / "figs").iterdir()) == ["kitchen_01.png", "office_01.png"]
    doc = json.loads((tmp_path / "strings" / "office_01.json").read_text())
    assert doc["objects"][0]["id"] == "obj_000" and doc["objects"][0]["group"] == "g00"
