import numpy as np
import pytest
from mapping_models import CONCEPTS, bundle, place_model

from semantic_map.concepts import Decision
from semantic_map.errors import InputError
from semantic_map.mapping import (
    MapParams,
    MultipleEvidence,
    SemanticMap,
    classify_place,
    place_concept_counts,
    place_evidence,
)
from semantic_map.records import Detection, Outcome

MODEL = place_model()


def decision(outcome, accepted):
    label = accepted[0] if outcome is Outcome.CLASSIFIED else None
    return Decision(outcome, tuple(accepted), label, {c: 0.0 for c in CONCEPTS})


GROUPS = [
    decision(Outcome.CLASSIFIED, ["work"]),
    decision(Outcome.CLASSIFIED, ["work"]),
    decision(Outcome.MULTIPLE, ["meet", "mugs"]),
    decision(Outcome.NOT_CLASSIFIED, []),
]


@pytest.mark.parametrize(
    ("mode", "expect"),
    [(MultipleEvidence.EACH, [2, 1, 1]), (MultipleEvidence.BEST, [2, 1, 0]), (MultipleEvidence.NONE, [2, 0, 0])],
)
def test_place_evidence_counts_group_concepts(mode, expect):
    assert list(place_evidence(GROUPS, MODEL, mode)) == expect
    reversed_names = CONCEPTS[::-1]
    counts = place_concept_counts(GROUPS, reversed_names, MapParams(multiple_evidence=mode))
    assert list(counts) == expect[::-1]


def test_classify_place_is_the_place_model_decision():
    est = classify_place(7, [1, 2, 3, 4], GROUPS, MODEL)
    d = MODEL.decide(np.array([2.0, 1.0, 1.0]))
    assert (est.id, est.type, est.outcome, est.accepted) == (7, d.label, d.outcome, d.accepted)
    assert est.groups == (1, 2, 3, 4)
    assert dict(est.posterior) == pytest.approx(d.posterior)


def test_semantic_map_place_type_follows_its_groups():
    models = bundle()
    smap = SemanticMap(models, params=MapParams(multiple_evidence=MultipleEvidence.EACH))
    for x in (0.0, 3.0):  # two work-spaces 3 m apart
        smap.add(Detection("desk", (x, 0.0, 0.7)))
        smap.add(Detection("monitor", (x + 0.3, 0.0, 0.9)))
    (place,) = smap.places
    decisions = [models.concepts.decide(models.concepts.counts(["desk", "monitor"]))] * 2
    assert all(d.outcome is Outcome.CLASSIFIED and d.label == "work" for d in decisions)
    expect = models.places.decide(place_evidence(decisions, models.places))
    assert place.type == expect.label == "office" and place.outcome is Outcome.CLASSIFIED
    assert place.groups == tuple(g.id for g in smap.groups)


# telling evidence: work is told by a desk or a monitor, meet by a chair, mugs by a mug
TELLING = {"work": ("desk", "monitor"), "meet": ("chair",), "mugs": ("mug",)}


@pytest.mark.parametrize(
    ("mode", "expect"),
    # by hand: group 1 is a work-space of a desk (counts), group 2 one of a pen and a plant (no telling
    # type: nothing), group 3 a MULTIPLE meet/mugs of a mug only (meet untold: EACH and BEST count mugs)
    [(MultipleEvidence.EACH, [1, 0, 1]), (MultipleEvidence.BEST, [1, 0, 1]), (MultipleEvidence.NONE, [1, 0, 0])],
)
def test_a_group_without_a_telling_type_of_its_concept_is_no_evidence(mode, expect):
    members = [["desk", "pen"], ["pen", "plant"], ["mug", "plant"], []]
    params = MapParams(multiple_evidence=mode)
    counts = place_concept_counts(GROUPS, CONCEPTS, params, members, TELLING)
    assert list(counts) == expect
    # without telling types the same groups count as before
    assert list(place_concept_counts(GROUPS, CONCEPTS, params, members)) == list(place_evidence(GROUPS, MODEL, mode))


def test_telling_evidence_needs_one_member_list_per_group():
    with pytest.raises(InputError, match="telling evidence needs each group's member types; pass members="):
        place_concept_counts(GROUPS, CONCEPTS, None, None, TELLING)
    with pytest.raises(InputError, match="4 group decisions but 2 member lists"):
        place_concept_counts(GROUPS, CONCEPTS, None, [["desk"], ["mug"]], TELLING)
