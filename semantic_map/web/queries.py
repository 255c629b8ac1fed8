"""Spatial queries on an interpreted scene: the directed clique beliefs of the mentioned concepts.

A query is the pattern "first RELATION second" (a noun or ``None`` = any other object on each side) and
the side whose objects are asked for (Table V of the concept-web paper). For every ordered pair (a, b) the
belief that the directed clique "a RELATION b" is active with a's noun = first and b's noun = second is the
chain ``P(R = a REL b) P(N_a = first | R) P(N_b = second | R, N_a)`` — language clamping: the commanded
relation is conditioned on, then the first noun (only when it is named). Unnamed nouns contribute 1.

Two ways to condition (``QueryEngine(conditioning=...)``), one pair loop (:meth:`QueryEngine.score_pairs`)
that differs only in where the conditionals come from:

- ``"cliques"`` (default): from the scene's one converged BP run. The conditionals are read from the
  clique beliefs of the noun-relation factors — the pair cliques' ``b(N_i, R)`` and ``b(R, N_j)``
  (N_a and N_b independent given R, the Bethe approximation's local tree) or the triple clique's
  ``b(N_i, R, N_j)``; where a clique is no factor of the graph the noun's marginal stands in for its
  conditional. No BP reruns: every pair of every query costs a table lookup.
- ``"rerun"``: clamp the relation, reset the messages and rerun BP to convergence for
  ``P(N_a = first | R)``, then clamp the first noun too and rerun for ``P(N_b = second | R, N_a)``
  (reruns with the same clamps are made once per interpretation, its ``conditioned`` cache) — up to two
  runs per ordered pair; kept as the reference of the clique reading.

A pair matches when the commanded concepts remain active through the steps (``decision="map"``, default:
the relation is its variable's decided state, each named noun its object's most probable noun under the
conditioning) or when its clique belief reaches ``threshold`` (``"probability"``). The answer is the asked
side of every match; an empty answer is "no such object". Pairs whose running product falls below
``prune`` are not conditioned further.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from ..tabletop_data.queries import RELATION_PHRASE
from ..vocabulary import load_tabletop_vocabulary
from .factor_graph import FloatArray
from .interpret import SceneInterpretation
from .lbp import BPResult
from .scene_model import HybridMRF, SceneGraph
from .training_labels import AXES

__all__ = ["RELATION_TEXT", "Match", "QueryAnswer", "QueryEngine", "WebQuery"]

#: How an answer names a relation (Table V's wording).
RELATION_TEXT = RELATION_PHRASE


@dataclass(frozen=True)
class WebQuery:
    """ "first RELATION second", asked side ``"first"`` or ``"second"``; ``None`` noun = any other object."""

    first: str | None
    relation: str
    second: str | None
    asked: str = "first"

    def __post_init__(self) -> None:
        voc = load_tabletop_vocabulary()
        if self.relation not in voc.spatial_relations:
            raise InputError(f"unknown spatial relation {self.relation!r}; expected one of {voc.spatial_relations}")
        for side in (self.first, self.second):
            if side is not None and side not in voc.nouns:
                raise InputError(f"unknown noun {side!r} in a query; expected one of {voc.nouns} or None (any)")
        if self.asked not in ("first", "second"):
            raise InputError(f"asked must be 'first' or 'second', got {self.asked!r}")

    @property
    def target(self) -> str | None:
        return self.first if self.asked == "first" else self.second

    @property
    def form(self) -> str:
        """The Table V form name (as in ``datasets/tabletop/queries.json``), or ``"objects_rel_object"``."""
        if self.first is None:
            return "objects_rel_noun" if self.second is not None else "objects_rel_object"
        if self.second is None:
            return "noun_is_rel_what" if self.asked == "second" else "noun_rel_another"
        return "noun_rel_noun"


@dataclass(frozen=True)
class Match:
    """A directed clique "first RELATION second" with its belief."""

    first: int
    second: int
    belief: float


@dataclass(frozen=True)
class QueryAnswer:
    """The objects found (ids, ascending), each candidate's best belief, and the accepted matches."""

    query: WebQuery
    objects: tuple[int, ...]
    beliefs: Mapping[int, float]
    matches: tuple[Match, ...]
    reruns: int

    @property
    def no_such_object(self) -> bool:
        return not self.objects

    def describe(self, nouns: Mapping[int, str]) -> str:
        """Human-readable answer, e.g. ``cup 47 (0.93): on the right of box 12`` or ``No such object``."""
        if self.no_such_object:
            return "No such object"
        rel = RELATION_TEXT.get(self.query.relation, self.query.relation)
        lines = []
        for oid in self.objects:
            if self.query.asked == "first":
                others = [m.second for m in self.matches if m.first == oid]
                why = f"{rel} " + ", ".join(f"{nouns.get(o, 'object')} {o}" for o in others)
            else:
                others = [m.first for m in self.matches if m.second == oid]
                why = ", ".join(f"{nouns.get(o, 'object')} {o}" for o in others) + f" {rel} it"
            lines.append(f"{nouns.get(oid, 'object')} {oid} ({self.beliefs[oid]:.2f}): {why}")
        return "; ".join(lines)


