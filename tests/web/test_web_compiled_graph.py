"""The compiled layout of a factor graph (semantic_map.web.compiled_graph): canonical axes, groups, clusters,
the edge and belief layouts, checked against the graph it was built from."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.web.compiled_graph import LOG_ZERO, CompiledGraph, _clusters
from semantic_map.web.factor_graph import FactorGraph


def _graph(seed: int = 0) -> tuple[FactorGraph, list[np.ndarray]]:
    rng = np.random.default_rng(seed)
    g = FactorGraph()
    a = g.add_variable("a", 2, rng.normal(size=2))
    b = g.add_variable("b", 3, rng.normal(size=3))
    c = g.add_variable("c", 4, rng.normal(size=4))
    tables = [rng.normal(size=(2, 3)), rng.normal(size=(3, 2)), rng.normal(size=(4, 2, 3))]
    g.add_factor([a, b], tables[0])
    g.add_factor([b, a], tables[1])
    g.add_factor([c, a, b], tables[2])
    return g, tables


def test_factors_are_stored_in_canonical_axis_order() -> None:
    g, tables = _graph()
    cg = g.compile()
    assert isinstance(cg, CompiledGraph)
    for factor, table in enumerate(tables):
        group, row = cg.factor_location[factor]
        grp = cg.groups[group]
        assert list(grp.shape) == sorted(table.shape, reverse=True)  # cardinalities descending
        # canonical axis k is the factor's original axis perms[row, k]
        np.testing.assert_array_equal(grp.tables[row], np.transpose(table, grp.perms[row]))
    # the (2, 3) and the (3, 2) factor share one group of shape (3, 2)
    assert cg.factor_location[0][0] == cg.factor_location[1][0]


def test_every_edge_is_a_slot_of_its_factor() -> None:
    g, _ = _graph()
    cg = g.compile()
    for grp in cg.groups:
        for slot in range(len(grp.shape)):
            rows = slice(grp.edge_start[slot], grp.edge_start[slot] + grp.n_factors)
            np.testing.assert_array_equal(cg.edge_var[rows], grp.variables[:, slot])
    assert cg.n_edges == 2 + 2 + 3
    # the incidence sums each variable's incoming edges; the belief layout adds its unary column
    np.testing.assert_array_equal(np.asarray(cg.incidence.sum(axis=1)).ravel(), np.bincount(cg.edge_var))
    stack = np.random.default_rng(1).normal(size=(cg.d_max, cg.n_edges + cg.n_variables))
    dense = (cg.belief_sparse @ stack.T).T
    assert cg.belief_order is not None and cg.belief_starts is not None
    segment = np.add.reduceat(np.take(stack, cg.belief_order, axis=1), cg.belief_starts, axis=1)
    np.testing.assert_allclose(segment, dense)


def test_unaries_are_padded_with_impossible_states() -> None:
    g, _ = _graph()
    cg = g.compile()
    assert cg.d_max == 4
    for v, card in enumerate(cg.cardinality):
        assert np.all(cg.unary[v, card:] == LOG_ZERO)
        np.testing.assert_allclose(cg.unary[v, :card], g.unary(v))


def test_potentials_peak_at_one_per_factor() -> None:
    g, _ = _graph(3)
    for grp in g.compile().groups:
        peaks = grp.potentials.reshape(grp.n_factors, -1).max(axis=1)
        np.testing.assert_allclose(peaks, 1.0)


def test_groups_of_one_arity_merge_while_padding_stays_small() -> None:
    assert _clusters([(6, 2), (6, 3)]) == [[0, 1]]  # padded volume 18 <= 2 x 12
    assert _clusters([(2, 2), (6, 6)]) == [[0], [1]]  # 36 > 2 x 4
    assert _clusters([(3, 2), (3, 2, 2)]) == [[0], [1]]  # arities differ


def test_unknown_names_and_bad_clamps_are_named() -> None:
    cg = _graph()[0].compile()
    with pytest.raises(InputError, match="'z'"):
        cg.index("z")
    with pytest.raises(InputError, match="a=5"):
        cg.clamped_unary({0: 5})
