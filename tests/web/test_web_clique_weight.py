"""The noun-adjective clique weight: the exact sub-web posterior against enumeration, the fit on readings whose
adjectives add evidence and on readings whose adjectives only repeat the noun's, the MRF's use of the weight."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.special import log_softmax
from test_web_scene_model import NOUNS, VOC, synthetic_web

from semantic_map.errors import InputError
from semantic_map.web.clique_weight import clique_log_loss, fit_clique_weight, sub_web_noun_log_posterior
from semantic_map.web.evidence import SceneUnaries
from semantic_map.web.interpret import read_interpretation
from semantic_map.web.scene_model import HybridMRF
from semantic_map.web.training_labels import AXES


def _random_inputs(rng: np.random.Generator, n: int, nouns: int, pairs: int) -> tuple[np.ndarray, ...]:
    u = log_softmax(rng.normal(size=(n, nouns)), axis=1)
    v = np.concatenate([log_softmax(rng.normal(size=(n, 2)), axis=1) for _ in range(pairs)], axis=1)
    t = rng.normal(scale=2.0, size=(pairs, nouns, 2))
    return u, v, t


@pytest.mark.parametrize("weight", [0.0, 0.37, 1.0, 1.8])
def test_the_posterior_is_the_enumerated_one(weight: float) -> None:
    rng = np.random.default_rng(7)
    u, v, t = _random_inputs(rng, 5, 4, 3)
    got = sub_web_noun_log_posterior(u, v, t, weight)
    for i in range(len(u)):
        joint = np.zeros(4)
        for states in itertools.product((0, 1), repeat=3):  # every assignment of the three adjective pairs
            for n in range(4):
                joint[n] += np.exp(u[i, n] + sum(v[i, 2 * k + a] + weight * t[k, n, a] for k, a in enumerate(states)))
        assert np.allclose(np.exp(got[i]), joint / joint.sum(), atol=1e-12)


def test_weight_zero_leaves_the_noun_readings() -> None:
    u, v, t = _random_inputs(np.random.default_rng(3), 6, 6, 5)
    assert np.allclose(sub_web_noun_log_posterior(u, v, t, 0.0), u)


def _readings(double_counted: bool, n: int = 3000, seed: int = 11) -> tuple[np.ndarray, ...]:
    """Nouns drawn uniformly, adjectives from P(a | noun); the cliques are the pointwise mutual information
    log P(a | n) - log P(a). The noun reading is the posterior of a noisy 1-D feature. The adjective readings
    are either the posterior of a separate noisy observation of the true adjective (new evidence: the exact
    posterior is the sub-web's at weight 1) or the adjective's probability given the noun reading itself (the
    same evidence read again: the exact posterior is the noun reading, weight 0)."""
    rng = np.random.default_rng(seed)
    nouns, pairs = 3, 2
    p_a = np.array([[[0.9, 0.1], [0.2, 0.8], [0.5, 0.5]], [[0.3, 0.7], [0.85, 0.15], [0.1, 0.9]]])  # (pairs, n, 2)
    tables = np.log(p_a) - np.log(p_a.mean(axis=1, keepdims=True))
    y = rng.integers(0, nouns, size=n)
    x = y + rng.normal(scale=0.6, size=n)
    u = log_softmax(-0.5 * ((x[:, None] - np.arange(nouns)[None]) / 0.6) ** 2, axis=1)
    v = np.empty((n, 2 * pairs))
    for k in range(pairs):
        if double_counted:
            q = np.exp(u) @ p_a[k]  # (n, 2)
        else:
            a = (rng.random(n) < p_a[k, y, 1]).astype(int)
            seen = np.where(rng.random(n) < 0.8, a, 1 - a)  # an adjective reading right 80 % of the time
            lik = np.where(seen[:, None] == np.arange(2)[None], 0.8, 0.2)
            q = lik * p_a[k].mean(axis=0)[None]
            q /= q.sum(axis=1, keepdims=True)
        v[:, 2 * k : 2 * k + 2] = np.log(q)
    return u, v, tables, y


def test_the_fit_finds_whole_cliques_where_the_adjectives_add_evidence() -> None:
    u, v, t, y = _readings(double_counted=False)
    w = fit_clique_weight(u, v, t, y)
    assert 0.8 < w < 1.25
    assert clique_log_loss(u, v, t, y, w) < clique_log_loss(u, v, t, y, 0.0)


def test_the_fit_drops_cliques_whose_adjectives_repeat_the_noun_reading() -> None:
    u, v, t, y = _readings(double_counted=True)
    w = fit_clique_weight(u, v, t, y)
    assert w < 0.2
    assert clique_log_loss(u, v, t, y, w) < clique_log_loss(u, v, t, y, 1.0)


def test_the_fit_is_the_least_loss_over_a_fine_grid() -> None:
    u, v, t, y = _readings(double_counted=False, n=500, seed=2)
    w = fit_clique_weight(u, v, t, y)
    fine = np.linspace(0.0, 2.0, 801)
    assert clique_log_loss(u, v, t, y, w) <= min(clique_log_loss(u, v, t, y, float(g)) for g in fine) + 1e-9
    assert fit_clique_weight(u, v, t, y) == w  # deterministic


def test_the_mrf_scales_the_noun_adjective_cliques_alone() -> None:
    """One object, no relations: loopy BP on the noun and its adjective pairs (a tree) is exact, so its noun
    beliefs are the sub-web posterior of the same unaries at the MRF's noun-adjective weight."""
    web = synthetic_web(significance_z=0.0)
    rng = np.random.default_rng(5)
    noun = rng.normal(size=(1, len(NOUNS)))
    adjective = rng.normal(size=(1, len(VOC.adjective_pairs), 2))
    relation = {axis: np.zeros((1, 1, 3)) for axis in AXES}
    u = SceneUnaries((7,), noun, adjective, relation)
    tables = np.stack([web.noun_adjective_table(k) for k in range(len(VOC.adjective_pairs))])
    seen = []
    for weight in (0.0, 0.25, 1.0):
        mrf = HybridMRF(noun_adjective_weight=weight, tol=1e-12, max_iter=200)
        sg = mrf.build(u, web)
        beliefs = read_interpretation(sg, mrf.run(sg)).object(7).noun_beliefs
        want = np.exp(
            sub_web_noun_log_posterior(
                log_softmax(noun, axis=1), log_softmax(adjective, axis=2).reshape(1, -1), tables, weight
            )[0]
        )
        assert np.allclose([beliefs[n] for n in NOUNS], want, atol=1e-8)
        seen.append(want)
    assert not np.allclose(seen[1], seen[2])  # the weight matters to this object


def test_bad_inputs_are_named() -> None:
    u, v, t = _random_inputs(np.random.default_rng(1), 4, 6, 5)
    y = np.array([0, 1, 2, 3])
    with pytest.raises(InputError, match="clique weight must be a finite number >= 0"):
        sub_web_noun_log_posterior(u, v, t, -0.1)
    with pytest.raises(InputError, match=r"adjective log-probabilities must be \(n, 2 x pairs\)"):
        sub_web_noun_log_posterior(u, v[:, :4], t, 1.0)
    with pytest.raises(InputError, match=r"clique tables must be \(pairs, 6, 2\)"):
        sub_web_noun_log_posterior(u, v, t[:, :3], 1.0)
    with pytest.raises(InputError, match="noun labels must be 4 class indices in"):
        fit_clique_weight(u, v, t, np.array([0, 1, 2, 6]))
    with pytest.raises(InputError, match="max_weight must be a finite number > 0"):
        fit_clique_weight(u, v, t, y, max_weight=0.0)
    with pytest.raises(InputError, match="must be finite"):
        fit_clique_weight(np.where(u > -1, np.nan, u), v, t, y)
    with pytest.raises(InputError, match="noun_adjective_weight must be a finite number >= 0"):
        HybridMRF(noun_adjective_weight=-1.0)
