"""Answers to parsed questions (semantic_map.web.ask) against a brute-force oracle that reads the decided
concepts and the beliefs of the interpretation directly; the Table V forms answer as the engine always did."""

from __future__ import annotations

import dataclasses
import itertools
from types import MappingProxyType

import numpy as np
import pytest
from test_web_scene_model import ADJ, NOUNS, SUPPORTS, VOC, set_rel, unaries

from semantic_map.errors import InputError
from semantic_map.tabletop_data import QueryForm, default_dataset_dir
from semantic_map.tabletop_data import query_text as dataset_query_text
from semantic_map.web import (
    QueryEngine,
    TabletopWebModel,
    WebQuery,
    answer_question,
    object_concept_beliefs,
    parse_question,
    table_v_pattern,
)
from semantic_map.web.concept_web import ConceptWeb
from semantic_map.web.grammar import AnswerKind, Asked, Description, Question
from semantic_map.web.interpret import SceneInterpretation, read_interpretation
from semantic_map.web.scene_model import HybridMRF
from semantic_map.web.training_labels import TrainingFormation, TrainingObject

#: which verbs the training objects of each noun were given (the web's noun -> verb knowledge)
VERBS_OF = {
    "box": ("push_left", "grasp"),
    "ball": ("throw", "grasp", "push_left"),
    "cylinder": ("knock_down", "grasp"),
    "cup": ("knock_down", "grasp", "shake"),
    "plate": ("push_left",),
    "tool": ("grasp", "throw"),
}


class Model:
    """What answer_question reads of a TabletopWebModel: its web and its MRF."""

    def __init__(self, web: ConceptWeb, mrf: HybridMRF) -> None:
        self.web, self.mrf = web, mrf

    def mrf_for(self, use_web: bool) -> HybridMRF:
        return self.mrf


def web_with_verbs() -> ConceptWeb:
    objects = [TrainingObject(n, ADJ[n], VERBS_OF[n]) for n in NOUNS for _ in range(7)]
    forms = []
    for a, b in itertools.product(NOUNS, NOUNS):
        for rel in ("left", "right", "in_front_of", "behind"):
            forms.append(TrainingFormation(a, rel, b))
        if b in SUPPORTS and a != "plate":
            forms += [TrainingFormation(a, "on", b)] * 2
            forms.append(TrainingFormation(b, "below", a))
    return ConceptWeb().fit(objects, forms * 8)


def small_scene() -> tuple[Model, SceneInterpretation]:
    """Left to right: plate 103, box 101 with cup 100 on it, a hard ball 102; a soft ball 104 in front of the
    plate."""
    u = unaries(["cup", "box", "ball", "plate", "ball"])
    hard = VOC.adjective_pairs.index(("hard", "soft"))
    u.adjective[2, hard] = (4.0, 0.0)  # ball 102 is hard, ball 104 soft (the balls' default)
    set_rel(u, 0, 1, "vertical", (0.9, 0.02, 0.08))
    for i in (0, 1):
        set_rel(u, i, 2, "lateral", (0.9, 0.05, 0.05))
    for i in (0, 1, 2):
        set_rel(u, i, 3, "lateral", (0.05, 0.9, 0.05))
    set_rel(u, 3, 4, "depth", (0.05, 0.9, 0.05))  # plate behind ball 104
    mrf = HybridMRF()
    web = web_with_verbs()
    sg = mrf.build(u, web)
    return Model(web, mrf), read_interpretation(sg, mrf.run(sg))


# ----------------------------------------------------------------------------------------- the oracle


def oracle_concepts(interp: SceneInterpretation, obj: int) -> dict[str, float]:
    reading = interp.object(obj)
    out = {}
    for pair, active, b in zip(VOC.adjective_pairs, reading.adjectives, reading.adjective_beliefs, strict=True):
        out[active] = b
        out[pair[1 - pair.index(active)]] = 1.0 - b
    if reading.adjective_probabilities:
        out = dict(reading.adjective_probabilities)
    for v in VOC.verbs:
        out[v] = reading.verb_beliefs.get(v, sum(p for n, p in reading.noun_beliefs.items() if v in VERBS_OF[n]))
    return out


