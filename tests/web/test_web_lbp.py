"""Loopy BP against brute-force enumeration: exact on trees, close on small loopy graphs."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.web.factor_graph import FactorGraph
from semantic_map.web.lbp import LoopyBP, Method


def random_tree(seed: int, n: int, scale: float = 1.0, triple: bool = False) -> FactorGraph:
    rng = np.random.default_rng(seed)
    g = FactorGraph()
    cards = rng.integers(2, 5, size=n)
    for i, c in enumerate(cards):
        g.add_variable(f"x{i}", int(c), rng.normal(size=int(c)))
    i = 1
    while i < n:
        parent = int(rng.integers(0, i))
        if triple and i + 1 < n and rng.random() < 0.5:  # a ternary factor joining parent, i, i+1
            g.add_factor([i, parent, i + 1], scale * rng.normal(size=(cards[i], cards[parent], cards[i + 1])))
            i += 2
        else:
            g.add_factor([parent, i], scale * rng.normal(size=(cards[parent], cards[i])))
            i += 1
    return g


def random_loopy(seed: int, n: int, n_edges: int, scale: float) -> FactorGraph:
    rng = np.random.default_rng(seed)
    g = FactorGraph()
    for i in range(n):
        g.add_variable(f"x{i}", 2, rng.normal(size=2))
    pairs = list(itertools.combinations(range(n), 2))
    chosen = rng.choice(len(pairs), size=min(n_edges, len(pairs)), replace=False)
    for k in chosen:
        a, b = pairs[int(k)]
        g.add_factor([a, b], scale * rng.normal(size=(2, 2)))
    return g


def brute_pair(g: FactorGraph, factor: int) -> np.ndarray:
    """Exact joint marginal of a factor's variables, by enumeration."""
    cards = [v.cardinality for v in g.variables]
    vars_, _ = g.factor(factor)
    table = np.zeros([cards[v] for v in vars_])
    scores = []
    states = list(itertools.product(*[range(c) for c in cards]))
    for s in states:
        scores.append(g.log_score(s))
    p = np.exp(np.array(scores) - max(scores))
    p /= p.sum()
    for s, w in zip(states, p, strict=True):
        table[tuple(s[v] for v in vars_)] += w
    return table


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 7), triple=st.booleans())
def test_sum_product_exact_on_trees(seed: int, n: int, triple: bool) -> None:
    g = random_tree(seed, n, triple=triple)
    marg, _, _ = g.brute_force()
    res = LoopyBP(Method.SUM_PRODUCT, damping=0.0, tol=1e-10).run(g.compile())
    assert res.converged
    for v in range(n):
        np.testing.assert_allclose(res.marginal(v), marg[v], atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 7), triple=st.booleans())
def test_min_sum_exact_on_trees(seed: int, n: int, triple: bool) -> None:
    g = random_tree(seed, n, triple=triple)
    _, max_marg, best = g.brute_force()
    res = LoopyBP(Method.MIN_SUM, damping=0.0, tol=1e-10).run(g.compile())
    assert res.converged
    for v in range(n):
        np.testing.assert_allclose(res.marginal(v), max_marg[v], atol=1e-9)
    # the MAP of BP scores as well as the enumerated optimum (ties may pick another optimum)
    assert g.log_score(tuple(int(s) for s in res.map_assignment())) == pytest.approx(g.log_score(best), abs=1e-9)


@pytest.mark.parametrize("damping", [0.0, 0.5, 0.8])
def test_damping_reaches_the_same_fixed_point_on_a_tree(damping: float) -> None:
    g = random_tree(7, 6, triple=True)
    marg, _, _ = g.brute_force()
    res = LoopyBP(damping=damping, tol=1e-11, max_iter=2000).run(g.compile())
    assert res.converged
    for v in range(6):
        np.testing.assert_allclose(res.marginal(v), marg[v], atol=1e-8)


def test_factor_beliefs_exact_on_tree() -> None:
    g = random_tree(3, 6, triple=True)
    res = LoopyBP(damping=0.0, tol=1e-12).run(g.compile())
    for f in range(g.n_factors):
        np.testing.assert_allclose(res.factor_belief(f), brute_pair(g, f), atol=1e-9)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_close_on_small_loopy_graphs(seed: int) -> None:
    """Weakly coupled loopy graphs: LBP marginals within 0.05 of the exact ones."""
    g = random_loopy(seed, n=7, n_edges=11, scale=0.3)
    marg, _, _ = g.brute_force()
    res = LoopyBP(damping=0.5, tol=1e-9, max_iter=500).run(g.compile())
    assert res.converged
    err = max(float(np.abs(res.marginal(v) - marg[v]).max()) for v in range(7))
    assert err < 0.05


