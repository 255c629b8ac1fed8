"""Discrete factor graphs: variables with a cardinality, factors as numpy log-potential tables.

A factor's table holds log-potentials (``log_potential = -energy``); a configuration's probability is
``exp(sum of the log-potentials of its factors and unaries) / Z``. The MAP configuration minimises the total
energy, as in the concept web's ``U = U_data + U_smooth``.

:meth:`FactorGraph.compile` turns the graph into the batched layout the loopy-BP engine works on
(:class:`~semantic_map.web.compiled_graph.CompiledGraph`, :mod:`semantic_map.web.lbp`).
"""

from __future__ import annotations

import bisect
import itertools
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from .compiled_graph import LOG_ZERO, CompiledGraph, FactorCluster, FactorGroup, FloatArray, IntArray, Variable

__all__ = [
    "LOG_ZERO",
    "CompiledGraph",
    "FactorCluster",
    "FactorGraph",
    "FactorGroup",
    "FloatArray",
    "IntArray",
    "Variable",
]


def _as_log_table(log_potential: npt.ArrayLike, shape: tuple[int, ...], what: str) -> FloatArray:
    table = np.array(log_potential, dtype=np.float64)
    if table.shape != shape:
        raise InputError(f"{what}: table shape {table.shape} does not match the variables' cardinalities {shape}")
    if np.isnan(table).any() or np.isposinf(table).any():
        raise InputError(f"{what}: log-potentials must be finite or -inf (for impossible states), got NaN/+inf")
    return np.maximum(table, LOG_ZERO)