def oracle_ok(interp: SceneInterpretation, desc: Description, obj: int) -> bool:
    reading, concepts = interp.object(obj), oracle_concepts(interp, obj)
    return (
        (desc.noun is None or reading.noun == desc.noun)
        and all(a in reading.adjectives for a in desc.adjectives)
        and all(concepts[v] >= 0.5 for v in desc.verbs)
    )


def oracle_answer(interp: SceneInterpretation, question: Question) -> set[int]:
    ids = interp.object_ids
    if question.relation is None or question.reference is None:
        return {o for o in ids if oracle_ok(interp, question.subject, o)}
    found = set()
    for a, b in itertools.permutations(ids, 2):
        if (
            any(interp.holds(a, r, b) for r in question.relation.directed)
            and oracle_ok(interp, question.subject, a)
            and oracle_ok(interp, question.reference, b)
        ):
            found.add(a if question.asked is Asked.SUBJECT else b)
    return found


def exactly(beliefs: list[float], k: int | None) -> float:
    """P(exactly k of independent events), by enumerating every subset; k None: at least one."""
    total = 0.0
    for chosen in itertools.product((0, 1), repeat=len(beliefs)):
        if (sum(chosen) == k) if k is not None else sum(chosen) >= 1:
            total += float(np.prod([b if c else 1.0 - b for b, c in zip(beliefs, chosen, strict=True)]))
    return total


QUESTIONS = [
    "Is the ball on the box?",
    "Is the cup on the box?",
    "Is there a cup on the plate?",
    "Is there a cup in the box?",
    "Are there two balls?",
    "Are there three balls?",
    "Is there a box?",
    "What is on the box?",
    "What is to the left of the ball?",
    "What is to the right of the plate?",
    "What is next to the box?",
    "What is next to the plate?",
    "What is the cup on?",
    "Box is on the left of what?",
    "Show me the soft balls.",
    "Show me the hard balls.",
    "Show me the tall cups.",
    "the soft ball in front of the plate",
    "the hard ball in front of the plate",
    "the soft ball next to the plate",
    "Which objects can be knocked down?",
    "Which objects can be thrown?",
    "Which objects can be grasped?",
    "Which objects can be pushed left?",
    "Can the plate be thrown?",
    "Is the ball soft?",
    "Is the cup soft?",
    "Objects on the right of the box?",
    "Cup that is on another object?",
    "Ball that is behind the box?",
    "Are there two objects to the right of the plate?",
    "How many balls are there?",
    "How many objects are next to the plate?",
    "Count the soft balls.",
    "How many cups are on the box?",
    "Are all the balls soft?",
    "Are all the balls round?",
    "Is every cup on the box?",
    "Are all objects next to the plate?",
    "What can I throw?",
    "Can I knock down the cup?",
]


@pytest.fixture(scope="module")
def scene() -> tuple[Model, SceneInterpretation]:
    return small_scene()


@pytest.mark.parametrize("text", QUESTIONS)
def test_answers_agree_with_the_brute_force_oracle(scene: tuple[Model, SceneInterpretation], text: str) -> None:
    model, interp = scene
    question = parse_question(text)
    answer = answer_question(interp, question, model)
    expected = oracle_answer(interp, question)
    assert set(answer.objects) == expected
    if question.kind is AnswerKind.COUNT:
        assert answer.value == len(expected) and answer.to_json_dict()["value"] == len(expected)
        assert 0.0 <= answer.belief <= 1.0  # type: ignore[operator]
    elif question.kind is AnswerKind.YES_NO and question.every:
        named = {o for o in interp.object_ids if question.subject.noun in (None, interp.object(o).noun)}
        want = bool(named) and named <= expected
        assert answer.value is want and answer.to_json_dict()["value"] is want
    elif question.kind is AnswerKind.YES_NO:
        want = len(expected) >= 1 if question.count is None else len(expected) == question.count
        assert answer.value is want
        assert answer.to_json_dict()["value"] is want and 0.0 <= answer.belief <= 1.0  # type: ignore[operator]
    else:
        assert answer.value == tuple(sorted(expected))


