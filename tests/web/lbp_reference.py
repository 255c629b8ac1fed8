"""The loopy-BP engine as it was before the state-major rewrite: the oracle the fast engine is tested against.

Edge-major ``(E, d_max)`` messages, every step in log space, one log-normalisation per sweep and one per
damping. Slow, plain and independently written from the engine in ``semantic_map.web.lbp``; only the tests
import it (and ``tools/bench_web.py --reference``, to time old against new in one run).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from semantic_map.errors import InputError
from semantic_map.web.factor_graph import LOG_ZERO, CompiledGraph, FactorGroup, FloatArray, IntArray
from semantic_map.web.lbp import Method

__all__ = ["ReferenceLoopyBP"]

log = logging.getLogger("semantic_map.web.lbp_reference")


def _log_normalise(x: FloatArray, axis: int = -1) -> FloatArray:
    m = x.max(axis=axis, keepdims=True)
    return x - (np.log(np.exp(x - m).sum(axis=axis, keepdims=True)) + m)


def _reduce(acc: FloatArray, axes: tuple[int, ...], method: Method) -> FloatArray:
    if not axes:
        return acc
    if method is Method.MIN_SUM:
        return np.asarray(acc.max(axis=axes))
    m = acc.max(axis=axes, keepdims=True)
    out = np.log(np.exp(acc - m).sum(axis=axes, keepdims=True)) + m
    return np.asarray(out.reshape(out.shape[0], -1))


def _broadcast(msg: FloatArray, slot: int, k: int) -> FloatArray:
    shape = [msg.shape[0]] + [1] * k
    shape[slot + 1] = msg.shape[1]
    return msg.reshape(shape)


_LETTERS = "abcdefghijklmnopqrstuvwxy"
TINY = 1e-300  # floor of a probability-space message before its log


def _einsum_spec(k: int, s: int) -> str:
    axes = _LETTERS[:k]
    ins = ",".join(f"z{axes[t]}" for t in range(k) if t != s)
    return f"z{axes}," + ins + f"->z{axes[s]}" if ins else f"z{axes}->z{axes[s]}"


def _group_messages(group: FactorGroup, v2f: FloatArray, method: Method, prob: FloatArray) -> list[FloatArray]:
    """New (unnormalised) log factor-to-variable messages of one group, one array per slot.

    Sum-product contracts the factor potentials with the incoming messages in probability space (one
    einsum per slot; ``prob = exp(v2f)``, every row's largest entry 1); min-sum maximises in log space.
    """
    k = len(group.shape)
    n = group.n_factors
    if method is Method.SUM_PRODUCT:
        incoming_p = [prob[group.edge_start[a] : group.edge_start[a] + n, : group.shape[a]] for a in range(k)]
        out_p = []
        for s in range(k):
            ops = [incoming_p[t] for t in range(k) if t != s]
            out_p.append(np.log(np.maximum(np.einsum(_einsum_spec(k, s), group.potentials, *ops), TINY)))
        return out_p
    incoming = [
        _broadcast(v2f[group.edge_start[a] : group.edge_start[a] + n, : group.shape[a]], a, k) for a in range(k)
    ]
    out = []
    for s in range(k):
        acc = group.tables
        for t in range(k):
            if t != s:
                acc = acc + incoming[t]
        axes = tuple(a + 1 for a in range(k) if a != s)
        out.append(_reduce(acc, axes, method))
    return out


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


class ReferenceLoopyBP:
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
        n_edges = graph.n_edges
        pad = np.arange(graph.d_max)[None, :] >= graph.cardinality[graph.edge_var][:, None]
        f2v = np.zeros((n_edges, graph.d_max)) if init is None else np.array(init, dtype=np.float64)
        if f2v.shape != (n_edges, graph.d_max):
            raise InputError(f"init messages must have shape {(n_edges, graph.d_max)}, got {f2v.shape}")
        f2v[pad] = LOG_ZERO  # padding states of narrower variables: impossible, and never mixed in
        lam = self.damping
        delta = 0.0
        iterations = 0
        converged = n_edges == 0
        while not converged and iterations < self.max_iter:
            iterations += 1
            belief = u + graph.incidence @ f2v
            v2f = belief[graph.edge_var] - f2v
            v2f -= v2f.max(axis=1, keepdims=True)
            prob = np.exp(v2f) if self.method is Method.SUM_PRODUCT else v2f
            new = np.full_like(f2v, LOG_ZERO)
            for group in graph.groups:
                n = group.n_factors
                for a, msg in enumerate(_group_messages(group, v2f, self.method, prob)):
                    new[group.edge_start[a] : group.edge_start[a] + n, : group.shape[a]] = msg
            new = _log_normalise(new)
            warm = iterations > 1 or init is not None
            if lam > 0.0 and warm:
                new = _log_normalise((1.0 - lam) * new + lam * f2v)
            new[pad] = LOG_ZERO
            delta = float(np.abs(np.exp(new) - np.exp(f2v)).max()) if warm else np.inf
            f2v = new
            converged = delta < self.tol
        belief = u + graph.incidence @ f2v
        v2f = belief[graph.edge_var] - f2v
        log_beliefs = _log_normalise(belief)
        log_beliefs = np.where(np.arange(graph.d_max)[None, :] < graph.cardinality[:, None], log_beliefs, LOG_ZERO)
        if not converged:
            log.debug("loopy BP stopped after %d sweeps without converging (max delta %.3g)", iterations, delta)
        return BPResult(
            graph=graph,
            method=self.method,
            unary=u,
            log_beliefs=log_beliefs,
            messages=f2v,
            v2f=v2f,
            iterations=iterations,
            converged=bool(converged),
            max_delta=float(delta) if iterations else 0.0,
            message_updates=2 * n_edges * iterations,
        )
