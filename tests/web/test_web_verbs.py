"""Verbs from effects, the cliques of the larger dataset, and the web drawn as inference uses it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.tabletop_data import load_tabletop_dataset
from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web import TabletopWebModel
from semantic_map.web.evidence import SceneEvidence
from semantic_map.web.training_labels import AXES
from semantic_map.web.verb_effects import VerbEffectRule, active_verbs

VOC = load_tabletop_vocabulary()
ROOT = Path(__file__).resolve().parents[2] / "datasets"
LARGE = ROOT / "tabletop_large"
SMALL = ROOT / "tabletop"
needs_large = pytest.mark.skipif(not (LARGE / "manifest.json").exists(), reason="datasets/tabletop_large missing")
H = VOC.entity_blocks["dimensions_whd"][0] + 1  # the height dimension of an effect vector


def _effect(dx: float = 0.0, dy: float = 0.0, dh: float = 0.0) -> np.ndarray:
    e = np.zeros(VOC.effect_length)
    e[0], e[1], e[H] = dx, dy, dh
    return e


def test_the_rule_reads_each_verbs_effect() -> None:
    rule = VerbEffectRule()
    tipped = _effect(dx=0.04, dh=-0.06)  # a cup knocked down: it lies on its side now
    rolled = _effect(dx=0.15)  # a ball knocked down rolls away upright: not knocked down
    slid_left = _effect(dy=0.09)
    still = _effect(dx=0.003)
    assert rule.active("knock_down", tipped) and not rule.active("knock_down", rolled)
    assert rule.active("push_left", slid_left) and rule.active("move_left", slid_left)
    assert not rule.active("push_right", slid_left) and not rule.active("push_left", _effect(dy=0.09, dh=-0.05))
    assert rule.active("throw", rolled) and not rule.active("throw", tipped)
    assert all(rule.active(v, still) for v in ("grasp", "drop", "shake"))
    assert not rule.active("grasp", slid_left)
    effects = {v: still for v in VOC.verbs} | {"knock_down": tipped}
    assert "knock_down" in active_verbs(effects) and "push_left" not in active_verbs(effects)
    with pytest.raises(InputError, match="66 numbers"):
        rule.membership(np.zeros((1, 5)))
    with pytest.raises(InputError, match="must be positive"):
        VerbEffectRule(moved_min_m=0.0)


@pytest.fixture(scope="module")
def large() -> TabletopWebModel:
    if not (LARGE / "manifest.json").exists():
        pytest.skip("datasets/tabletop_large missing")
    return TabletopWebModel.from_dataset(load_tabletop_dataset(LARGE))


def _member_means(model: TabletopWebModel, verb: str) -> tuple[np.ndarray, np.ndarray]:
    """Hand-made effects near and far from the verb's prototype: the mean effect of the training applications of
    its behaviour that had its effect, and of those that did not."""
    ds = load_tabletop_dataset(LARGE)
    rule = model.detectors.verb_rule
    train = [o for o in ds.objects if o.split == "train"]
    yes = [np.asarray(o.effects[verb]) for o in train if rule.active(verb, o.effects[verb])]
    no = [np.asarray(o.effects[verb]) for o in train if not rule.active(verb, o.effects[verb])]
    return np.mean(yes, axis=0), np.mean(no, axis=0)


@needs_large
def test_a_verb_is_active_where_the_effect_lies_near_its_prototype(large: TabletopWebModel) -> None:
    near, far = _member_means(large, "knock_down")
    det = large.detectors.verbs_
    k = det.concepts_.index("knock_down")
    d = det.distances(np.stack([near, far]))[:, k]
    assert d[0] < d[1]
    p = np.exp(det.log_proba(np.stack([near, far]))[0][:, k])
    assert p[0] > 0.5 > p[1]
    # through the scene: the same object, knocked down, tipped or not
    scene = load_tabletop_dataset(SMALL).scenes[0]
    oid = scene.objects[0].id
    seen = {}
    for name, effect in (("near", near), ("far", far)):
        ev = SceneEvidence.from_scene(scene, effects={oid: {"knock_down": effect}})
        interp = large.interpret(ev)
        assert interp.object(oid).applied == ("knock_down",)
        seen[name] = interp.verb_beliefs[oid]["knock_down"]
    assert seen["near"] > 0.5 > seen["far"]
    with pytest.raises(InputError, match="unknown verb"):
        SceneEvidence.from_scene(scene, effects={oid: {"roll": near}})


@needs_large
def test_without_an_action_verbs_follow_nouns_and_adjectives(large: TabletopWebModel) -> None:
    ds = load_tabletop_dataset(SMALL)
    beliefs: dict[str, list[float]] = {}
    for scene in ds.scenes[:5]:
        interp = large.interpret(scene)
        for o in scene.objects:
            assert set(interp.verb_beliefs[o.id]) == set(VOC.verbs)
            assert interp.adjective_beliefs[o.id]["tall"] + interp.adjective_beliefs[o.id]["short"] == pytest.approx(1)
            beliefs.setdefault(interp.object(o.id).noun, []).append(interp.verb_beliefs[o.id]["knock_down"])
    # cylinders tip when knocked, plates never: the web says so from what the object is
    assert min(beliefs["cylinder"]) > max(beliefs["plate"])
    assert max(beliefs["plate"]) < 0.5


@needs_large
def test_every_kind_of_clique_survives_the_significance_test_on_the_larger_data(large: TabletopWebModel) -> None:
    counts = large.web.clique_counts()
    assert set(counts) == {"noun_adjective", "noun_verb", "adjective_verb", "noun_relation", "relation_relation"}
    assert all(n > 0 for n in counts.values()), counts
    small = TabletopWebModel.from_dataset(load_tabletop_dataset(SMALL)).web.clique_counts()
    assert small["noun_adjective"] == 0 < counts["noun_adjective"]  # 45 training objects are too few


_RANK = {"noun": 0, "adjective": 1, "verb": 2, "relation": 3}
_KINDS = {("noun", "verb"): "noun-verb", ("adjective", "verb"): "adjective-verb"}


def _factor_edges(model: TabletopWebModel, scene: object) -> dict[tuple[str, str, str], tuple[float, ...]]:
    """The concept pairs (source, target, kind) and their log-potentials read off the factors of a scene's graph."""
    sg = model.mrf.build(model.unaries(scene), model.web)
    kind: dict[int, tuple[str, int, int]] = {}  # variable -> (family, object or (i, j), index)
    for i, v in enumerate(sg.noun_var):
        kind[int(v)] = ("noun", i, 0)
    for (i, k), v in np.ndenumerate(sg.adjective_var):
        kind[int(v)] = ("adjective", i, k)
    for (i, k), v in np.ndenumerate(sg.verb_var):
        kind[int(v)] = ("verb", i, k)
    axes = list(AXES)
    for a, axis in enumerate(axes):
        for (i, j), v in np.ndenumerate(sg.relation_var[axis]):
            if v >= 0:
                kind[int(v)] = ("relation", i * 1000 + j, a)
    out: dict[tuple[str, str, str], tuple[float, ...]] = {}
    for group in sg.graph.groups:
        for f in range(group.n_factors):
            fam = [kind[int(v)] for v in group.variables[f]]
            table = group.tables[f]
            if len(fam) == 3:  # the (vertical, lateral, depth) clique of a pair: stacked and beside exclude
                for idx in zip(*np.nonzero(table), strict=True):
                    live = sorted((axes[fam[a][2]], s) for a, s in enumerate(idx) if s < 2)
                    if len(live) == 2 and any(ax == "vertical" for ax, _ in live):
                        (ha, hs), (va, vs) = live if live[1][0] == "vertical" else live[::-1]
                        out[(AXES[va][vs], AXES[ha][hs], "relation-relation")] = (float(table[idx]),)
                continue
            if _RANK[fam[0][0]] > _RANK[fam[1][0]]:
                fam, table = fam[::-1], table.T
            (fa, ia, ka), (fb, ib, kb) = fam
            for sa, sb in zip(*np.nonzero(table), strict=True):
                if fb == "relation":  # (noun, relation): the noun's object is the pair's first or second
                    if sb == 2:
                        continue
                    rel, noun = AXES[axes[kb]][sb], VOC.nouns[sa]
                    key = (noun, rel, "first-noun") if ia == ib // 1000 else (rel, noun, "second-noun")
                    out[key] = (float(table[sa, sb]),)
                elif fb == "verb":  # one clique over both states of the verb
                    a = VOC.nouns[sa] if fa == "noun" else VOC.adjective_pairs[ka][sa]
                    out[(a, VOC.verbs[kb], _KINDS[(fa, fb)])] = (float(table[sa, 0]), float(table[sa, 1]))
                else:
                    out[(VOC.nouns[sa], VOC.adjective_pairs[kb][sb], "noun-adjective")] = (float(table[sa, sb]),)
    return out


@needs_large
def test_to_networkx_draws_the_cliques_inference_uses(large: TabletopWebModel) -> None:
    ds = load_tabletop_dataset(SMALL)
    scene = ds.scenes[3]
    # every behaviour applied to one object (the effects its training twin had), so every verb clique is a factor;
    # every noun clique table is instantiated whole in a scene of two objects or more
    twin = next(o for o in ds.objects if o.split == "train")
    ev = SceneEvidence.from_scene(scene, effects={scene.objects[0].id: dict(twin.effects)})
    used = _factor_edges(large, ev)
    drawn = {}
    for s, t, d in large.web.to_networkx().edges(data=True):
        values = (d["pmi"], d["pmi_inactive"]) if "pmi_inactive" in d else (d["pmi"],)
        if d["directed"] or (t, s, d["kind"]) not in drawn:
            drawn[(s, t, d["kind"])] = values
    assert set(used) == set(drawn)
    for k, v in used.items():
        assert drawn[k] == pytest.approx(v), k
    assert {k[2] for k in used} == {
        "noun-adjective", "noun-verb", "adjective-verb", "first-noun", "second-noun", "relation-relation"
    }  # fmt: skip
