"""End to end on a small synthetic dataset (records of semantic_map.tabletop_data): training, interpretation,
the protocol's metric definitions and the JSON report. The numbers here say nothing about the real data."""

from __future__ import annotations

import itertools
from types import MappingProxyType

import numpy as np
import pytest

from semantic_map.tabletop_data import (
    AXIS_RELATIONS,
    NEITHER,
    Axis,
    Formation,
    Query,
    QueryForm,
    Scene,
    SceneObject,
    ScenePair,
    TabletopObject,
    adjective_key,
    answer_pattern,
    query_text,
)
from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web import AXES, QueryEngine, TabletopWebModel, evaluate_tabletop, reverse_spatial

VOC = load_tabletop_vocabulary()
MARGIN = 0.04


def _labels(rng: np.random.Generator, noun: str) -> dict[str, str]:
    round_nouns = {"ball", "cylinder", "cup", "plate"}
    out = {}
    for pair in VOC.adjective_pairs:
        if pair == ("round", "edgy"):
            out[adjective_key(pair)] = "round" if noun in round_nouns else "edgy"
        else:
            out[adjective_key(pair)] = pair[int(rng.integers(0, 2))]
    return out


def _entity(
    rng: np.random.Generator, noun: str, adjectives: dict[str, str], templates: dict[str, np.ndarray]
) -> np.ndarray:
    e = templates[noun].copy()
    for a in adjectives.values():
        e += templates[a]
    return e + rng.normal(0, 0.03, size=91)


def _spatial(pos_a: np.ndarray, pos_b: np.ndarray, ea: np.ndarray, eb: np.ndarray) -> np.ndarray:
    return np.concatenate([pos_a - pos_b, ea[:66], eb[:66]])


def _truth(pos_a: np.ndarray, pos_b: np.ndarray, stacked: bool) -> dict[Axis, str]:
    d = pos_a - pos_b
    if stacked:
        return {Axis.VERTICAL: "on" if d[2] > 0 else "below", Axis.LATERAL: NEITHER, Axis.DEPTH: NEITHER}
    lat = "left" if d[1] > MARGIN else "right" if d[1] < -MARGIN else NEITHER
    dep = "in_front_of" if d[0] < -MARGIN else "behind" if d[0] > MARGIN else NEITHER
    return {Axis.VERTICAL: NEITHER, Axis.LATERAL: lat, Axis.DEPTH: dep}


