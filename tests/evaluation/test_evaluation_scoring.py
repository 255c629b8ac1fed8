from semantic_map.concepts import Decision
from semantic_map.evaluation import ClusterCase, ConceptCase, cluster_cases, concept_case
from semantic_map.records import LabelledObject, LabelledPlace, Outcome


def place(groups):
    """groups: list of (true group id or None, concept) per object, ids 0..n-1."""
    objs = tuple(
        LabelledObject(id=i, label="mug", position=(float(i), 0.0, 0.0), group=g, concept=c)
        for i, (g, c) in enumerate(groups)
    )
    return LabelledPlace("p", "kitchen", "train", objs)


def test_perfect_clustering_is_correct_everywhere():
    p = place([(1, "a"), (1, "a"), (2, "b"), (None, None)])
    cases = cluster_cases(p, {0: 10, 1: 10, 2: 11, 3: 12})
    assert set(cases.values()) == {ClusterCase.CORRECT}


def test_singleton_and_fused():
    # true: {0,1,2} and {3,4}; predicted: {0} alone, {1,2,3,4} fused
    p = place([(1, "a"), (1, "a"), (1, "a"), (2, "b"), (2, "b")])
    cases = cluster_cases(p, {0: 7, 1: 8, 2: 8, 3: 8, 4: 8})
    assert cases[0] is ClusterCase.SINGLETON
    # predicted group 8 holds 2 of true 1 and 2 of true 2: tie -> true group 1 (smaller id);
    # true group 1's majority predicted group is 8 (2 of 3): they match, so 1 and 2 are correct
    assert cases[1] is ClusterCase.CORRECT and cases[2] is ClusterCase.CORRECT
    assert cases[3] is ClusterCase.FUSED_OR_BROKEN and cases[4] is ClusterCase.FUSED_OR_BROKEN


def test_broken_group():
    # true {0,1,2,3}; predicted {0,1,2} and {3}+{4 free-standing}
    p = place([(1, "a"), (1, "a"), (1, "a"), (1, "a"), (None, None)])
    cases = cluster_cases(p, {0: 1, 1: 1, 2: 1, 3: 2, 4: 2})
    assert [cases[i] for i in range(3)] == [ClusterCase.CORRECT] * 3
    assert cases[3] is ClusterCase.FUSED_OR_BROKEN
    # free-standing 4's true group {4}; predicted group 2 = {3, 4}: majority tie -> true group 1 wins, no match
    assert cases[4] is ClusterCase.FUSED_OR_BROKEN


def test_free_standing_alone_is_correct_not_singleton():
    p = place([(None, None), (1, "a"), (1, "a")])
    assert cluster_cases(p, {0: 5, 1: 6, 2: 6})[0] is ClusterCase.CORRECT


def decision(outcome, accepted):
    label = accepted[0] if outcome is Outcome.CLASSIFIED else None
    return Decision(outcome, tuple(accepted), label, {})


def test_concept_cases():
    assert concept_case(decision(Outcome.NOT_CLASSIFIED, []), "a") is ConceptCase.NOT_CLASSIFIED
    assert concept_case(decision(Outcome.CLASSIFIED, ["a"]), "a") is ConceptCase.CORRECT
    assert concept_case(decision(Outcome.CLASSIFIED, ["b"]), "a") is ConceptCase.INCORRECT
    assert concept_case(decision(Outcome.MULTIPLE, ["b", "a"]), "a") is ConceptCase.MULTIPLE_ACCEPTABLE
    assert concept_case(decision(Outcome.MULTIPLE, ["b", "c"]), "a") is ConceptCase.INCORRECT
    # a free-standing object in a classified group is incorrect
    assert concept_case(decision(Outcome.CLASSIFIED, ["a"]), None) is ConceptCase.INCORRECT
    assert concept_case(decision(Outcome.NOT_CLASSIFIED, []), None) is ConceptCase.NOT_CLASSIFIED