class FactorGraph:
    """A mutable factor graph; add variables and factors, then :meth:`compile` it for inference.

    Factors are stored in blocks of one shape (:meth:`add_factors` adds many at once, vectorised);
    factor indices run over all blocks in the order of addition.
    """

    def __init__(self) -> None:
        self._variables: list[Variable] = []
        self._index: dict[str, int] = {}
        self._unary: list[FloatArray] = []
        self._blocks: list[tuple[IntArray, FloatArray]] = []  # (F, k) variables, (F, *shape) tables
        self._block_start: list[int] = []
        self._n_factors = 0

    # -- building ---------------------------------------------------------------------------------------
    def add_variable(
        self,
        name: str,
        cardinality: int,
        log_unary: npt.ArrayLike | None = None,
        states: Sequence[str] = (),
    ) -> int:
        """Add a variable; returns its index. ``log_unary`` (length ``cardinality``) defaults to zeros."""
        if name in self._index:
            raise InputError(f"variable {name!r} exists already; variable names must be unique")
        if int(cardinality) < 1:
            raise InputError(f"variable {name!r}: cardinality must be >= 1, got {cardinality!r}")
        card = int(cardinality)
        if states and len(states) != card:
            raise InputError(f"variable {name!r}: {len(states)} state names for cardinality {card}")
        self._index[name] = len(self._variables)
        self._variables.append(Variable(name, card, tuple(states)))
        self._unary.append(np.zeros(card))
        if log_unary is not None:
            self.set_unary(len(self._variables) - 1, log_unary)
        return len(self._variables) - 1

    def add_variables(
        self,
        names: Sequence[str],
        cardinality: int,
        log_unary: npt.ArrayLike | None = None,
        states: Sequence[str] = (),
    ) -> IntArray:
        """Add several variables of one cardinality; ``log_unary`` is (len(names), cardinality)."""
        m, card = len(names), int(cardinality)
        unary = np.zeros((m, card)) if log_unary is None else np.asarray(log_unary, dtype=np.float64)
        unary = _as_log_table(unary, (m, card), f"unaries of {names[0] if m else 'variables'!r}...")
        if card < 1 or (states and len(states) != card):
            raise InputError(f"variables {names[:1]}...: cardinality {card} with {len(states)} state names")
        first = len(self._variables)
        st = tuple(states)
        for k, name in enumerate(names):
            if name in self._index:
                raise InputError(f"variable {name!r} exists already; variable names must be unique")
            self._index[name] = first + k
            self._variables.append(Variable(name, card, st))
            self._unary.append(unary[k])
        return np.arange(first, first + m, dtype=np.intp)

    def set_unary(self, variable: int | str, log_unary: npt.ArrayLike) -> None:
        """Replace a variable's unary log-potential (its data term)."""
        v = self.variable_index(variable)
        var = self._variables[v]
        self._unary[v] = _as_log_table(log_unary, (var.cardinality,), f"unary of {var.name!r}")

    def add_factor(self, variables: Sequence[int | str], log_potential: npt.ArrayLike, name: str = "") -> int:
        """Add a factor over ``variables`` (distinct) with table ``log_potential``; returns its index."""
        idx = [self.variable_index(v) for v in variables]
        if not idx:
            raise InputError("a factor needs at least one variable; use set_unary for data terms")
        table = np.asarray(log_potential, dtype=np.float64)[None]
        return int(self.add_factors(np.array([idx], dtype=np.intp), table, name or f"f{self._n_factors}")[0])

    def add_factors(self, variables: npt.ArrayLike, log_potential: npt.ArrayLike, name: str = "") -> IntArray:
        """Add F factors of one shape at once: ``variables`` (F, k) indices, ``log_potential`` one table of
        the shape (shared) or (F, *shape) tables. Returns the F new factor indices."""
        vars_ = np.asarray(variables, dtype=np.intp)
        if vars_.ndim != 2 or vars_.shape[1] == 0:
            raise InputError(f"factor variables must be an (F, k) index array, got shape {vars_.shape}")
        if not len(vars_):  # an empty block (a scene of one object has no pairs): nothing to add
            return np.zeros(0, dtype=np.intp)
        if vars_.size and (vars_.min() < 0 or vars_.max() >= len(self._variables)):
            raise InputError(f"factor {name!r}: variable index out of range 0..{len(self._variables) - 1}")
        k = vars_.shape[1]
        if k > 1 and (np.sort(vars_, axis=1)[:, 1:] == np.sort(vars_, axis=1)[:, :-1]).any():
            raise InputError(f"factor {name!r}: variables must be distinct within a factor")
        cards = np.array([v.cardinality for v in self._variables], dtype=np.intp)[vars_]
        if (cards != cards[0]).any():
            raise InputError(f"factor block {name!r}: all factors of a block must have the same shape")
        shape = tuple(int(c) for c in cards[0])
        table = np.asarray(log_potential, dtype=np.float64)
        if table.shape == shape:
            table = np.broadcast_to(table, (len(vars_), *shape))
        table = _as_log_table(table, (len(vars_), *shape), f"factor {name or self._n_factors!r}")
        ids = np.arange(self._n_factors, self._n_factors + len(vars_), dtype=np.intp)
        self._blocks.append((vars_, table))
        self._block_start.append(self._n_factors)
        self._n_factors += len(vars_)
        return ids

    # -- access -----------------------------------------------------------------------------------------
    def variable_index(self, variable: int | str) -> int:
        if isinstance(variable, str):
            if variable not in self._index:
                raise InputError(f"unknown variable {variable!r}; add it with add_variable first")
            return self._index[variable]
        v = int(variable)
        if not 0 <= v < len(self._variables):
            raise InputError(f"variable index {v} out of range 0..{len(self._variables) - 1}")
        return v

    @property
    def variables(self) -> tuple[Variable, ...]:
        return tuple(self._variables)

    @property
    def n_variables(self) -> int:
        return len(self._variables)

    @property
    def n_factors(self) -> int:
        return self._n_factors

    def factor(self, index: int) -> tuple[tuple[int, ...], FloatArray]:
        """The variables and the log-potential table of factor ``index``."""
        if not 0 <= index < self._n_factors:
            raise InputError(f"factor index {index} out of range 0..{self._n_factors - 1}")
        b = bisect.bisect_right(self._block_start, index) - 1
        vars_, tables = self._blocks[b]
        row = index - self._block_start[b]
        return tuple(int(v) for v in vars_[row]), tables[row]

    def unary(self, variable: int | str) -> FloatArray:
        return self._unary[self.variable_index(variable)].copy()

    def log_score(self, assignment: Sequence[int]) -> float:
        """Total log-potential (negative energy) of a full assignment, one state per variable."""
        if len(assignment) != self.n_variables:
            raise InputError(f"assignment has {len(assignment)} states for {self.n_variables} variables")
        total = float(sum(self._unary[v][s] for v, s in enumerate(assignment)))
        states = np.asarray(assignment, dtype=np.intp)
        for vars_, tables in self._blocks:
            total += float(tables[(np.arange(len(vars_)), *states[vars_].T)].sum())
        return total

    def brute_force(self) -> tuple[list[FloatArray], list[FloatArray], tuple[int, ...]]:
        """Exact marginals, exact max-marginals and the MAP assignment by enumeration (small graphs only).

        Used as the oracle of the tests; refuses graphs with more than 2**20 joint states.
        """
        cards = [v.cardinality for v in self._variables]
        n_states = int(np.prod(cards, dtype=np.float64))
        if n_states > 2**20:
            raise InputError(f"brute force over {n_states} joint states refused (limit 2**20)")
        grids = np.array(list(itertools.product(*[range(c) for c in cards])), dtype=np.intp).reshape(n_states, -1)
        score = np.zeros(n_states)
        for v in range(len(cards)):
            score += self._unary[v][grids[:, v]]
        for vars_, tables in self._blocks:
            for row in range(len(vars_)):
                score += tables[row][tuple(grids[:, v] for v in vars_[row])]
        prob = np.exp(score - score.max())
        prob /= prob.sum()
        marginals, max_marginals = [], []
        for v, c in enumerate(cards):
            marginals.append(np.bincount(grids[:, v], weights=prob, minlength=c).astype(np.float64))
            mm = np.full(c, -np.inf)
            np.maximum.at(mm, grids[:, v], score)
            max_marginals.append(np.exp(mm - mm.max()) / np.exp(mm - mm.max()).sum())
        best = tuple(int(s) for s in grids[int(np.argmax(score))])
        return marginals, max_marginals, best

    def blocks(self) -> list[tuple[int, IntArray, FloatArray]]:
        """The factor blocks: (first factor index, (F, k) variables, (F, *shape) tables)."""
        return [(start, v, t) for start, (v, t) in zip(self._block_start, self._blocks, strict=True)]

    def compile(self) -> CompiledGraph:
        return CompiledGraph.build(self)