def test_loopy_errors_grow_with_coupling() -> None:
    """A sanity check that the loopy test is not vacuous: strong couplings move LBP off the exact answer."""
    errs = []
    for scale in (0.1, 3.0):
        worst = 0.0
        for seed in range(10):
            g = random_loopy(seed, n=6, n_edges=12, scale=scale)
            marg, _, _ = g.brute_force()
            res = LoopyBP(damping=0.5, tol=1e-9, max_iter=2000).run(g.compile())
            worst = max(worst, max(float(np.abs(res.marginal(v) - marg[v]).max()) for v in range(6)))
        errs.append(worst)
    assert errs[0] < 0.01 < errs[1]


def test_clamp_conditions_on_a_state() -> None:
    g = random_tree(11, 5)
    cg = g.compile()
    res = LoopyBP(damping=0.0, tol=1e-12).run(cg, clamps={0: 1})
    np.testing.assert_allclose(res.marginal(0), np.eye(g.variables[0].cardinality)[1])
    # oracle: condition by making state 1 of x0 the only possible one
    u = g.unary(0)
    u[:] = -np.inf
    u[1] = 0.0
    g.set_unary(0, u)
    marg, _, _ = g.brute_force()
    for v in range(5):
        np.testing.assert_allclose(res.marginal(v), marg[v], atol=1e-9)


def test_hard_zero_potentials_stay_impossible() -> None:
    g = FactorGraph()
    g.add_variable("a", 2)
    g.add_variable("b", 2)
    g.add_factor(["a", "b"], [[0.0, -np.inf], [-np.inf, 0.0]])  # a == b
    g.set_unary("a", [np.log(0.8), np.log(0.2)])
    res = LoopyBP(damping=0.3, tol=1e-12).run(g.compile())
    np.testing.assert_allclose(res.marginal("b"), [0.8, 0.2], atol=1e-9)
    np.testing.assert_allclose(res.factor_belief(0), [[0.8, 0.0], [0.0, 0.2]], atol=1e-9)


def test_iteration_cap_is_reported() -> None:
    g = random_loopy(1, n=6, n_edges=15, scale=4.0)
    res = LoopyBP(damping=0.0, tol=1e-14, max_iter=3).run(g.compile())
    assert res.iterations == 3
    assert not res.converged
    assert res.message_updates == 2 * 3 * g.compile().n_edges


def test_warm_start_converges_at_once() -> None:
    g = random_tree(5, 6)
    cg = g.compile()
    first = LoopyBP(damping=0.0, tol=1e-12).run(cg)
    again = LoopyBP(damping=0.0, tol=1e-12).run(cg, init=first.messages)
    assert again.converged and again.iterations == 1


def test_graph_without_factors_returns_unaries() -> None:
    g = FactorGraph()
    g.add_variable("a", 3, [0.0, np.log(2.0), np.log(5.0)])
    res = LoopyBP().run(g.compile())
    assert res.converged and res.iterations == 0
    np.testing.assert_allclose(res.marginal("a"), [1 / 8, 2 / 8, 5 / 8])


@pytest.mark.parametrize(
    ("kwargs", "word"), [({"damping": 1.0}, "damping"), ({"tol": 0.0}, "tol"), ({"max_iter": 0}, "max_iter")]
)
def test_bad_options_named(kwargs: dict[str, float], word: str) -> None:
    with pytest.raises(InputError, match=word):
        LoopyBP(**kwargs)  # type: ignore[arg-type]


def test_bad_graph_input_named() -> None:
    g = FactorGraph()
    g.add_variable("a", 2)
    with pytest.raises(InputError, match="exists already"):
        g.add_variable("a", 3)
    with pytest.raises(InputError, match="shape"):
        g.add_factor(["a"], np.zeros(3))
    with pytest.raises(InputError, match="unknown variable 'b'"):
        g.add_factor(["a", "b"], np.zeros((2, 2)))
    with pytest.raises(InputError, match="NaN"):
        g.set_unary("a", [0.0, np.nan])
    with pytest.raises(InputError, match="out of range"):
        g.compile().clamped_unary({0: 5})


# -- the fast engine against the plain reference engine (the engine before the state-major rewrite) ------


