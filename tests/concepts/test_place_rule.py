import math
import re

import numpy as np
import pytest

from semantic_map import Detection, SemanticMap
from semantic_map.concepts import ConceptModel, load_model_set
from semantic_map.concepts.place_rule import TypicalPlaceRule, class_log_likelihood, telling_types
from semantic_map.errors import InputError
from semantic_map.records import Outcome
from semantic_map.vocabulary import PlacesVocabulary, load_home_vocabulary

FEATURES = ("cooking", "working", "sleeping")


def _place_model(mode="poisson"):
    # 10 kitchens with one cooking group, 10 offices with one or two working groups; no bedrooms
    X = [[1, 0, 0]] * 10 + [[0, 1, 0]] * 5 + [[0, 2, 0]] * 5
    y = ["kitchen"] * 10 + ["office"] * 10
    model = ConceptModel(kappa=0.05, occurrence_mode=mode).fit(X, y, classes=("kitchen", "office"),
                                                               feature_names=FEATURES)
    return model, X, y


def test_a_typical_room_gets_its_most_likely_type():
    model, X, y = _place_model()
    rule = TypicalPlaceRule.fit(model, X, y, quantile=0.0, margin=3.0)
    d = rule.decide(model, [0, 1, 0])
    assert d.outcome is Outcome.CLASSIFIED and d.label == "office"
    assert d.posterior["office"] > 0.9


def test_a_room_of_an_unseen_concept_gets_no_type():
    model, X, y = _place_model()
    rule = TypicalPlaceRule.fit(model, X, y)
    d = rule.decide(model, [0, 0, 1])  # a sleeping-space: no training room held one
    assert d.outcome is Outcome.NOT_CLASSIFIED and d.label is None and d.accepted == ()


def test_thresholds_are_the_training_rooms_minimum_less_the_margin():
    model, X, y = _place_model("presence")
    rule = TypicalPlaceRule.fit(model, X, y, quantile=0.0, margin=2.0)
    ll = class_log_likelihood(model, np.asarray(X))
    assert math.isclose(rule.min_log_likelihood["office"], ll[10:, 1].min() - 2.0)
    again = TypicalPlaceRule.from_dict(rule.to_dict())
    assert again.min_log_likelihood.keys() == rule.min_log_likelihood.keys() and again.margin == 2.0


def _stray_model():
    # 10 kitchens (one cooking group), 10 bathrooms (one washing group), 10 offices (one working group);
    # no training room holds a sleeping group
    features = ("cooking", "washing", "working", "sleeping")
    X = [[1, 0, 0, 0]] * 10 + [[0, 1, 0, 0]] * 10 + [[0, 0, 1, 0]] * 10
    y = ["kitchen"] * 10 + ["bathroom"] * 10 + ["office"] * 10
    model = ConceptModel(kappa=0.05).fit(X, y, classes=("kitchen", "bathroom", "office"), feature_names=features)
    return model, X, y


def test_a_stray_group_of_a_known_concept_leaves_the_room_typed_only_with_the_unknown_floor():
    model, X, y = _stray_model()
    kitchen_with_a_sink = [1, 1, 0, 0]  # a kitchen's lone sink seen as a washing group
    plain = TypicalPlaceRule.fit(model, X, y)
    assert plain.decide(model, kitchen_with_a_sink).outcome is Outcome.NOT_CLASSIFIED
    floored = TypicalPlaceRule.fit(model, X, y, unknown_stray_share=0.2)
    d = floored.decide(model, kitchen_with_a_sink)
    assert d.outcome is Outcome.CLASSIFIED and d.label in ("kitchen", "bathroom")
    # a concept no known type holds has no rate to floor at: the room stays unknown
    assert floored.decide(model, [1, 0, 0, 1]).outcome is Outcome.NOT_CLASSIFIED


def test_the_stray_floor_is_a_share_of_the_concepts_highest_rate():
    model, _, _ = _stray_model()
    x = np.array([[0, 1, 0, 0]], dtype=np.float64)
    rate = model.lam * model.x_pos_
    floored = np.maximum(rate, 0.25 * rate.max(axis=0))
    expected = x @ np.log(floored).T - floored.sum(axis=1)  # k = 0 or 1: log k! = 0
    assert np.allclose(class_log_likelihood(model, x, 0.25), expected)
    assert np.allclose(class_log_likelihood(model, x, 0.0), x @ np.log(rate).T - rate.sum(axis=1))


def test_the_stray_shares_round_trip_and_old_files_read_as_none():
    model, X, y = _stray_model()
    rule = TypicalPlaceRule.fit(model, X, y, stray_share=0.05, unknown_stray_share=0.2)
    doc = rule.to_dict()
    again = TypicalPlaceRule.from_dict(doc)
    assert (again.stray_share, again.unknown_stray_share) == (0.05, 0.2)
    plain = TypicalPlaceRule.fit(model, X, y).to_dict()
    assert "stray_share" not in plain and "unknown_stray_share" not in plain
    assert TypicalPlaceRule.from_dict(plain).unknown_stray_share == 0.0


