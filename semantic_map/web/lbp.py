"""Loopy belief propagation on a :class:`~semantic_map.web.compiled_graph.CompiledGraph`.

Two semirings, both computed in log space:

- ``SUM_PRODUCT``: marginals (exact on trees, the Bethe approximation on loopy graphs);
- ``MIN_SUM``: min-sum on energies, i.e. max-product on log-potentials: max-marginals and the MAP
  configuration (exact on trees).

The schedule is synchronous ("flooding"): every variable-to-factor message is computed from the current
beliefs in one vectorised step, then every factor-to-variable message, one batched reduction per factor
shape and slot. Messages are log-normalised (they sum to one in probability space). Damping mixes the new
log-message with the previous one, ``log m <- (1 - damping) log m_new + damping log m_old`` (a geometric
mixture, which keeps impossible states impossible), then renormalises. The run stops when the largest change
of a factor-to-variable message in probability space falls below ``tol`` or after ``max_iter`` sweeps, and
the result reports which.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from .compiled_graph import LOG_ZERO, CompiledGraph, FloatArray, IntArray

__all__ = ["BPResult", "LoopyBP", "Method"]

log = logging.getLogger("semantic_map.web.lbp")


class Method(StrEnum):
    """Which semiring loopy BP runs in."""

    SUM_PRODUCT = "sum_product"
    MIN_SUM = "min_sum"


def _log_normalise(x: FloatArray, axis: int = -1) -> FloatArray:
    m = x.max(axis=axis, keepdims=True)
    return x - (np.log(np.exp(x - m).sum(axis=axis, keepdims=True)) + m)


def _broadcast(msg: FloatArray, slot: int, k: int) -> FloatArray:
    shape = [msg.shape[0]] + [1] * k
    shape[slot + 1] = msg.shape[1]
    return msg.reshape(shape)


_LETTERS = "abcdefghijklmnopqrstuvwxy"
TINY = 1e-300  # floor of a probability-space message before its log


def _einsum_spec(k: int, s: int) -> str:
    """Contraction of a factor-last table ``(d1..dk, F)`` with the other slots' ``(d_t, F)`` messages."""
    axes = _LETTERS[:k]
    ins = ",".join(f"{axes[t]}z" for t in range(k) if t != s)
    return f"{axes}z," + ins + f"->{axes[s]}z" if ins else f"{axes}z->{axes[s]}z"


@dataclass(frozen=True)
class _Slot:
    """Where one slot of one factor group reads and writes in the state-major ``(d_max, E)`` arrays."""

    rows: int  # the slot variable's cardinality
    cols: slice  # the slot's edge columns


@dataclass(frozen=True)
class _GroupPlan:
    potentials: FloatArray  # (d1..dk, F), largest entry 1 per factor
    tables: FloatArray  # (d1..dk, F) log-potentials
    slots: tuple[_Slot, ...]
    specs: tuple[str, ...]  # per slot: the sum-product einsum


def _plans(graph: CompiledGraph) -> tuple[_GroupPlan, ...]:
    plans = []
    for g in graph.groups:
        k, n = len(g.shape), g.n_factors
        slots = tuple(_Slot(g.shape[a], slice(g.edge_start[a], g.edge_start[a] + n)) for a in range(k))
        plans.append(_GroupPlan(g.potentials_t, g.tables_t, slots, tuple(_einsum_spec(k, s) for s in range(k))))
    return tuple(plans)


def _min_sum_messages(plan: _GroupPlan, v2f: FloatArray, out: FloatArray) -> None:
    """Min-sum (max-product in log space) factor-to-variable messages of one group into ``out``."""
    k = len(plan.slots)
    n = plan.tables.shape[-1]
    incoming = []
    for a, slot in enumerate(plan.slots):
        shape = [1] * k + [n]
        shape[a] = slot.rows
        incoming.append(v2f[: slot.rows, slot.cols].reshape(shape))
    for s, slot in enumerate(plan.slots):
        acc = plan.tables
        for t in range(k):
            if t != s:
                acc = acc + incoming[t]
        axes = tuple(a for a in range(k) if a != s)
        out[: slot.rows, slot.cols] = acc.max(axis=axes) if axes else acc


