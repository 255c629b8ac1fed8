"""The option of folding the noun-relation cliques into the relation unaries (HybridMRF nouns_from_relations=False):
a relation is corrected by the nouns, a noun is never renamed by a relation."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from test_web_scene_model import NOUNS, set_rel, synthetic_web, unaries

from semantic_map.web.interpret import read_interpretation
from semantic_map.web.scene_model import HybridMRF


def _decide(mrf: HybridMRF, u: object, web: object) -> tuple[str, str, str]:
    sg = mrf.build(u, web)  # type: ignore[arg-type]
    it = read_interpretation(sg, mrf.run(sg))
    assert it.converged
    return it.object(100).noun, it.object(101).noun, it.value(100, "vertical", 101)


def test_a_ball_seen_under_a_cup_keeps_its_name() -> None:
    """A ball (P = 0.8) seen carrying a cup with probability 0.97 (a ball dropped into a cup): joined in BP,
    "a ball carries nothing" renames the ball; folded, the ball stays a ball and the stack is doubted."""
    web = synthetic_web()
    u = unaries(["ball", "cup"], strength=3.0)
    set_rel(u, 0, 1, "vertical", (0.015, 0.97, 0.015))  # "ball below cup"
    alone = _decide(HybridMRF(use_web=False), u, None)
    assert alone == ("ball", "cup", "below")
    joint = _decide(HybridMRF(), u, web)
    assert joint[0] != "ball"  # the default hybrid MRF: the relation renames the noun
    folded = _decide(HybridMRF(nouns_from_relations=False), u, web)
    assert folded[:2] == ("ball", "cup")
    sg = HybridMRF(nouns_from_relations=False).build(u, web)
    res = HybridMRF(nouns_from_relations=False).run(sg)
    var, state = sg.relation_slot(0, 1, "below")
    assert np.exp(res.log_beliefs[var, state]) < 0.97  # the web lowers the impossible relation


@pytest.mark.parametrize("clique", ["pair", "triple"])
def test_folded_unary_is_the_expected_clique_under_the_noun_probabilities(clique: str) -> None:
    web = synthetic_web()
    rng = np.random.default_rng(3)
    u = unaries(["ball", "box", "cup"])
    u.noun[:] = rng.normal(0.0, 2.0, u.noun.shape)
    for axis in u.relation:
        u.relation[axis][:] = rng.normal(0.0, 1.0, u.relation[axis].shape)
    w = 0.7
    mrf = HybridMRF(relation_clique=clique, relation_weight=w)
    folded = mrf.fold_relation_cliques(u, web)
    p = np.exp(u.noun) / np.exp(u.noun).sum(axis=1, keepdims=True)
    tables = web.clique_tables()
    for axis, (i, j, r) in itertools.product(u.relation, itertools.product(range(3), range(3), range(3))):
        if clique == "pair":
            first, second = tables.relation_pair[axis]
            extra = np.log(sum(p[i, a] * np.exp(w * first[a, r]) for a in range(len(NOUNS))))
            extra += np.log(sum(p[j, b] * np.exp(w * second[r, b]) for b in range(len(NOUNS))))
        else:
            t = tables.relation_triple[axis]
            extra = np.log(
                sum(p[i, a] * p[j, b] * np.exp(w * t[a, r, b]) for a in range(len(NOUNS)) for b in range(len(NOUNS)))
            )
        assert folded[axis][i, j, r] == pytest.approx(u.relation[axis][i, j, r] + extra, abs=1e-10)


def test_folding_leaves_no_noun_relation_factor_so_nouns_follow_their_own_cliques() -> None:
    """With only relation evidence differing, the nouns decided by the folded web are those of the same web
    with no relation at all."""
    web = synthetic_web()
    u = unaries(["ball", "plate", "cup"], strength=1.0)
    set_rel(u, 0, 1, "vertical", (0.01, 0.98, 0.01))
    set_rel(u, 1, 2, "vertical", (0.01, 0.98, 0.01))
    plain = unaries(["ball", "plate", "cup"], strength=1.0)
    mrf = HybridMRF(nouns_from_relations=False)
    a, b = mrf.build(u, web), mrf.build(plain, web)
    ra, rb = mrf.run(a), mrf.run(b)
    np.testing.assert_allclose(ra.log_beliefs[a.noun_var], rb.log_beliefs[b.noun_var], atol=1e-6)