def test_the_scene_has_what_the_oracle_checks(scene: tuple[Model, SceneInterpretation]) -> None:
    """The oracle's answers are not trivially empty: the scene holds the relations and filters asked about."""
    _, interp = scene
    got = {t: oracle_answer(interp, parse_question(t)) for t in QUESTIONS}
    assert got["What is on the box?"] == {100}
    assert got["What is next to the plate?"] == {100, 101, 102, 104}
    assert got["the soft ball next to the plate"] == {104}
    assert got["Show me the hard balls."] == {102}
    assert got["Which objects can be knocked down?"] == {100}
    assert got["Which objects can be thrown?"] == {102, 104}
    # "every": one question each way, so the universal check is exercised both ways
    balls = {o for o in interp.object_ids if interp.object(o).noun == "ball"}
    assert len(balls) >= 2 and balls <= got["Are all the balls round?"]
    assert not balls <= got["Are all the balls soft?"]


@pytest.mark.parametrize("text", ["How many balls are there?", "How many objects are next to the plate?"])
def test_count_belief_is_the_probability_of_exactly_that_many(
    scene: tuple[Model, SceneInterpretation], text: str
) -> None:
    model, interp = scene
    answer = answer_question(interp, parse_question(text), model)
    assert answer.belief == pytest.approx(exactly(list(answer.beliefs.values()), len(answer.objects)), abs=1e-9)
    assert answer.describe(interp.nouns).startswith(f"{len(answer.objects)} (belief ")


def test_every_belief_is_the_product_over_the_named_objects(scene: tuple[Model, SceneInterpretation]) -> None:
    model, interp = scene
    answer = answer_question(interp, parse_question("Are all the balls round?"), model)
    balls = [o for o in interp.object_ids if interp.object(o).noun == "ball"]
    assert answer.belief == pytest.approx(float(np.prod([answer.beliefs[o] for o in balls])), abs=1e-12)
    none = answer_question(interp, parse_question("Are all the cylinders round?"), model)
    assert none.value is False and none.belief == 0.0  # no cylinder in the scene: not "yes" by default


@pytest.mark.parametrize(
    ("text", "count"), [("Are there two balls?", 2), ("Are there two soft balls?", 2), ("Is there a ball?", None)]
)
def test_yes_no_belief_is_the_probability_of_the_count(
    scene: tuple[Model, SceneInterpretation], text: str, count: int | None
) -> None:
    model, interp = scene
    question = parse_question(text)
    beliefs = []
    for o in interp.object_ids:
        concepts = oracle_concepts(interp, o)
        p = interp.object(o).noun_beliefs[str(question.subject.noun)]
        beliefs.append(p * float(np.prod([concepts[a] for a in question.subject.adjectives])))
    assert answer_question(interp, question, model).belief == pytest.approx(exactly(beliefs, count), abs=1e-9)


def test_yes_no_belief_of_a_relation_reads_the_relation_beliefs(scene: tuple[Model, SceneInterpretation]) -> None:
    model, interp = scene
    ids = interp.object_ids
    for rel, phrase in (("on", "on"), ("left", "to the left of"), ("behind", "behind")):
        best = [max(interp.belief(a, rel, b) for b in ids if b != a) for a in ids]
        answer = answer_question(interp, parse_question(f"Is there anything {phrase} another object?"), model)
        kept = [p for p in best if p >= QueryEngine().prune]  # pairs below ``prune`` are not scored
        assert answer.belief == pytest.approx(exactly(kept, None), abs=1e-9)


def test_verb_beliefs_come_from_the_web_noun_verb_knowledge(scene: tuple[Model, SceneInterpretation]) -> None:
    model, interp = scene
    got = object_concept_beliefs(interp, model.web)
    for o, beliefs in zip(interp.object_ids, got, strict=True):
        for concept, p in oracle_concepts(interp, o).items():
            assert beliefs[concept] == pytest.approx(p, abs=1e-12)
    with pytest.raises(InputError, match="needs the model's concept web"):
        answer_question(interp, parse_question("Which objects can be thrown?"))


