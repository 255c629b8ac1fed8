"""Discrete factor graphs: variables with a cardinality, factors as numpy log-potential tables.

A factor's table holds log-potentials (``log_potential = -energy``); a configuration's probability is
``exp(sum of the log-potentials of its factors and unaries) / Z``. The MAP configuration minimises the total
energy, as in the concept web's ``U = U_data + U_smooth``.

:meth:`FactorGraph.compile` turns the graph into the batched layout the loopy-BP engine works on
(:mod:`semantic_map.web.lbp`): every factor's axes are permuted into a canonical order (cardinalities
descending), factors of one canonical shape are stacked into one ``(F, d1, ..., dk)`` array, and all
factor-to-variable messages live in one padded ``(E, d_max)`` array, so that every message of one kind is
computed by a handful of numpy operations whatever the number of factors.
"""

from __future__ import annotations

import bisect
import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy import sparse

from ..errors import InputError

__all__ = ["LOG_ZERO", "CompiledGraph", "FactorCluster", "FactorGraph", "FactorGroup", "Variable"]

#: Stand-in for log(0): finite so that sums and differences of messages never produce NaN, small enough
#: that exp() of it (and of any realistic sum with it) is exactly 0.
LOG_ZERO = -1e30

#: Largest edges + variables count for which the belief sum is a segment sum (faster than the sparse
#: product on small graphs, slower on large ones).
SEGMENT_SUM_MAX = 2000

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


@dataclass(frozen=True)
class Variable:
    """A discrete variable with states ``0 .. cardinality-1`` (``states`` names them, optional)."""

    name: str
    cardinality: int
    states: tuple[str, ...] = ()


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


@dataclass(frozen=True)
class FactorGroup:
    """All factors of one canonical shape, stacked.

    ``tables[f]`` is factor ``factor_ids[f]``'s table with its axes permuted by ``perms[f]`` (canonical axis
    ``a`` is original axis ``perms[f, a]``); ``variables[f, a]`` is the variable on canonical axis ``a``;
    the messages of slot ``a`` occupy edge rows ``edge_start[a] : edge_start[a] + F``. ``potentials`` is
    ``exp(tables)`` scaled per factor so that its largest entry is 1 (for probability-space sum-product).
    ``tables_t`` / ``potentials_t`` are the same arrays with the factor axis last (``(d1, ..., dk, F)``,
    contiguous): the layout the loopy-BP sweeps contract, states first and factors innermost.
    """

    shape: tuple[int, ...]
    tables: FloatArray
    variables: IntArray
    factor_ids: IntArray
    perms: IntArray
    edge_start: tuple[int, ...]
    potentials: FloatArray
    tables_t: FloatArray
    potentials_t: FloatArray

    @property
    def n_factors(self) -> int:
        return int(self.tables.shape[0])


@dataclass(frozen=True)
class FactorCluster:
    """Factor groups of one arity merged into one zero-padded contraction (sum-product only).

    ``potentials_t`` is ``(d1, ..., dk, F)`` with ``d_a`` the largest member cardinality of slot ``a`` and
    zeros in the padding; slot ``a``'s edges of every member are the contiguous columns
    ``edge_start[a] : edge_start[a] + n_factors``. A padded state carries potential 0, so it neither adds to
    a message nor receives one that matters (its row is padding of a narrower variable).
    """

    shape: tuple[int, ...]
    potentials_t: FloatArray
    edge_start: tuple[int, ...]
    n_factors: int


#: A group joins a cluster when the padding at most doubles its table volume.
CLUSTER_PADDING_MAX = 2.0


def _clusters(shapes: Sequence[tuple[int, ...]]) -> list[list[int]]:
    """Group indices (in order) merged greedily: same arity, padded volume <= CLUSTER_PADDING_MAX x own."""
    out: list[list[int]] = []
    for g, shape in enumerate(shapes):
        for members in out:
            first = shapes[members[0]]
            if len(first) != len(shape):
                continue
            padded = [max(shapes[m][a] for m in [*members, g]) for a in range(len(shape))]
            volume = float(np.prod(padded))
            if all(volume <= CLUSTER_PADDING_MAX * float(np.prod(shapes[m])) for m in [*members, g]):
                members.append(g)
                break
        else:
            out.append([g])
    return out


