"""Scoring a map against the true rooms (hand-built maps as oracles), and the truth files."""

from __future__ import annotations

import json
import math
import random
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.records import LabelledObject, LabelledPlace
from semantic_map.sim.apartment import (
    MatchParams,
    generate_apartment,
    match_objects,
    read_truth,
    score_map,
    small_apartment,
    write_truth,
)
from semantic_map.sim.apartment.evaluate import fleet_totals, format_fleet

OFFICE = LabelledPlace("office_0", "office", "test", (
    LabelledObject(0, "desk", (1.0, 1.0, 0.375), 0, "work-space"),
    LabelledObject(1, "monitor", (1.0, 0.8, 1.0), 0, "work-space"),
    LabelledObject(2, "radiator", (3.0, 0.1, 0.4), None, None),
), ((0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)))  # fmt: skip
KITCHEN = LabelledPlace("kitchen_0", "kitchen", "test", (
    LabelledObject(0, "stove", (11.0, 1.0, 0.9), 0, "cooking-space"),
    LabelledObject(1, "sink", (12.0, 1.0, 0.8), 0, "cooking-space"),
    LabelledObject(2, "mug", (11.0, 3.0, 0.9), 1, "mug-group"),
), ((10.0, 0.0), (14.0, 0.0), (14.0, 4.0), (10.0, 4.0)))  # fmt: skip


def _doc(objects: Sequence[tuple[str, tuple[float, float, float], int]],
         groups: Sequence[tuple[int, str | None, str]],
         places: Sequence[tuple[int, str | None, list[int]]]) -> dict[str, Any]:  # fmt: skip
    return {
        "format": "semantic_map.map/1",
        "objects": [{"id": i, "label": lab, "position": list(p), "group": g} for i, (lab, p, g) in enumerate(objects)],
        "groups": [{"id": gid, "concept": c, "outcome": out,
                    "objects": [i for i, o in enumerate(objects) if o[2] == gid]} for gid, c, out in groups],
        "places": [{"id": pid, "type": t, "outcome": "classified" if t else "not_classified", "groups": gs}
                   for pid, t, gs in places],
    }  # fmt: skip


def test_a_correct_map() -> None:
    doc = _doc(
        [("desk", (1.1, 1.0, 0.4), 0), ("monitor", (1.0, 0.9, 1.0), 0), ("radiator", (3.0, 0.2, 0.4), 1),
         ("stove", (11.0, 1.1, 0.9), 2), ("sink", (12.1, 1.0, 0.8), 2), ("mug", (11.0, 3.0, 0.9), 3),
         ("mug", (11.05, 3.0, 0.9), 3), ("fridge", (13.0, 3.0, 0.9), 3)],  # a duplicate mug, an unmatched fridge
        [(0, "work-space", "classified"), (1, None, "not_classified"), (2, "cooking-space", "classified"),
         (3, "mug-group", "classified")],
        [(1, "office", [0, 1]), (2, "kitchen", [2, 3])],
    )  # fmt: skip
    s = score_map(doc, [OFFICE, KITCHEN])
    assert [(r.room, r.place, r.classified_type, r.correct) for r in s.rooms] == [
        ("office_0", 1, "office", True), ("kitchen_0", 2, "kitchen", True)]
    assert s.fused_pairs == () and not s.fused
    assert (s.concept_correct, s.concept_total) == (6, 6)  # radiator's group is not classified
    assert (s.map_objects, s.matched_objects, s.leaked_objects) == (8, 7, 0)
    assert s.rooms[0].found == 3 and s.rooms[1].matched == 4 and s.rooms[1].found == 3
    assert s.rooms[1].map_concepts == {"cooking-space": 1, "mug-group": 1}
    assert s.rooms[1].true_concepts == {"cooking-space": 1, "mug-group": 1}
    assert s.room_rate == 1.0 and s.concept_rate == 1.0


def test_fused_rooms_wrong_types_and_free_standing_objects() -> None:
    doc = _doc(
        [("desk", (1.0, 1.0, 0.4), 0), ("radiator", (3.0, 0.1, 0.4), 0), ("stove", (11.0, 1.0, 0.9), 1),
         ("mug", (11.0, 3.0, 0.9), 1)],
        [(0, "work-space", "classified"), (1, "cooking-space", "classified")],
        [(0, "kitchen", [0, 1])],  # both rooms in one place, typed kitchen
    )  # fmt: skip
    s = score_map(doc, [OFFICE, KITCHEN])
    assert s.fused_pairs == (("office_0", "kitchen_0"),)
    assert [r.correct for r in s.rooms] == [False, True]
    # desk right; the free-standing radiator in a classified group is wrong; mug-group object in a
    # cooking-space is wrong
    assert (s.concept_correct, s.concept_total) == (2, 4)