def test_the_web_s_per_object_verb_beliefs_win_over_the_noun_verb_fallback(
    scene: tuple[Model, SceneInterpretation],
) -> None:
    model, interp = scene
    ids = interp.object_ids
    knockable = {ids[0], ids[2]}  # per-object beliefs that no noun -> verb reading would give
    readings = tuple(
        dataclasses.replace(
            o,
            verb_beliefs=MappingProxyType({v: (0.9 if o.id in knockable else 0.1) for v in VOC.verbs}),
        )
        for o in interp.objects
    )
    with_verbs = dataclasses.replace(interp, objects=readings)
    got = object_concept_beliefs(with_verbs, model.web)
    assert [b["knock_down"] for b in got] == [0.9 if o in knockable else 0.1 for o in ids]
    answer = answer_question(with_verbs, parse_question("Which objects can be knocked down?"), model)
    assert set(answer.objects) == knockable


def test_json_answer_format(scene: tuple[Model, SceneInterpretation]) -> None:
    model, interp = scene
    yes = answer_question(interp, parse_question("Is the cup on the box?"), model).to_json_dict()
    assert yes["kind"] == "yes_no" and yes["value"] is True and yes["objects"] == [100]
    assert yes["matches"][0] | {"belief": 0} == {"first": 100, "relation": "on", "second": 101, "belief": 0}
    objs = answer_question(interp, parse_question("What is next to the plate?"), model).to_json_dict()
    assert objs["kind"] == "objects" and objs["value"] == [100, 101, 102, 104] and "belief" not in objs


def test_no_bp_rerun_per_pair(scene: tuple[Model, SceneInterpretation]) -> None:
    """The default engine reads the scene run's clique beliefs: asking leaves the rerun cache empty."""
    model, interp = scene
    engine = QueryEngine(conditioning="clique")  # the design's spelling of the default
    assert engine.conditioning == "cliques"
    for text in QUESTIONS:
        answer_question(interp, parse_question(text), model, engine)
    assert interp.conditioned == {}


# ------------------------------------------------------------------------------------ Table V regression


def table_v_patterns() -> list[WebQuery]:
    out = []
    for rel in VOC.spatial_relations:
        for a in NOUNS:
            out += [WebQuery(None, rel, a), WebQuery(a, rel, None, "second"), WebQuery(a, rel, None)]
            out += [WebQuery(a, rel, b) for b in NOUNS]
    return out


def test_table_v_forms_answer_as_the_engine(scene: tuple[Model, SceneInterpretation]) -> None:
    model, interp = scene
    engine = QueryEngine()
    for wq in table_v_patterns():
        text = dataset_query_text(QueryForm(wq.form), wq.first, wq.relation, wq.second)
        question = parse_question(text)
        assert table_v_pattern(question) == wq
        old, new = engine.answer(interp, wq, model.mrf), answer_question(interp, question, model, engine)
        assert new.objects == old.objects, text
        assert dict(new.beliefs) == pytest.approx(dict(old.beliefs), abs=1e-12)


DATA = default_dataset_dir()


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated")
def test_committed_queries_answer_as_before() -> None:
    """Every committed Table V query, read by the grammar, gets the answer the engine gives its stored pattern."""
    from semantic_map.tabletop_data import load_tabletop_dataset

    ds = load_tabletop_dataset(DATA)
    model = TabletopWebModel.from_dataset(ds)
    by_scene: dict[str, list] = {}
    for q in ds.queries:
        by_scene.setdefault(q.scene, []).append(q)
    checked = 0
    for s in ds.scenes[:6]:
        interp = model.interpret(s)
        for q in by_scene.get(s.id, []):
            wq = WebQuery(q.first, q.relation, q.second, q.asked)
            question = parse_question(q.text)
            assert table_v_pattern(question) == wq, q.text
            old = QueryEngine().answer(interp, wq, model.mrf)
            assert answer_question(interp, question, model).objects == old.objects, q.text
            checked += 1
    assert checked >= 100