@dataclass(frozen=True)
class BPResult:
    """The outcome of one loopy-BP run.

    ``log_beliefs[v, :card]`` is the log of variable ``v``'s normalised belief (marginal for sum-product,
    normalised max-marginal for min-sum); ``messages`` / ``v2f`` are the final factor-to-variable and
    variable-to-factor log-messages (``messages`` can warm-start another run).
    """

    graph: CompiledGraph
    method: Method
    unary: FloatArray
    log_beliefs: FloatArray
    messages: FloatArray
    v2f: FloatArray
    iterations: int
    converged: bool
    max_delta: float
    message_updates: int

    def marginal(self, variable: int | str) -> FloatArray:
        v = self.graph.index(variable) if isinstance(variable, str) else int(variable)
        return np.exp(self.log_beliefs[v, : self.graph.cardinality[v]])

    def marginals(self) -> list[FloatArray]:
        return [self.marginal(v) for v in range(self.graph.n_variables)]

    def map_assignment(self) -> IntArray:
        """Per variable the state of largest belief (the MAP configuration for min-sum on a tree)."""
        return np.asarray(np.argmax(self.log_beliefs, axis=1), dtype=np.intp)

    def group_log_beliefs(self, group: int) -> FloatArray:
        """Normalised log factor beliefs of every factor of group ``group``, canonical axis order."""
        g = self.graph.groups[group]
        k, n = len(g.shape), g.n_factors
        acc = g.tables
        for a in range(k):
            acc = acc + _broadcast(self.v2f[g.edge_start[a] : g.edge_start[a] + n, : g.shape[a]], a, k)
        flat = _log_normalise(acc.reshape(n, -1))
        return flat.reshape(acc.shape)

    def factor_belief(self, factor: int) -> FloatArray:
        """Factor ``factor``'s normalised belief table, axes in the order the factor was added."""
        g, row = self.graph.factor_location[factor]
        group = self.graph.groups[g]
        k = len(group.shape)
        acc = group.tables[row]
        for a in range(k):
            start = group.edge_start[a] + row
            shape = [1] * k
            shape[a] = group.shape[a]
            acc = acc + self.v2f[start, : group.shape[a]].reshape(shape)
        acc = np.exp(acc - acc.max())
        acc /= acc.sum()
        return np.asarray(np.transpose(acc, np.argsort(group.perms[row])))