class QueryEngine:
    """Answers :class:`WebQuery` objects on a :class:`SceneInterpretation`.

    Parameters
    ----------
    decision : how a candidate pair (a, b) is accepted.
        ``"map"`` (default): the commanded concepts must *remain active* — the relation is the decided state
        of its variable, and after clamping it (and the first noun) and rerunning, each named noun is its
        object's most probable noun; this is the paper's "only the concepts relevant to both the visual
        scene and the command remain active".
        ``"probability"``: the chained clique belief ``P(R) P(N_a | R) P(N_b | R, N_a)`` reaches
        ``threshold``.
    threshold : clique belief needed in the ``"probability"`` mode (default 0.5).
    prune : pairs whose running belief falls below this are not rerun (default 1e-3).
    reset_messages : with ``conditioning="rerun"``, rerun from fresh messages (the paper's reset; default
        True) instead of warm-starting from the scene's fixed point.
    conditioning : ``"cliques"`` (default: read the conditionals from the scene run's clique beliefs, no
        reruns) or ``"rerun"`` (clamp and rerun BP, up to two runs per ordered pair); see the module docstring.
    """

    def __init__(
        self,
        decision: str = "map",
        threshold: float = 0.5,
        prune: float = 1e-3,
        reset_messages: bool = True,
        conditioning: str = "cliques",
    ) -> None:
        if decision not in ("map", "probability"):
            raise InputError(f"decision must be 'map' or 'probability', got {decision!r}")
        conditioning = "cliques" if conditioning == "clique" else conditioning  # the singular, as the design spells it
        if conditioning not in ("cliques", "rerun"):
            raise InputError(f"conditioning must be 'cliques' or 'rerun', got {conditioning!r}")
        self.conditioning = conditioning
        if not 0.0 < threshold <= 1.0:
            raise InputError(f"threshold must lie in (0, 1], got {threshold!r}")
        self.decision = decision
        self.threshold = float(threshold)
        self.prune = float(prune)
        self.reset_messages = bool(reset_messages)

    def answer(self, interpretation: SceneInterpretation, query: WebQuery, mrf: HybridMRF) -> QueryAnswer:
        """Answer ``query``; ``mrf`` must be the model that produced ``interpretation``."""
        scores, reruns = self.score_pairs(interpretation, query, mrf)
        return self._collect(interpretation.scene_graph, query, scores, reruns)

    def score_pairs(
        self, interpretation: SceneInterpretation, query: WebQuery, mrf: HybridMRF | None = None
    ) -> tuple[dict[tuple[int, int], tuple[float, bool]], int]:
        """Per ordered pair of graph positions (i, j) whose belief reaches ``prune``: (the chained belief of
        "i RELATION j" with the named nouns, whether the commanded concepts stay decided); and the BP reruns made.

        One loop for both conditionings: only where ``P(N_i | R)`` and ``P(N_j | R, N_i)`` come from differs
        (the scene run's clique beliefs, or clamped reruns of ``mrf``)."""
        sg = interpretation.scene_graph
        base = interpretation.result
        nouns = load_tabletop_vocabulary().nouns
        if self.conditioning == "cliques":
            cond: _Conditionals = _CliqueConditionals(interpretation, query.relation)
        else:
            if mrf is None:
                raise InputError("QueryEngine(conditioning='rerun') needs the model's HybridMRF to rerun BP")
            cond = _RerunConditionals(interpretation, mrf, None if self.reset_messages else base.messages)
        map_mode = self.decision == "map"
        n = sg.n_objects
        scores: dict[tuple[int, int], tuple[float, bool]] = {}
        for i in range(n):
            for j in range(n):
                if i == j:
                    continue
                var, state = sg.relation_slot(i, j, query.relation)
                marg = base.marginal(var)
                p = float(marg[state])
                active = int(np.argmax(marg)) == state
                first_k: int | None = None
                for side, noun in ((0, query.first), (1, query.second)):
                    if noun is None or p < self.prune or (map_mode and not active):
                        continue
                    k = nouns.index(noun)
                    dist = cond.first(i, j, var, state) if side == 0 else cond.second(i, j, var, state, first_k)
                    p *= float(dist[k])
                    active = active and int(np.argmax(dist)) == k
                    first_k = k if side == 0 else first_k
                if p >= self.prune:
                    scores[(i, j)] = (p, active)
        return scores, cond.reruns

    def _collect(
        self, sg: SceneGraph, query: WebQuery, scores: Mapping[tuple[int, int], tuple[float, bool]], reruns: int
    ) -> QueryAnswer:
        map_mode = self.decision == "map"
        best: dict[int, float] = {}
        matches = []
        for (i, j), (p, active) in scores.items():
            a, b = sg.object_ids[i], sg.object_ids[j]
            asked = a if query.asked == "first" else b
            best[asked] = max(best.get(asked, 0.0), p)
            if active if map_mode else p >= self.threshold:
                matches.append(Match(a, b, p))
        found = tuple(sorted({m.first if query.asked == "first" else m.second for m in matches}))
        matches.sort(key=lambda m: (-m.belief, m.first, m.second))
        return QueryAnswer(query, found, MappingProxyType(best), tuple(matches), reruns)


