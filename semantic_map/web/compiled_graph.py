"""The compiled form of a :class:`~semantic_map.web.factor_graph.FactorGraph`: what the loopy-BP engine runs on.

:meth:`CompiledGraph.build` (called by :meth:`FactorGraph.compile`) permutes every factor's axes into a
canonical order (cardinalities descending), stacks the factors of one canonical shape into one
``(F, d1, ..., dk)`` array (:class:`FactorGroup`), merges groups of one arity into zero-padded contractions
(:class:`FactorCluster`), and lays all factor-to-variable messages out in one padded ``(E, d_max)`` array,
so that every message of one kind is computed by a handful of numpy operations whatever the number of
factors (:mod:`semantic_map.web.lbp`). The variable record and the log-space constants live here too, as the
layer both the builder and the engine stand on.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy import sparse

from ..errors import InputError

if TYPE_CHECKING:
    from .factor_graph import FactorGraph

__all__ = [
    "CLUSTER_PADDING_MAX",
    "LOG_ZERO",
    "SEGMENT_SUM_MAX",
    "CompiledGraph",
    "FactorCluster",
    "FactorGroup",
    "FloatArray",
    "IntArray",
    "Variable",
]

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