@pytest.fixture(scope="module")
def synthetic() -> tuple[TabletopWebModel, tuple[Scene, ...], tuple[Query, ...]]:
    rng = np.random.default_rng(0)
    names = list(VOC.nouns) + [a for p in VOC.adjective_pairs for a in p]
    templates = {n: np.zeros(91) for n in names}
    for k, n in enumerate(names):
        templates[n][6 + (k * 4) % 80 : 6 + (k * 4) % 80 + 4] = 0.8  # a distinct block per concept
    objects = []
    for k in range(60):
        noun = VOC.nouns[k % 6]
        adj = _labels(rng, noun)
        effects = {v: rng.normal(0, 0.05, size=66) + (np.arange(66) == j) for j, v in enumerate(VOC.verbs)}
        objects.append(
            TabletopObject(
                k,
                noun,
                MappingProxyType(adj),
                "train" if k < 45 else "test",
                _entity(rng, noun, adj, templates),
                MappingProxyType(effects),
            )
        )
    train = objects[:45]
    formations = []
    for k in range(300):
        a, b = train[int(rng.integers(0, 45))], train[int(rng.integers(0, 45))]
        rel = VOC.spatial_relations[k % 6]
        if rel in ("on", "below") and (a if rel == "below" else b).noun == "ball":
            continue  # nothing stays on a ball
        sign = 1.0 if rel in ("on", "left", "behind") else -1.0
        if rel in ("on", "below"):
            d = np.array([0.0, 0.0, 0.08 * sign]) + rng.normal(0, 0.01, size=3)
        elif rel in ("left", "right"):
            d = np.array([rng.uniform(-0.25, 0.25), sign * rng.uniform(0.1, 0.3), rng.uniform(-0.1, 0.1)])
        else:
            d = np.array([sign * rng.uniform(0.1, 0.3), rng.uniform(-0.25, 0.25), rng.uniform(-0.1, 0.1)])
        truth = _truth(d, np.zeros(3), rel in ("on", "below"))
        formations.append(Formation(a.id, b.id, rel, _spatial(d, np.zeros(3), a.entity, b.entity), truth))
    test = objects[45:]
    scenes, queries = [], []
    for s in range(4):
        picks = [test[int(i)] for i in rng.choice(15, size=4, replace=False)]
        pos = {o.id: np.array([0.4 + 0.2 * (k // 2), 0.2 * (k % 2) - 0.1, 0.05]) for k, o in enumerate(picks)}
        stack = picks[0].noun != "ball" and picks[1].noun != "ball"
        if stack:  # object 1 stands on object 0
            pos[picks[1].id] = pos[picks[0].id] + np.array([0.0, 0.0, 0.08])
        sobjs = tuple(
            SceneObject(o.id, o.noun, o.adjectives, tuple(pos[o.id]), np.concatenate([pos[o.id], o.entity[3:]]))
            for o in picks
        )
        pairs = []
        for a, b in itertools.combinations(sobjs, 2):
            pa, pb = np.array(a.position), np.array(b.position)
            f = _spatial(pa, pb, a.entity, b.entity)
            st = stack and {a.id, b.id} == {picks[0].id, picks[1].id}
            pairs.append(ScenePair(a.id, b.id, MappingProxyType(_truth(pa, pb, st)), f, reverse_spatial(f)))
        scene = Scene(f"s{s}", s == 0, s, sobjs, tuple(pairs))
        scenes.append(scene)
        for k, (first, rel, second) in enumerate(
            [(None, "right", picks[2].noun), (picks[1].noun, "on", None), ("ball", "behind", "box")]
        ):
            form = (
                QueryForm.OBJECTS_REL_NOUN
                if first is None
                else QueryForm.NOUN_REL_ANOTHER
                if second is None
                else QueryForm.NOUN_REL_NOUN
            )
            ans = answer_pattern(scene.nouns, scene.holds, first, rel, second, "first")
            queries.append(
                Query(
                    f"s{s}/q{k}", scene.id, query_text(form, first, rel, second), form, first, rel, second, "first", ans
                )
            )
    model = TabletopWebModel().fit(objects, formations)
    return model, tuple(scenes), tuple(queries)


def test_rates_follow_the_definitions(synthetic: tuple[TabletopWebModel, tuple[Scene, ...], tuple[Query, ...]]) -> None:
    model, scenes, queries = synthetic
    report = evaluate_tabletop(model, scenes, queries, show_progress=False)
    for use_web, rates in ((True, report.web), (False, report.prototypes_only)):
        nouns_ok = rel_ok = n_obj = n_rel = q_ok = 0
        for scene in scenes:
            interp = model.interpret(scene, use_web=use_web)
            for o in scene.objects:
                n_obj += 1
                nouns_ok += interp.object(o.id).noun == o.noun
            for p in scene.pairs:
                for axis in Axis:  # every unordered pair x 3 axes, "neither" included
                    n_rel += 1
                    rel_ok += interp.value(p.first, axis.value, p.second) == p.axes[axis]
            for q in (q for q in queries if q.scene == scene.id):
                ans = QueryEngine().answer(interp, _web_query(q), model.mrf_for(use_web))
                q_ok += set(ans.objects) == set(q.answer)
        assert rates.noun_rate == pytest.approx(nouns_ok / n_obj)
        assert rates.relation_rate == pytest.approx(rel_ok / n_rel)
        assert rates.query_accuracy == pytest.approx(q_ok / len(queries))
    assert report.pairs == sum(len(s.pairs) for s in scenes) and report.web.relation_decisions == 3 * report.pairs
    # the synthetic concepts are well separated: the model must find nearly all of them
    assert report.web.noun_rate > 0.9 and report.web.relation_rate > 0.9


def _web_query(q: Query):  # type: ignore[no-untyped-def]
    from semantic_map.web import WebQuery

    return WebQuery(q.first, q.relation, q.second, q.asked)


def test_negatives_count_in_the_relation_rate(
    synthetic: tuple[TabletopWebModel, tuple[Scene, ...], tuple[Query, ...]],
) -> None:
    """A scene whose every truth is "neither" but where the model decides relations scores below 100 %."""
    model, scenes, _ = synthetic
    scene = scenes[1]
    flipped = tuple(
        ScenePair(p.first, p.second, MappingProxyType({a: NEITHER for a in Axis}), p.features, p.features_reversed)
        for p in scene.pairs
    )
    fake = Scene("all_neither", False, 0, scene.objects, flipped)
    report = evaluate_tabletop(model, [fake], [], show_progress=False)
    interp = model.interpret(fake)
    decided = sum(r.value != NEITHER for r in interp.relations)
    assert decided > 0
    assert report.web.relation_correct == 3 * len(flipped) - decided


def test_json_report_has_the_contract_keys(
    synthetic: tuple[TabletopWebModel, tuple[Scene, ...], tuple[Query, ...]],
) -> None:
    model, scenes, queries = synthetic
    doc = evaluate_tabletop(model, scenes[:2], queries, show_progress=False).to_json_dict()
    for key in ("noun_rate", "relation_rate", "query_accuracy", "prototypes_only", "scenes", "relations", "queries"):
        assert key in doc
    assert set(doc["prototypes_only"]) == {"noun_rate", "relation_rate", "query_accuracy"}
    assert doc["scenes"] == 2 and doc["queries"] == sum(q.scene in {"s0", "s1"} for q in queries)
    assert doc["paper"] == {"noun_rate": 0.952, "relation_rate": 0.918, "query_accuracy": 0.96}


def test_interpretation_is_deterministic(
    synthetic: tuple[TabletopWebModel, tuple[Scene, ...], tuple[Query, ...]],
) -> None:
    model, scenes, _ = synthetic
    a, b = model.interpret(scenes[0]), model.interpret(scenes[0])
    np.testing.assert_array_equal(a.result.log_beliefs, b.result.log_beliefs)
    assert set(AXES) == {ax.value for ax in AXIS_RELATIONS}