class _Conditionals:
    """Where a query's noun conditionals come from: ``first`` = P(N_i | R_ij = state), ``second`` =
    P(N_j | R_ij = state, N_i = first_k) (first_k None: the first noun is not named)."""

    reruns = 0

    def first(self, i: int, j: int, var: int, state: int) -> FloatArray:
        raise NotImplementedError

    def second(self, i: int, j: int, var: int, state: int, first_k: int | None) -> FloatArray:
        raise NotImplementedError


class _CliqueConditionals(_Conditionals):
    """From the scene run's noun-relation clique beliefs, b(N_i, R, N_j) of the relation's axis: no rerun."""

    def __init__(self, interpretation: SceneInterpretation, relation: str) -> None:
        sg = interpretation.scene_graph
        axis = next(a for a, pair in AXES.items() if relation in pair)
        self.joint = _pair_joints(sg, interpretation.result, axis)  # (pairs, 6, 3, 6), triu order
        n = sg.n_objects
        self.pair_index = np.full((n, n), -1, dtype=np.intp)
        self.pair_index[np.triu_indices(n, 1)] = np.arange(self.joint.shape[0])

    def _given(self, i: int, j: int, state: int) -> FloatArray:
        """The pair's local table given R = state, axes (N_i, N_j) in query order, normalised."""
        given = self.joint[self.pair_index[min(i, j), max(i, j)], :, state, :]
        given = given if i < j else given.T
        total = given.sum()
        return given / total if total > 0 else np.full_like(given, 1.0 / given.size)

    def first(self, i: int, j: int, var: int, state: int) -> FloatArray:
        return np.asarray(self._given(i, j, state).sum(axis=1))

    def second(self, i: int, j: int, var: int, state: int, first_k: int | None) -> FloatArray:
        given = self._given(i, j, state)
        row = given[first_k] if first_k is not None else given.sum(axis=0)
        return row / row.sum() if row.sum() > 0 else np.full_like(row, 1.0 / row.size)


