import math
import re

import numpy as np
import pytest

from semantic_map import Detection, SemanticMap
from semantic_map.concepts import ConceptModel, load_model_set
from semantic_map.concepts.place_rule import TypicalPlaceRule, class_log_likelihood
from semantic_map.errors import InputError
from semantic_map.records import Outcome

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


def test_bad_rule_parameters_are_errors():
    model, X, y = _place_model()
    with pytest.raises(InputError, match=re.escape("quantile must lie in [0, 1), got 1.5")):
        TypicalPlaceRule.fit(model, X, y, quantile=1.5)
    with pytest.raises(InputError, match=re.escape("margin must be a finite number of nats >= 0, got -1")):
        TypicalPlaceRule.fit(model, X, y, margin=-1)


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