@dataclass(frozen=True)
class CompiledGraph:
    """The batched, immutable form of a :class:`FactorGraph` that :mod:`lbp` runs on."""

    variables: tuple[Variable, ...]
    cardinality: IntArray  # (V,)
    d_max: int
    unary: FloatArray  # (V, d_max) log-potentials, LOG_ZERO in the padding
    groups: tuple[FactorGroup, ...]
    clusters: tuple[FactorCluster, ...]  # the groups again, merged for the sum-product contractions
    edge_var: IntArray  # (E,) variable of each edge
    incidence: sparse.csr_matrix  # (V, E) 0/1: sums factor-to-variable messages into beliefs
    #: ``[incidence | identity]`` (V, E + V): beliefs = unaries plus incoming messages in one product with the
    #: state-major ``[messages | unaries]`` (d_max, E + V) array. On small graphs a segment sum beats the
    #: sparse product's overhead: ``belief_order`` sorts those columns by variable, ``belief_starts[v]`` is
    #: variable v's first sorted column (every variable has one: its unary); both are None on large graphs.
    belief_sparse: sparse.csr_matrix
    belief_order: IntArray | None
    belief_starts: IntArray | None
    factor_location: tuple[tuple[int, int], ...]  # factor id -> (group, row)
    names: Mapping[str, int]

    @classmethod
    def build(cls, graph: FactorGraph) -> CompiledGraph:
        variables = graph.variables
        card = np.array([v.cardinality for v in variables], dtype=np.intp)
        d_max = int(card.max()) if len(card) else 1
        unary = np.full((len(variables), d_max), LOG_ZERO)
        for v in range(len(variables)):
            unary[v, : card[v]] = graph.unary(v)
        by_shape: dict[tuple[int, ...], list[tuple[IntArray, IntArray, FloatArray, tuple[int, ...]]]] = {}
        for start, vars_, tables in graph.blocks():
            shape = tables.shape[1:]
            perm = tuple(sorted(range(len(shape)), key=lambda a: -shape[a]))
            ids = np.arange(start, start + len(vars_), dtype=np.intp)
            canon = np.transpose(tables, (0, *(a + 1 for a in perm)))
            by_shape.setdefault(tuple(shape[a] for a in perm), []).append((ids, vars_[:, perm], canon, perm))
        content = []
        for shape, members in sorted(by_shape.items()):
            fids = np.concatenate([m[0] for m in members])
            gvars = np.concatenate([m[1] for m in members])
            tables = np.ascontiguousarray(np.concatenate([m[2] for m in members]))
            perms = np.concatenate([np.tile(np.array(m[3], dtype=np.intp), (len(m[0]), 1)) for m in members])
            content.append((shape, fids, gvars, tables, perms))
        groups: list[FactorGroup] = []
        clusters: list[FactorCluster] = []
        edge_vars: list[IntArray] = []
        location = np.zeros((graph.n_factors, 2), dtype=np.intp)
        n_edges = 0
        for members_idx in _clusters([c[0] for c in content]):
            k = len(content[members_idx[0]][0])
            cshape = tuple(max(content[g][0][a] for g in members_idx) for a in range(k))
            starts: dict[int, list[int]] = {g: [] for g in members_idx}
            cluster_starts = []
            for a in range(k):
                cluster_starts.append(n_edges)
                for g in members_idx:
                    starts[g].append(n_edges)
                    edge_vars.append(content[g][2][:, a])
                    n_edges += len(content[g][1])
            padded = []
            for g in members_idx:
                shape, fids, gvars, tables, perms = content[g]
                location[fids, 0] = len(groups)
                location[fids, 1] = np.arange(len(fids))
                peak = tables.reshape(len(fids), -1).max(axis=1).reshape((-1,) + (1,) * len(shape))
                potentials = np.exp(tables - peak)
                potentials_t = np.ascontiguousarray(np.moveaxis(potentials, 0, -1))
                groups.append(
                    FactorGroup(
                        shape,
                        tables,
                        gvars,
                        fids,
                        perms,
                        tuple(starts[g]),
                        potentials,
                        np.ascontiguousarray(np.moveaxis(tables, 0, -1)),
                        potentials_t,
                    )
                )
                block = np.zeros((*cshape, len(fids)))
                block[tuple(slice(0, d) for d in shape)] = potentials_t
                padded.append(block)
            n_cluster = sum(len(content[g][1]) for g in members_idx)
            clusters.append(FactorCluster(cshape, np.concatenate(padded, axis=-1), tuple(cluster_starts), n_cluster))
        edge_var = np.concatenate(edge_vars) if edge_vars else np.zeros(0, dtype=np.intp)
        n_vars = len(variables)
        edge_order = np.argsort(edge_var, kind="stable")
        edge_ptr = np.concatenate([[0], np.cumsum(np.bincount(edge_var, minlength=n_vars))])
        incidence = sparse.csr_matrix((np.ones(n_edges), edge_order, edge_ptr), shape=(n_vars, n_edges))
        columns = np.concatenate([edge_var, np.arange(n_vars, dtype=np.intp)])
        order = np.argsort(columns, kind="stable")
        var_starts = edge_ptr[:-1] + np.arange(n_vars)  # each variable's edges, then its unary column
        belief_ptr = np.append(var_starts, n_edges + n_vars)
        belief = sparse.csr_matrix((np.ones(n_edges + n_vars), order, belief_ptr), shape=(n_vars, n_edges + n_vars))
        small = len(columns) <= SEGMENT_SUM_MAX
        return cls(
            variables=variables,
            cardinality=card,
            d_max=d_max,
            unary=unary,
            groups=tuple(groups),
            clusters=tuple(clusters),
            edge_var=edge_var,
            incidence=incidence,
            belief_sparse=belief,
            belief_order=order if small else None,
            belief_starts=var_starts.astype(np.intp) if small else None,
            factor_location=tuple((int(g), int(r)) for g, r in location),
            names={v.name: i for i, v in enumerate(variables)},
        )

    @property
    def n_variables(self) -> int:
        return len(self.variables)

    @property
    def n_edges(self) -> int:
        return int(self.edge_var.shape[0])

    def index(self, name: str) -> int:
        if name not in self.names:
            raise InputError(f"unknown variable {name!r} in the compiled graph")
        return self.names[name]

    def clamped_unary(self, clamps: Mapping[int, int], base: FloatArray | None = None) -> FloatArray:
        """A copy of the unaries (or of ``base``) with each clamped variable's other states made impossible."""
        unary = (self.unary if base is None else base).copy()
        for v, state in clamps.items():
            if not 0 <= state < self.cardinality[v]:
                raise InputError(
                    f"clamp {self.variables[v].name}={state}: state out of range 0..{self.cardinality[v] - 1}"
                )
            unary[v, : self.cardinality[v]] = LOG_ZERO
            unary[v, state] = 0.0
        return unary