class _RerunConditionals(_Conditionals):
    """Clamp the relation (then the first noun) and rerun BP; runs with the same clamps are made once per
    interpretation (its ``conditioned`` cache)."""

    def __init__(self, interpretation: SceneInterpretation, mrf: HybridMRF, init: Any) -> None:
        self.interp = interpretation
        self.mrf = mrf
        self.init = init
        self.n_nouns = len(load_tabletop_vocabulary().nouns)

    def _nouns(self, clamps: dict[int, int]) -> FloatArray:
        key = tuple(sorted(clamps.items()))
        nouns = self.interp.conditioned.get(key)
        if nouns is None:
            sg = self.interp.scene_graph
            res = self.mrf.run(sg, clamps=clamps, init=self.init)
            self.reruns += 1
            nouns = np.exp(res.log_beliefs[sg.noun_var, : self.n_nouns])
            self.interp.conditioned[key] = nouns
        return np.asarray(nouns)

    def first(self, i: int, j: int, var: int, state: int) -> FloatArray:
        return self._nouns({var: state})[i]

    def second(self, i: int, j: int, var: int, state: int, first_k: int | None) -> FloatArray:
        clamps = {var: state}
        if first_k is not None:
            clamps[int(self.interp.scene_graph.noun_var[i])] = first_k
        return self._nouns(clamps)[j]


def _factor_tables(res: BPResult, factors: npt.NDArray[np.intp]) -> FloatArray:
    """The normalised belief tables of ``factors`` (all of one shape), axes in the order they were added."""
    graph = res.graph
    out = None
    by_group: dict[int, FloatArray] = {}
    for row, f in enumerate(factors):
        g, r = graph.factor_location[int(f)]
        if g not in by_group:
            by_group[g] = np.exp(res.group_log_beliefs(g))
        table = np.transpose(by_group[g][r], np.argsort(graph.groups[g].perms[r]))
        if out is None:
            out = np.empty((len(factors), *table.shape))
        out[row] = table
    return out if out is not None else np.zeros((0,))


def _pair_joints(sg: SceneGraph, res: BPResult, axis: str) -> FloatArray:
    """Per pair i < j (``triu_indices`` order) the local belief ``b(N_i, R_ij, N_j)`` of one axis,
    ``P(R) P(N_i | R) P(N_j | R)`` from the pair cliques (or the triple clique's belief), (pairs, 6, 3, 6)."""
    n = sg.n_objects
    iu = np.triu_indices(n, 1)
    beliefs = np.exp(res.log_beliefs)
    d_noun = int(res.graph.cardinality[sg.noun_var[0]]) if n else 0
    p_i = beliefs[sg.noun_var[iu[0]], :d_noun]  # (pairs, 6)
    p_j = beliefs[sg.noun_var[iu[1]], :d_noun]
    p_r = beliefs[sg.relation_var[axis][iu], :3]  # (pairs, 3)
    factors = sg.relation_factors.get(axis)
    m = len(iu[0])
    if factors is not None and factors.shape[1] == 1:  # the triple clique
        have = factors[:, 0] >= 0
        joint = p_i[:, :, None, None] * p_r[:, None, :, None] * p_j[:, None, None, :]
        if have.any():
            joint[have] = _factor_tables(res, factors[have, 0])
        return np.asarray(joint)
    first = p_i[:, :, None] * p_r[:, None, :]  # b(N_i, R) if no clique joins them
    second = p_r[:, :, None] * p_j[:, None, :]  # b(R, N_j)
    for col, table in ((0, first), (1, second)):
        have = factors[:, col] >= 0 if factors is not None else np.zeros(m, dtype=bool)
        if have.any():
            assert factors is not None
            table[have] = _factor_tables(res, factors[have, col])
    with np.errstate(invalid="ignore", divide="ignore"):
        cond_i = first / first.sum(axis=1, keepdims=True)  # P(N_i | R)
        cond_j = second / second.sum(axis=2, keepdims=True)  # P(N_j | R)
    cond_i = np.nan_to_num(cond_i, nan=1.0 / max(d_noun, 1))
    cond_j = np.nan_to_num(cond_j, nan=1.0 / max(d_noun, 1))
    return np.asarray(p_r[:, None, :, None] * cond_i[:, :, :, None] * cond_j[:, None, :, :])