def test_bad_rule_parameters_are_errors():
    model, X, y = _place_model()
    with pytest.raises(InputError, match=re.escape("quantile must lie in [0, 1), got 1.5")):
        TypicalPlaceRule.fit(model, X, y, quantile=1.5)
    with pytest.raises(InputError, match=re.escape("margin must be a finite number of nats >= 0, got -1")):
        TypicalPlaceRule.fit(model, X, y, margin=-1)
    with pytest.raises(InputError, match=re.escape("unknown stray share must lie in [0, 1), got 1.0")):
        TypicalPlaceRule.fit(model, X, y, unknown_stray_share=1.0)
    with pytest.raises(InputError, match=re.escape("the typical-room stray share must lie in [0, 1), got -0.1")):
        TypicalPlaceRule.fit(model, X, y, stray_share=-0.1)


def test_the_home_model_leaves_a_room_of_no_known_kind_untyped():
    ms = load_model_set("home")
    assert ms.bundle().place_rule is not None
    smap = SemanticMap(models="home")
    # a bed, a toilet and a stove in one room: typical of no room type
    for i, label in enumerate(("bed", "pillow", "toilet", "stove", "oven", "sofa", "coffee_table", "tv")):
        smap.add(Detection(label=label, position=(2.0 * i, 0.0, 0.4)))
    (place,) = smap.places
    assert place.type is None and place.outcome is Outcome.NOT_CLASSIFIED


def test_the_home_model_types_a_bedroom():
    smap = SemanticMap(models="home")
    for label, xy in (("bed", (1, 1)), ("pillow", (1.2, 1)), ("nightstand", (1.8, 1.1)), ("lamp", (1.8, 1.2))):
        smap.add(Detection(label=label, position=(*xy, 0.4)))
    assert smap.places[0].type == "bedroom"


def _vocabulary():
    # two kitchen concepts and one of dining rooms and kitchens; "knife" is a member of all three, "pan" of
    # both kitchen concepts, "fork" of the dining concept only
    return PlacesVocabulary(
        object_types=("counter", "stove", "table", "knife", "pan", "fork"),
        concepts=("counter-run", "cooking", "dining"),
        place_types=("kitchen", "dining_room"),
        concept_place={"counter-run": "kitchen", "cooking": "kitchen", "dining": "dining_room"},
        core={"counter-run": ("counter",), "cooking": ("stove",), "dining": ("table",)},
        optional={"counter-run": ("knife", "pan"), "cooking": ("pan", "knife"), "dining": ("knife", "fork")},
        free_standing=(),
        digest="test",
        concept_places={"counter-run": ("kitchen",), "cooking": ("kitchen",), "dining": ("dining_room", "kitchen")},
    )


def test_telling_types_are_the_core_and_the_members_whose_every_concept_has_the_same_rooms():
    told = telling_types(_vocabulary())
    # a pan is a counter-run's or a cooking-space's, a kitchen's either way; a knife may be a dining room's
    assert told == {"counter-run": ("counter", "pan"), "cooking": ("stove", "pan"), "dining": ("table", "fork")}


def test_home_telling_types_leave_out_knives_fruit_and_cushions():
    told = telling_types(load_home_vocabulary())
    assert {"countertop", "base_cabinet", "wall_cabinet", "fridge"} <= set(told["counter-run"])
    assert not {"knife", "fruit", "bottle", "mug"} & set(told["counter-run"])
    assert "pillow" not in told["lounge"] and "pillow" not in told["sleeping-space"]
    assert {"sofa", "armchair", "coffee_table"} <= set(told["lounge"])
    assert "notebook" in told["work-space"]  # work-space or meeting-space: an office's either way
    assert "drinking_glass" not in told["meeting-space"]  # or a dining-space's


def test_telling_types_round_trip_and_a_rule_without_them_writes_none():
    model, X, y = _place_model()
    rule = TypicalPlaceRule.fit(model, X, y, telling={"working": ("desk",), "cooking": ("stove", "oven")})
    doc = rule.to_dict()
    assert doc["telling_types"] == {"cooking": ["stove", "oven"], "working": ["desk"]}
    assert TypicalPlaceRule.from_dict(doc).telling == {"cooking": ("stove", "oven"), "working": ("desk",)}
    plain = TypicalPlaceRule.fit(model, X, y).to_dict()
    assert "telling_types" not in plain and TypicalPlaceRule.from_dict(plain).telling == {}


def test_the_home_model_counts_no_counter_run_of_knives_alone():
    ms = load_model_set("home")
    bundle = ms.bundle()
    rule = bundle.place_rule
    assert rule is not None and rule.telling == telling_types(ms.vocabulary)
    smap = SemanticMap(models="home")
    for label, xy in (("dining_table", (0, 0)), ("chair", (0.6, 0)), ("chair", (-0.6, 0)), ("chair", (0, 0.6))):
        smap.add(Detection(label=label, position=(*xy, 0.4)))
    for i in range(4):  # four knives on a sideboard 4 m from the table
        smap.add(Detection(label="knife", position=(4.0 + 0.5 * (i % 2), 0.5 * (i // 2), 0.9)))
    assert sorted(g.concept or "" for g in smap.groups) == ["counter-run", "dining-space"]
    (place,) = smap.places
    names = bundle.places.feature_names_
    dining_only = np.array([1.0 if n == "dining-space" else 0.0 for n in names])
    with_knives = dining_only + np.array([1.0 if n == "counter-run" else 0.0 for n in names])
    expect = rule.decide(bundle.places, dining_only)
    assert place.type == expect.label and dict(place.posterior) == pytest.approx(expect.posterior)
    assert rule.decide(bundle.places, with_knives).posterior != pytest.approx(expect.posterior)
