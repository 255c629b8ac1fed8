"""generate_dataset: exact object count, every type and concept, splits, concept coverage, determinism."""

from __future__ import annotations

from collections import Counter

import pytest
from layout_checks import problems

from semantic_map.errors import InputError
from semantic_map.layout import RoomLayout
from semantic_map.layout.dataset import generate_dataset, plan_dataset
from semantic_map.layout.draft import MANDATORY, Candidate
from semantic_map.layout.room import select_count
from semantic_map.vocabulary import load_places_vocabulary

VOCAB = load_places_vocabulary()
SEED = 31


@pytest.fixture(scope="module")
def rooms() -> list[RoomLayout]:
    return generate_dataset(SEED)


def test_protocol_shape(rooms: list[RoomLayout]) -> None:
    assert [r.place.place_id for r in rooms] == [f"office_{i:02d}" for i in range(1, 12)] + \
        [f"kitchen_{i:02d}" for i in range(1, 9)]
    cupboards = [sum(o.label == "cupboard" for o in r.objects) for r in rooms if r.place.place_type == "kitchen"]
    assert sum(len(r.objects) for r in rooms) == 991 + sum(cupboards)  # the kitchens' cabinets come on top
    assert min(cupboards) >= 1  # every kitchen has its cabinets
    assert {o.label for r in rooms for o in r.objects} == set(VOCAB.object_types)
    assert {o.concept for r in rooms for o in r.objects} - {None} == set(VOCAB.concepts)
    assert Counter((r.place.place_type, r.place.split) for r in rooms) == {
        ("office", "train"): 9, ("office", "test"): 2, ("kitchen", "train"): 6, ("kitchen", "test"): 2}
    train = Counter(c for r in rooms if r.place.split == "train" for c in {o.concept for o in r.objects})
    assert min(train[c] for c in VOCAB.concepts) >= 2


def test_every_room_is_valid(rooms: list[RoomLayout]) -> None:
    for r in rooms:
        assert problems(r) == [], r.place.place_id
        assert r.origin_xy == (0.0, 0.0)


def test_group_ids_unique_and_free_standing_share_exists(rooms: list[RoomLayout]) -> None:
    free = sum(o.concept is None for r in rooms for o in r.objects)
    assert 0.05 * 991 < free < 0.25 * 991  # the model's free_standing_fraction, roughly
    for r in rooms:
        concept_of: dict[int, str] = {}
        for o in r.objects:
            if o.group is not None:
                assert concept_of.setdefault(o.group, o.concept) == o.concept  # type: ignore[arg-type]


def test_other_totals_and_determinism(rooms: list[RoomLayout]) -> None:
    smaller = generate_dataset(SEED, total_objects=900)
    cupboards = sum(o.label == "cupboard" for r in smaller if r.place.place_type == "kitchen" for o in r.objects)
    assert sum(len(r.objects) for r in smaller) == 900 + cupboards  # the kitchens' cabinets are always kept
    assert cupboards == sum(o.label == "cupboard" for r in rooms if r.place.place_type == "kitchen"
                            for o in r.objects)
    assert {o.label for r in smaller for o in r.objects} == set(VOCAB.object_types)
    natural = generate_dataset(SEED, total_objects=None)
    assert [r.plan for r in natural] == [r.plan for r in rooms]  # same plans, only the selection differs
    assert generate_dataset(SEED) == rooms


def test_plan_dataset_guarantees_train_exemplars() -> None:
    plan = plan_dataset(3, min_train_places=3)
    for concept in VOCAB.concepts:
        assert sum(concept in p.concepts for _, split, p, _ in plan if split == "train") >= 3
    with pytest.raises(InputError, match="test rooms must be among the rooms"):
        plan_dataset(3, n_offices=1, n_test_offices=2)


def _cand(key: float) -> Candidate:
    return Candidate("mug", None, (0.0, 0.0), 0.0, (0.1, 0.1, 0.1), 0.0, key)


def test_select_count_takes_mandatory_then_lowest_keys() -> None:
    rooms = [[_cand(MANDATORY), _cand(0.5), _cand(2.0)], [_cand(0.1), _cand(MANDATORY), _cand(0.9)]]
    assert select_count(rooms, 2) == [[True, False, False], [False, True, False]]
    assert select_count(rooms, 4) == [[True, True, False], [True, True, False]]
    assert select_count(rooms, 6) == [[True, True, True], [True, True, True]]
    with pytest.raises(InputError, match="cannot select exactly 7"):
        select_count(rooms, 7)
    with pytest.raises(InputError, match="cannot select exactly 1"):
        select_count(rooms, 1)