def test_rooms_without_a_place_and_leaks() -> None:
    doc = _doc([("desk", (1.0, 1.0, 0.4), 0), ("monitor", (1.0, 0.8, 1.0), 1), ("stove", (11.0, 1.0, 0.9), 1)],
               [(0, "work-space", "classified"), (1, None, "multiple")], [(0, "office", [0]), (1, None, [1])])
    s = score_map(doc, [OFFICE, KITCHEN])
    assert s.rooms[0].place == 0 and s.rooms[0].correct
    assert s.rooms[1].place == 1 and not s.rooms[1].correct and s.rooms[1].outcome == "not_classified"
    assert s.leaked_objects == 1  # the monitor sits in the kitchen's place
    empty = score_map(_doc([], [], []), [OFFICE, KITCHEN])
    assert [r.place for r in empty.rooms] == [None, None] and empty.rooms_correct == 0
    assert math.isnan(empty.concept_rate)


def test_matching_radius_grows_with_the_object_size() -> None:
    objs = [{"label": "desk", "position": [1.9, 1.0, 0.4]}, {"label": "monitor", "position": [1.0, 0.8, 1.0]},
            {"label": "desk", "position": [9.0, 9.0, 0.0]}]  # fmt: skip
    assert match_objects(objs, [OFFICE]) == [None, ("office_0", 1), None]
    sizes = {("office_0", 0): (1.6, 0.8, 0.75)}
    assert match_objects(objs, [OFFICE], MatchParams(0.5, 0.5), sizes)[0] == ("office_0", 0)
    with pytest.raises(InputError, match="match_radius_m"):
        MatchParams(match_radius_m=0.0)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_scores_do_not_depend_on_the_object_order(seed: int) -> None:
    objects = [("desk", (1.1, 1.0, 0.4), 0), ("monitor", (1.0, 0.9, 1.0), 0), ("radiator", (3.0, 0.2, 0.4), 1),
               ("stove", (11.0, 1.1, 0.9), 2), ("mug", (11.0, 3.0, 0.9), 1), ("sink", (12.1, 1.0, 0.8), 2)]
    groups = [(0, "work-space", "classified"), (1, "mug-group", "classified"), (2, "cooking-space", "classified")]
    places = [(1, "office", [0, 1]), (2, "kitchen", [2])]
    shuffled = list(objects)
    random.Random(seed).shuffle(shuffled)
    a, b = score_map(_doc(objects, groups, places), [OFFICE, KITCHEN]), score_map(_doc(shuffled, groups, places),
                                                                                  [OFFICE, KITCHEN])  # fmt: skip
    assert (a.rooms, a.concept_correct, a.concept_total, a.fused_pairs) == (b.rooms, b.concept_correct,
                                                                            b.concept_total, b.fused_pairs)


def test_fleet_table() -> None:
    doc = _doc([("desk", (1.0, 1.0, 0.4), 0)], [(0, "work-space", "classified")], [(0, "office", [0])])
    s1 = score_map(doc, [OFFICE, KITCHEN], seed=1)
    s2 = score_map(doc, [OFFICE], seed=2)
    t = fleet_totals([s1, s2])
    assert (t["rooms"], t["rooms_correct"], t["concept_correct"], t["concept_total"]) == (3, 2, 2, 2)
    text = format_fleet([s1, s2])
    assert "rooms typed right 2/3" in text and "group concepts correct 2/2" in text
    # per type: both offices typed right, the kitchen (no matched object) wrong
    assert t["by_type"] == {"kitchen": {"rooms": 1, "rooms_correct": 0, "room_rate": 0.0},
                            "office": {"rooms": 2, "rooms_correct": 2, "room_rate": 1.0}}
    assert "rooms typed right per type: kitchen 0/1 (0.0 %), office 2/2 (100.0 %)" in text
    json.dumps(s1.as_dict())


@pytest.mark.parametrize("form", ["truth.json", "truth_dir"])
def test_truth_files_round_trip(tmp_path: Path, form: str) -> None:
    a = generate_apartment(8, small_apartment())
    files = write_truth(a, tmp_path / form)
    assert len(files) == (1 if form.endswith(".json") else len(a.rooms))
    back = read_truth(tmp_path / form)
    assert sorted(back, key=lambda p: p.place_id) == sorted((r.place for r in a.rooms), key=lambda p: p.place_id)
    for p in back:
        assert p.polygon_xy is not None and len(p.polygon_xy) == 4 and p.place_type in ("office", "kitchen")
    if form.endswith(".json"):
        doc = json.loads((tmp_path / form).read_text())
        assert all(d["format"] == "semantic_map.place/1" and "polygon" in d for d in doc)