class LoopyBP:
    """Loopy belief propagation with damping, a tolerance and an iteration cap.

    Parameters
    ----------
    method : sum-product (marginals) or min-sum (MAP). Default sum-product.
    damping : weight of the previous message in the geometric mixture, in [0, 1). Default 0.5.
    tol : convergence threshold on the largest change of a message (probability space). Default 1e-6.
    max_iter : iteration cap (sweeps). Default 200.
    """

    def __init__(
        self,
        method: Method | str = Method.SUM_PRODUCT,
        damping: float = 0.5,
        tol: float = 1e-6,
        max_iter: int = 200,
    ) -> None:
        self.method = Method(method)
        if not 0.0 <= damping < 1.0:
            raise InputError(f"damping must lie in [0, 1), got {damping!r}")
        if tol <= 0:
            raise InputError(f"tol must be positive, got {tol!r}")
        if max_iter < 1:
            raise InputError(f"max_iter must be >= 1, got {max_iter!r}")
        self.damping = float(damping)
        self.tol = float(tol)
        self.max_iter = int(max_iter)

    def run(
        self,
        graph: CompiledGraph,
        unary: FloatArray | None = None,
        init: FloatArray | None = None,
        clamps: Mapping[int, int] | None = None,
    ) -> BPResult:
        """Run to convergence (or the cap). ``unary`` overrides the graph's data terms ((V, d_max) log),
        ``clamps`` fixes variables to states, ``init`` warm-starts from earlier factor-to-variable messages."""
        u = graph.unary if unary is None else np.asarray(unary, dtype=np.float64)
        if u.shape != graph.unary.shape:
            raise InputError(f"unary must have shape {graph.unary.shape}, got {u.shape}")
        if clamps:
            u = graph.clamped_unary(clamps, u)
        n_edges, d_max = graph.n_edges, graph.d_max
        if init is not None and np.shape(init) != (n_edges, d_max):
            raise InputError(f"init messages must have shape {(n_edges, d_max)}, got {np.shape(init)}")
        # State-major layout: row = state, column = edge (or variable); reductions over states are then
        # reductions over a handful of contiguous rows, which numpy vectorises across all edges at once.
        # ``stack`` holds the log factor-to-variable messages in its first E columns and the unaries in the
        # last V, so that one product with ``[incidence | identity]`` gives every belief.
        pad = np.arange(d_max)[:, None] >= graph.cardinality[graph.edge_var][None, :]
        stack = np.empty((d_max, n_edges + graph.n_variables))
        stack[:, n_edges:] = u.T
        f2v = stack[:, :n_edges]
        f2v[...] = 0.0 if init is None else np.asarray(init, dtype=np.float64).T
        f2v[pad] = LOG_ZERO  # padding states of narrower variables: impossible, and never mixed in
        if self.method is Method.SUM_PRODUCT:
            iterations, delta = self._sum_product(graph, stack, pad, init is not None)
        else:
            iterations, delta = self._min_sum(graph, stack, init is not None)
        converged = n_edges == 0 or delta < self.tol
        f2v[pad] = LOG_ZERO
        belief = _beliefs(graph, stack)
        v2f = np.take(belief, graph.edge_var, axis=1) - f2v
        log_beliefs = _log_normalise(belief, axis=0).T
        log_beliefs = np.where(np.arange(d_max)[None, :] < graph.cardinality[:, None], log_beliefs, LOG_ZERO)
        if not converged:
            log.debug("loopy BP stopped after %d sweeps without converging (max delta %.3g)", iterations, delta)
        return BPResult(
            graph=graph,
            method=self.method,
            unary=u,
            log_beliefs=log_beliefs,
            messages=np.ascontiguousarray(f2v.T),
            v2f=np.ascontiguousarray(v2f.T),
            iterations=iterations,
            converged=bool(converged),
            max_delta=float(delta) if iterations else 0.0,
            message_updates=2 * n_edges * iterations,
        )

    def _sum_product(
        self, graph: CompiledGraph, stack: FloatArray, pad: npt.NDArray[np.bool_], warm: bool
    ) -> tuple[int, float]:
        """Sum-product sweeps in place on ``stack``; returns (sweeps, last largest message change).

        Messages travel in probability space between the log-space belief sums: the cavity
        ``exp(belief - f2v)`` is ``exp(belief)`` (one exp per variable state) divided by the message
        ``prob = exp(f2v)``, which is > 0 everywhere (real states >= TINY / d^k, padding TINY).
        """
        n_edges = graph.n_edges
        f2v = stack[:, :n_edges]
        f2v[pad] = np.log(TINY)  # padding: finite here (the unaries keep those states impossible)
        prob = np.exp(np.maximum(f2v, np.log(TINY)))
        sqrt_prob = np.sqrt(prob)
        ev = graph.edge_var
        cavity = np.empty_like(prob)
        new_p = np.zeros_like(prob)  # padding rows are never written: they stay 0, then TINY
        calls = []
        for cluster in graph.clusters:
            k, n = len(cluster.shape), cluster.n_factors
            slots = [slice(cluster.edge_start[a], cluster.edge_start[a] + n) for a in range(k)]
            for s in range(k):
                ops = tuple(cavity[: cluster.shape[t], slots[t]] for t in range(k) if t != s)
                out = new_p[: cluster.shape[s], slots[s]]
                calls.append((_einsum_spec(k, s), cluster.potentials_t, ops, out))
        lam = self.damping
        half = lam == 0.5
        delta, iterations = np.inf, 0
        while iterations < self.max_iter and (n_edges and not delta < self.tol):
            iterations += 1
            belief = _beliefs(graph, stack)
            belief -= belief.max(axis=0)
            np.exp(belief, out=belief)
            np.take(belief, ev, axis=1, out=cavity)
            cavity /= prob
            cavity /= cavity.max(axis=0)  # largest entry 1, as the TINY floor below presumes
            for spec, potentials, ops, out in calls:
                np.einsum(spec, potentials, *ops, out=out)
            np.maximum(new_p, TINY, out=new_p)
            damp = lam > 0.0 and (warm or iterations > 1)
            if not (damp and half):
                new_p /= new_p.sum(axis=0)
            if damp and half:  # the geometric mixture with weight 1/2 is a product of square roots, and
                # the new messages' normalisation cancels in the mixture's
                new_prob = np.sqrt(new_p)
                new_prob *= sqrt_prob
                new_prob /= new_prob.sum(axis=0)
                np.log(new_prob, out=f2v)
            elif damp:
                new = np.log(new_p)
                new *= 1.0 - lam
                new += lam * f2v
                new_prob = np.exp(new)
                total = new_prob.sum(axis=0)
                new_prob /= total
                np.subtract(new, np.log(total), out=f2v)
            else:
                new_prob = new_p.copy()
                np.log(new_prob, out=f2v)
            if half:
                sqrt_prob = np.sqrt(new_prob)
            delta = float(np.abs(new_prob - prob).max()) if warm or iterations > 1 else np.inf
            prob = new_prob
        return iterations, delta

    def _min_sum(self, graph: CompiledGraph, stack: FloatArray, warm: bool) -> tuple[int, float]:
        """Min-sum sweeps in place on ``stack`` (log space throughout); returns (sweeps, last change)."""
        n_edges = graph.n_edges
        f2v = stack[:, :n_edges]
        prob = np.exp(f2v)
        plans = _plans(graph)
        new = np.empty_like(prob)
        lam = self.damping
        delta, iterations = np.inf, 0
        while iterations < self.max_iter and (n_edges and not delta < self.tol):
            iterations += 1
            v2f = np.take(_beliefs(graph, stack), graph.edge_var, axis=1)
            v2f -= f2v
            v2f -= v2f.max(axis=0)
            new.fill(LOG_ZERO)
            for plan in plans:
                _min_sum_messages(plan, v2f, new)
            mixed = _log_normalise(new, axis=0)
            if lam > 0.0 and (warm or iterations > 1):
                mixed = _log_normalise((1.0 - lam) * mixed + lam * f2v, axis=0)
            new_prob = np.exp(mixed)
            delta = float(np.abs(new_prob - prob).max()) if warm or iterations > 1 else np.inf
            f2v[...] = mixed
            prob = new_prob
        return iterations, delta


def _beliefs(graph: CompiledGraph, stack: FloatArray) -> FloatArray:
    """Unnormalised log beliefs ``(d_max, V)``: the unaries plus every incoming factor message."""
    if graph.belief_order is not None and graph.belief_starts is not None:
        return np.asarray(np.add.reduceat(np.take(stack, graph.belief_order, axis=1), graph.belief_starts, axis=1))
    return np.asarray((graph.belief_sparse @ stack.T).T)
