"""The hybrid MRF on synthetic unaries and a concept web from synthetic labels: structure, correction, queries."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from semantic_map.errors import InputError, ModelError
from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web.concept_web import ConceptWeb
from semantic_map.web.evidence import SceneUnaries
from semantic_map.web.interpret import read_interpretation
from semantic_map.web.language import parse_query
from semantic_map.web.queries import QueryEngine, WebQuery
from semantic_map.web.scene_model import HybridMRF
from semantic_map.web.training_labels import AXES, TrainingFormation, TrainingObject

VOC = load_tabletop_vocabulary()
NOUNS = VOC.nouns
ADJ = {  # a plausible labelling per noun (first or second adjective of each pair)
    "box": ("hard", "silent", "short", "thick", "edgy"),
    "ball": ("soft", "silent", "short", "thick", "round"),
    "cylinder": ("hard", "noisy", "tall", "thin", "round"),
    "cup": ("hard", "silent", "tall", "thin", "round"),
    "plate": ("hard", "silent", "short", "thin", "round"),
    "tool": ("hard", "noisy", "short", "thin", "edgy"),
}
SUPPORTS = ("box", "plate", "cylinder")  # what things can stand on; never a ball


def synthetic_web(extra: tuple[TrainingFormation, ...] = (), **kwargs: object) -> ConceptWeb:
    objects = [TrainingObject(n, ADJ[n]) for n in NOUNS for _ in range(7)]
    forms = list(extra)
    for a, b in itertools.product(NOUNS, NOUNS):
        for rel in ("left", "right", "in_front_of", "behind"):
            forms.append(TrainingFormation(a, rel, b))
        if b in SUPPORTS and a != "plate":
            forms += [TrainingFormation(a, "on", b)] * 2
            forms.append(TrainingFormation(b, "below", a))
    return ConceptWeb(**kwargs).fit(objects, forms * 8)  # type: ignore[arg-type]


def unaries(nouns: list[str], strength: float = 4.0) -> SceneUnaries:
    """Confident nouns and adjectives, uninformative relations (to be overwritten)."""
    n = len(nouns)
    noun = np.full((n, len(NOUNS)), 0.0)
    adjective = np.zeros((n, len(VOC.adjective_pairs), 2))
    for i, name in enumerate(nouns):
        noun[i, NOUNS.index(name)] = strength
        for k, pair in enumerate(VOC.adjective_pairs):
            adjective[i, k, pair.index(ADJ[name][k])] = 1.0
    relation = {axis: np.zeros((n, n, 3)) for axis in AXES}
    for axis in AXES:
        relation[axis][:, :, 2] = 2.0  # "neither" likely by default
    return SceneUnaries(tuple(range(100, 100 + n)), noun, adjective, relation)


def set_rel(u: SceneUnaries, i: int, j: int, axis: str, probs: tuple[float, float, float]) -> None:
    u.relation[axis][i, j] = np.log(probs)


def test_web_tables_follow_co_occurrence() -> None:
    web = synthetic_web(significance_z=0.0)
    hs = web.noun_adjective_table(VOC.adjective_pairs.index(("round", "edgy")))
    assert hs[NOUNS.index("ball"), 0] > 0 > hs[NOUNS.index("ball"), 1]  # balls are round, never edgy
    first, second = web.relation_tables("vertical")
    ball = NOUNS.index("ball")
    # ball as the lower object of "on": never seen although chance expects it -> strongly suppressed
    assert first[ball, 1] < -2.0 and second[0, ball] < -2.0
    assert first[ball, 0] > 0.0  # balls do go on things
    np.testing.assert_array_equal(first[:, 2], 0.0)  # no clique for "neither" by default
    pmi_first, _ = synthetic_web(
        neither_potential="pmi", relation_reference="formations", significance_z=0.0
    ).relation_tables("vertical")
    assert np.abs(pmi_first[:, 2]).max() > 0
    triple = web.relation_triple_table("vertical")
    assert triple[NOUNS.index("cup"), 0, ball] < -2.0 < triple[NOUNS.index("cup"), 0, NOUNS.index("box")]
    # chance level for a relation is a noun's share among the training objects: lateral relations, which
    # physics does not filter, carry no preference
    lat_first, _ = web.relation_tables("lateral")
    np.testing.assert_allclose(lat_first[:, :2], 0.0, atol=0.05)


def test_significance_keeps_only_departures_from_chance() -> None:
    extra = (TrainingFormation("box", "left", "cup"),) * 3  # a chance surplus of boxes on the left
    pruned, full = synthetic_web(extra, significance_z=3.0), synthetic_web(extra, significance_z=0.0)
    ball, box = NOUNS.index("ball"), NOUNS.index("box")
    f3, _ = pruned.relation_tables("vertical")
    f0, _ = full.relation_tables("vertical")
    assert f3[ball, 1] == pytest.approx(f0[ball, 1])  # nothing stands on a ball: far beyond chance
    assert f3[ball, 1] < -2.0
    l3, _ = pruned.relation_tables("lateral")
    l0, _ = full.relation_tables("lateral")
    assert 0.0 < l0[box, 0] < 0.2 and l3[box, 0] == 0.0  # near-chance entries carry no clique
    # 7 objects per noun: some perfect noun-adjective associations are not far enough from chance
    kept, every = pruned.noun_adjective_table(2) != 0, full.noun_adjective_table(2) != 0
    assert (every | ~kept).all() and 0 < kept.sum() < every.sum()


def test_relation_presence_penalises_only_the_empty_configuration() -> None:
    table = synthetic_web().relation_presence_table()
    assert table[2, 2, 2] < -3.0
    table[2, 2, 2] = 0.0
    np.testing.assert_array_equal(table, 0.0)


def test_relation_exclusion_penalises_stacked_and_beside_only() -> None:
    web = synthetic_web()
    table = web.relation_exclusion_table()
    # "on" and "left" never co-occur in a formation although chance expects it: both axes add a penalty
    assert table[0, 0, 2] < -3.0 and table[1, 1, 2] < -3.0 and table[0, 2, 1] < -3.0
    assert table[0, 0, 0] == pytest.approx(table[0, 0, 2] + table[0, 2, 0])
    active = np.zeros((3, 3, 3), dtype=bool)
    active[:2, :2, :] = True
    active[:2, :, :2] = True
    np.testing.assert_array_equal(table[~active], 0.0)  # a "neither" vertical state carries no clique
    # learned from the joint counts: stacked formations are never beside, beside ones never stacked
    joint = web.vertical_joint_counts_["lateral"]
    assert joint[0, 0] == 0 and joint[0, 2] > 0 and joint[2, 0] > 0


def test_networkx_export_draws_the_cliques_that_passed_the_significance_test() -> None:
    g = synthetic_web().to_networkx()
    assert g.nodes["ball"]["kind"] == "noun" and g.nodes["on"]["kind"] == "relation"
    assert g.has_edge("on", "box") and g.edges["on", "box"]["pmi"] > 0  # things stand on boxes
    assert not g.has_edge("ball", "on")  # a ball on a support is within chance: no clique after the test
    assert g.edges["on", "ball"]["count"] == 0 and g.edges["on", "ball"]["pmi"] < 0  # nothing is ever on a ball
    assert g.has_edge("ball", "soft") and g.has_edge("soft", "ball")
    assert g.edges["ball", "soft"]["energy"] == pytest.approx(-g.edges["ball", "soft"]["pmi"])
    assert not g.has_edge("ball", "round")  # round: four nouns of six, within chance for seven balls
    assert all(d["pmi"] != 0.0 or d.get("pmi_inactive", 0.0) != 0.0 for _, _, d in g.edges(data=True))


def test_graph_structure_counts() -> None:
    web = synthetic_web()
    n = 5
    pair = HybridMRF(drop_flat_cliques=False).build(unaries(["box"] * n), web)  # the default hybrid MRF
    n_rel = 3 * n * (n - 1) // 2
    assert pair.graph.n_variables == n + 5 * n + n_rel
    presence = 3 * n_rel // 3  # one (R^v, R^l, R^d) clique per pair: three edges
    assert pair.graph.n_edges == 2 * 5 * n + 2 * 2 * n_rel + presence  # two clique nodes per relation variable
    triple = HybridMRF(
        relation_clique="triple",
        relation_presence=False,
        relation_exclusion=False,
        drop_flat_cliques=False,
        nouns_from_relations=True,
    ).build(unaries(["box"] * n), web)
    assert triple.graph.n_edges == 2 * 5 * n + 3 * n_rel
    folded = HybridMRF(drop_flat_cliques=False, nouns_from_relations=False).build(unaries(["box"] * n), web)
    assert folded.graph.n_edges == 2 * 5 * n + presence
    bare = HybridMRF(use_web=False).build(unaries(["box"] * n), web)
    assert bare.graph.n_edges == 0


def test_dropping_flat_cliques_changes_no_belief() -> None:
    web = synthetic_web()
    u = unaries(["cup", "box", "ball", "plate"])
    set_rel(u, 0, 1, "vertical", (0.5, 0.1, 0.4))
    full = HybridMRF(drop_flat_cliques=False, nouns_from_relations=True)
    lean = HybridMRF(nouns_from_relations=True)
    a, b = full.build(u, web), lean.build(u, web)
    assert b.graph.n_edges < a.graph.n_edges
    np.testing.assert_allclose(np.exp(full.run(a).log_beliefs), np.exp(lean.run(b).log_beliefs), atol=1e-5)


def test_prototypes_only_beliefs_are_the_normalised_unaries() -> None:
    u = unaries(["box", "cup", "ball"])
    set_rel(u, 0, 1, "lateral", (0.6, 0.1, 0.3))
    mrf = HybridMRF(use_web=False)
    sg = mrf.build(u, None)
    interp = read_interpretation(sg, mrf.run(sg))
    np.testing.assert_allclose(list(interp.reading(100, 101, "lateral").beliefs.values()), [0.6, 0.1, 0.3])
    nb = np.exp(u.noun[1]) / np.exp(u.noun[1]).sum()
    np.testing.assert_allclose(list(interp.object(101).noun_beliefs.values()), nb)


def test_relations_are_consistent_in_both_readings() -> None:
    u = unaries(["cup", "box", "plate"])
    set_rel(u, 0, 1, "vertical", (0.8, 0.05, 0.15))  # cup on box
    set_rel(u, 1, 2, "lateral", (0.1, 0.8, 0.1))  # box right of plate
    mrf = HybridMRF()
    sg = mrf.build(u, synthetic_web())
    interp = read_interpretation(sg, mrf.run(sg))
    assert interp.converged
    assert interp.value(100, "vertical", 101) == "on" and interp.value(101, "vertical", 100) == "below"
    assert interp.holds(101, "right", 102) and interp.holds(102, "left", 101)
    assert not interp.holds(102, "right", 101)
    assert interp.belief(100, "on", 101) == pytest.approx(interp.belief(101, "below", 100))


@pytest.mark.parametrize("clique", ["pair", "triple"])
def test_correction_ball_on_ball_is_dismissed(clique: str) -> None:
    """Table IV: ball A (really on a box right of ball B) looks slightly more "on" ball B than not; the web
    dismisses it (nothing stands on a ball in the training formations), while the same percept on a box
    stands."""
    web = synthetic_web()
    ambiguous = (0.45, 0.15, 0.40)  # "A on B" slightly ahead of "neither"
    for lower, expect in (("ball", "neither"), ("box", "on")):
        u = unaries(["ball", lower])
        set_rel(u, 0, 1, "vertical", ambiguous)
        if lower == "ball":
            set_rel(u, 0, 1, "lateral", (0.05, 0.9, 0.05))  # A is right of B
        alone = HybridMRF(use_web=False)
        sg0 = alone.build(u, None)
        before = read_interpretation(sg0, alone.run(sg0))
        assert before.value(100, "vertical", 101) == "on"  # the prototypes alone accept the percept
        mrf = HybridMRF(relation_clique=clique)
        sg = mrf.build(u, web)
        after = read_interpretation(sg, mrf.run(sg))
        assert after.value(100, "vertical", 101) == expect
        if lower == "ball":
            assert after.belief(100, "on", 101) < before.belief(100, "on", 101) / 3
            assert after.object(100).noun == after.object(101).noun == "ball"  # the nouns stand


def scene_for_queries() -> tuple[HybridMRF, object]:
    # left to right: 3 plate, 1 box with 0 cup on it, 2 ball ("i left j" is state 0)
    u = unaries(["cup", "box", "ball", "plate"])
    set_rel(u, 0, 1, "vertical", (0.9, 0.02, 0.08))
    set_rel(u, 1, 2, "lateral", (0.9, 0.05, 0.05))
    set_rel(u, 0, 2, "lateral", (0.9, 0.05, 0.05))
    set_rel(u, 1, 3, "lateral", (0.05, 0.9, 0.05))
    set_rel(u, 0, 3, "lateral", (0.05, 0.9, 0.05))
    set_rel(u, 2, 3, "lateral", (0.05, 0.9, 0.05))
    mrf = HybridMRF()
    sg = mrf.build(u, synthetic_web())
    return mrf, read_interpretation(sg, mrf.run(sg))


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Cup that is on another object?", {100}),
        ("Box is below of what?", {100}),
        ("Object(s) on the right of the box?", {102}),
        ("Object(s) on the left of the box?", {103}),
        ("Ball that is behind the box?", set()),
        ("Ball that is on another object?", set()),
        ("Plate is on the left of what?", {101, 100, 102}),
        ("Cup that is on the right of the plate?", {100}),
        ("Ball that is on the left of the cup?", set()),
    ],
)
def test_queries_answer_sets(text: str, expected: set[int]) -> None:
    mrf, interp = scene_for_queries()
    ans = QueryEngine().answer(interp, parse_query(text), mrf)  # type: ignore[arg-type]
    assert set(ans.objects) == expected
    assert ans.no_such_object == (not expected)


def test_query_clamping_uses_the_web() -> None:
    """A noun the prototypes leave open is settled by the clamped relation's clique: the query asks for the
    cup on another object; object 0 is cup-or-ball by appearance, and a ball cannot carry it."""
    u = unaries(["cup", "box"])
    u.noun[1] = 0.0
    u.noun[1, NOUNS.index("ball")] = 2.0
    u.noun[1, NOUNS.index("box")] = 2.0
    set_rel(u, 0, 1, "vertical", (0.9, 0.02, 0.08))
    mrf = HybridMRF()
    sg = mrf.build(u, synthetic_web())
    interp = read_interpretation(sg, mrf.run(sg))
    assert interp.object(101).noun == "box"
    for conditioning in ("cliques", "rerun"):
        engine = QueryEngine(conditioning=conditioning)
        ans = engine.answer(interp, WebQuery("cup", "on", "box"), mrf)
        assert ans.objects == (100,)
        assert ans.reruns == 0 if conditioning == "cliques" else ans.reruns >= 1
        assert engine.answer(interp, WebQuery("cup", "on", "ball"), mrf).no_such_object


@pytest.mark.parametrize("first", [None, "cup", "box", "ball"])
@pytest.mark.parametrize("second", [None, "box", "plate"])
@pytest.mark.parametrize("relation", ["on", "below", "left", "behind"])
def test_clique_reading_agrees_with_the_clamped_reruns(first: str | None, second: str | None, relation: str) -> None:
    """The clique beliefs of the one scene run give the answers the clamped reruns give, without a rerun; the
    beliefs agree closely (exactly on a tree; this scene's three axes make loops through the two nouns)."""
    u = unaries(["cup", "box"])
    u.noun[1] = 0.0
    u.noun[1, NOUNS.index("ball")] = 1.5
    u.noun[1, NOUNS.index("box")] = 1.0
    set_rel(u, 0, 1, "vertical", (0.7, 0.1, 0.2))
    set_rel(u, 0, 1, "lateral", (0.3, 0.3, 0.4))
    mrf = HybridMRF(tol=1e-12, max_iter=500, relation_exclusion=False)
    sg = mrf.build(u, synthetic_web())
    interp = read_interpretation(sg, mrf.run(sg))
    for asked in ("first", "second"):
        q = WebQuery(first, relation, second, asked)
        for decision in ("map", "probability"):
            fast = QueryEngine(decision=decision, threshold=0.3).answer(interp, q, mrf)
            slow = QueryEngine(decision=decision, threshold=0.3, conditioning="rerun").answer(interp, q, mrf)
            assert fast.reruns == 0
            assert fast.objects == slow.objects
            for k in fast.beliefs.keys() | slow.beliefs.keys():  # a belief below ``prune`` is not reported
                assert fast.beliefs.get(k, 0.0) == pytest.approx(slow.beliefs.get(k, 0.0), abs=0.02)


def test_bad_inputs_named() -> None:
    with pytest.raises(InputError, match="unknown noun 'dog'"):
        WebQuery("dog", "on", None)
    with pytest.raises(InputError, match="unknown spatial relation 'inside'"):
        WebQuery("cup", "inside", None)
    with pytest.raises(ModelError, match="not fitted"):
        ConceptWeb().relation_tables("vertical")
    with pytest.raises(InputError, match="unknown noun 'dog'"):
        ConceptWeb().fit([TrainingObject("dog", ADJ["box"])], [TrainingFormation("box", "on", "box")])


def test_probability_decision_needs_a_confident_clique() -> None:
    mrf, interp = scene_for_queries()
    q = parse_query("Cup that is on another object?")
    assert QueryEngine(decision="probability", threshold=0.5).answer(interp, q, mrf).objects == (100,)  # type: ignore[arg-type]
    assert QueryEngine(decision="probability", threshold=0.999).answer(interp, q, mrf).no_such_object  # type: ignore[arg-type]
    with pytest.raises(InputError, match="decision"):
        QueryEngine(decision="vote")
    with pytest.raises(InputError, match="conditioning must be 'cliques' or 'rerun', got 'guess'"):
        QueryEngine(conditioning="guess")


def test_a_designed_label_alone_says_nothing_about_the_other_horizontal_axis() -> None:
    from semantic_map.web.evidence import ConceptDetectors

    det = ConceptDetectors(formation_labels="designed")  # the default learns every axis from Formation.axes
    assert det._known("left", "right") and det._known("left", "on") and det._known("on", "behind")
    assert not det._known("left", "in_front_of") and not det._known("behind", "right")
    assert ConceptDetectors(formation_negatives="all")._known("left", "in_front_of")


def _verb_web() -> ConceptWeb:
    """Cylinders and cups can be knocked down (they tip), balls and plates cannot; tall objects tip."""
    tips = {"cylinder", "cup"}
    objects = [
        TrainingObject(n, ADJ[n], tuple(v for v in VOC.verbs if v != "knock_down" or n in tips))
        for n in NOUNS
        for _ in range(30)
    ]
    forms = [TrainingFormation(a, "left", b) for a in NOUNS for b in NOUNS] * 4
    return ConceptWeb().fit(objects, forms)


def test_verb_variables_are_inferred_from_the_noun_without_an_action_and_from_the_effect_with_one() -> None:
    web = _verb_web()
    kd = VOC.verbs.index("knock_down")
    assert web.clique_counts()["noun_verb"] > 0 and web.clique_counts()["adjective_verb"] > 0
    u = unaries(["cylinder", "ball"])
    prior = np.clip(web.verb_prior(), 1e-3, 1 - 1e-3)
    verb = np.broadcast_to(np.stack([np.log(prior), np.log1p(-prior)], axis=1), (2, len(VOC.verbs), 2)).copy()
    applied = np.zeros((2, len(VOC.verbs)), dtype=bool)
    base = SceneUnaries(u.object_ids, u.noun, u.adjective, u.relation, verb, applied)
    mrf = HybridMRF()
    sg = mrf.build(base, web)
    assert sg.verb_var.shape == (2, len(VOC.verbs)) and (sg.verb_var == -1).all()  # no action: read out after BP
    interp = read_interpretation(sg, mrf.run(sg))
    assert interp.verb_beliefs[100]["knock_down"] > 0.8 > 0.2 > interp.verb_beliefs[101]["knock_down"]
    joint = HybridMRF(unobserved_verbs="joint")
    sg_j = joint.build(base, web)
    assert (sg_j.verb_var >= 0).all()
    in_bp = read_interpretation(sg_j, joint.run(sg_j))
    assert in_bp.verb_beliefs[100]["knock_down"] > 0.8 > 0.2 > in_bp.verb_beliefs[101]["knock_down"]
    with pytest.raises(InputError, match="unobserved_verbs"):
        HybridMRF(unobserved_verbs="later")
    assert "knock_down" in interp.object(100).verbs and "knock_down" not in interp.object(101).verbs
    assert interp.adjective_beliefs[100]["tall"] > 0.5 and interp.object(100).applied == ()
    # the prototypes alone: no cliques, the prior only, the same for both objects
    bare = HybridMRF(use_web=False)
    alone = read_interpretation(bare.build(base, web), bare.run(bare.build(base, web)))
    assert alone.verb_beliefs[100]["knock_down"] == pytest.approx(alone.verb_beliefs[101]["knock_down"])
    # an effect seen: a ball knocked down that tipped after all (strong evidence beats the noun's clique)
    verb2, applied2 = verb.copy(), applied.copy()
    verb2[1, kd] = (np.log(0.999), np.log(0.001))
    applied2[1, kd] = True
    sg2 = mrf.build(SceneUnaries(u.object_ids, u.noun, u.adjective, u.relation, verb2, applied2), web)
    assert sg2.verb_var[1, kd] >= 0 and (np.delete(sg2.verb_var, kd, axis=1) == -1).all()
    seen = read_interpretation(sg2, mrf.run(sg2))
    assert seen.verb_beliefs[101]["knock_down"] > 0.5 and seen.object(101).applied == ("knock_down",)


@pytest.mark.parametrize("nouns_from_relations", [False, True])
def test_a_scene_of_one_object_matches_brute_force_enumeration(nouns_from_relations: bool) -> None:
    """One object, no pairs: the graph is the noun and its adjective cliques, a tree, so BP is exact; its noun
    beliefs must be the enumeration of P(n, a_1..a_5) over every configuration."""
    web = synthetic_web()
    u = unaries(["cup"], strength=0.7)
    u.adjective[0, :, :] = np.log([[0.3, 0.7], [0.6, 0.4], [0.2, 0.8], [0.5, 0.5], [0.9, 0.1]])
    mrf = HybridMRF(nouns_from_relations=nouns_from_relations, drop_flat_cliques=False)
    sg = mrf.build(u, web)
    assert all(v.shape == (1, 1) and v[0, 0] == -1 for v in sg.relation_var.values())  # no pair variables
    interp = read_interpretation(sg, mrf.run(sg))
    tables = web.clique_tables()
    k = len(VOC.adjective_pairs)
    joint = np.zeros((len(NOUNS), *([2] * k)))
    for n in range(len(NOUNS)):
        for config in itertools.product((0, 1), repeat=k):
            cliques = sum(u.adjective[0, j, a] + tables.noun_adjective[j][n, a] for j, a in enumerate(config))
            score = u.noun[0, n] + cliques
            joint[(n, *config)] = np.exp(score)
    joint /= joint.sum()
    got = np.array(list(interp.object(100).noun_beliefs.values()))
    np.testing.assert_allclose(got, joint.reshape(len(NOUNS), -1).sum(1), atol=1e-9)
    alone = np.exp(u.noun[0]) / np.exp(u.noun[0]).sum()
    assert np.abs(got - alone).max() > 0.05  # the cliques moved the beliefs: the oracle checks them