def random_mixed(seed: int, n: int, n_factors: int, scale: float, hard: bool = False) -> FactorGraph:
    """A small loopy graph of mixed cardinalities (2..6) with pairwise and ternary factors; ``hard`` puts
    impossible entries (-inf) into some tables."""
    rng = np.random.default_rng(seed)
    g = FactorGraph()
    cards = rng.integers(2, 7, size=n)
    for i, c in enumerate(cards):
        g.add_variable(f"x{i}", int(c), rng.normal(size=int(c)))
    for _ in range(n_factors):
        k = 2 if rng.random() < 0.7 else 3
        vs = rng.choice(n, size=k, replace=False)
        table = scale * rng.normal(size=tuple(int(cards[v]) for v in vs))
        if hard:
            table[rng.random(table.shape) < 0.2] = -np.inf
            table.flat[0] = 0.0  # keep one configuration possible
        g.add_factor([int(v) for v in vs], table)
    # a block of many factors of one shape, as the scene graphs have
    pairs = [(a, b) for a in range(n) for b in range(n) if a < b and cards[a] == 6 and cards[b] == 3]
    if pairs:
        g.add_factors(np.array(pairs[:4]), scale * rng.normal(size=(6, 3)))
    return g


@pytest.mark.parametrize("method", [Method.SUM_PRODUCT, Method.MIN_SUM])
@pytest.mark.parametrize("damping", [0.0, 0.5, 0.3])
@pytest.mark.parametrize("seed", range(6))
def test_engine_matches_the_reference_engine(seed: int, damping: float, method: Method) -> None:
    from lbp_reference import ReferenceLoopyBP

    g = random_mixed(seed, 7, 9, scale=1.5, hard=seed % 2 == 1)
    cg = g.compile()
    rng = np.random.default_rng(seed)
    clamps = {int(rng.integers(0, 7)): 0} if seed % 3 == 0 else None
    for max_iter in (3, 200):  # mid-run (not converged) and to convergence
        new = LoopyBP(method, damping=damping, tol=1e-10, max_iter=max_iter).run(cg, clamps=clamps)
        old = ReferenceLoopyBP(method, damping=damping, tol=1e-10, max_iter=max_iter).run(cg, clamps=clamps)
        if max_iter > 3 and not old.converged:
            continue  # an oscillating run amplifies rounding differences: nothing to compare at its end
        assert new.iterations == old.iterations and new.converged == old.converged
        for v in range(cg.n_variables):
            np.testing.assert_allclose(new.marginal(v), old.marginal(v), atol=1e-9, rtol=0)
        for f in range(g.n_factors):
            np.testing.assert_allclose(new.factor_belief(f), old.factor_belief(f), atol=1e-9, rtol=0)
        again = LoopyBP(method, damping=damping, tol=1e-10, max_iter=5).run(cg, clamps=clamps, init=new.messages)
        ref_again = ReferenceLoopyBP(method, damping=damping, tol=1e-10, max_iter=5).run(
            cg, clamps=clamps, init=old.messages
        )
        np.testing.assert_allclose(np.exp(again.log_beliefs), np.exp(ref_again.log_beliefs), atol=1e-9, rtol=0)


def test_engines_agree_with_enumeration_on_a_scene_shaped_graph() -> None:
    """Nouns (6 states) with binary adjectives and ternary relations between them, both directed cliques:
    the scene graph's shape; on a tree (two objects) both engines are exact."""
    from lbp_reference import ReferenceLoopyBP

    rng = np.random.default_rng(3)
    g = FactorGraph()
    nv = g.add_variables(["N0", "N1"], 6, np.log(rng.dirichlet(np.ones(6), size=2)))
    av = g.add_variables(["A0", "A1"], 2, np.log(rng.dirichlet(np.ones(2), size=2)))
    r = g.add_variable("R", 3, np.log(rng.dirichlet(np.ones(3))))
    g.add_factors(np.stack([nv, av], axis=1), rng.normal(size=(6, 2)))
    g.add_factor([int(nv[0]), r], rng.normal(size=(6, 3)))
    g.add_factor([r, int(nv[1])], rng.normal(size=(3, 6)))
    cg = g.compile()
    marg, _, _ = g.brute_force()
    new = LoopyBP(tol=1e-12, max_iter=500).run(cg)
    old = ReferenceLoopyBP(tol=1e-12, max_iter=500).run(cg)
    for v in range(cg.n_variables):
        np.testing.assert_allclose(new.marginal(v), marg[v], atol=1e-9)
        np.testing.assert_allclose(old.marginal(v), marg[v], atol=1e-9)
