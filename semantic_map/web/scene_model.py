"""The per-scene hybrid MRF: one short-term copy of the concept web per object, joined by directed relations.

Variables (the concrete formulation of docs/design.md, "The scene model"):

- ``N_i``: the noun of object i (6 states);
- ``A_i^k``: adjective pair k of object i (2 states; antonyms exclusive by construction);
- ``V_i^v``: verb v for object i (2 states: active, not active; one per verb). Where the behaviour was
  applied to the object its unary is the verb detector's P(active | effect) and it is a variable of loopy BP;
  elsewhere (``unobserved_verbs="readout"``, default) it is read out after BP from the object's noun and
  adjective beliefs through the same cliques, under the verb's prior (see :class:`HybridMRF`);
- ``R_ij^axis`` for every unordered pair i < j and axis (vertical, lateral, depth): 3 states read
  "i STATE j" — (on, below, neither), (left, right, neither), (in_front_of, behind, neither) — so inverse
  relations are consistent by construction.

Factors: the unaries (:mod:`semantic_map.web.evidence`); the short-term web ``N_i - A_i^k``,
``N_i - V_i^v`` and ``A_i^k - V_i^v`` from the concept web's co-occurrence tables (only those the
significance test left a clique); and the directed relation cliques: per axis
variable the two clique nodes of the hybrid MRF, (N_i, R_ij) — i as first noun — and (R_ij, N_j) — j as
second noun — (``relation_clique="pair"``, default) or the single (N_i, R_ij, N_j) table
(``"triple"``). ``use_web=False`` drops every web factor: the prototypes alone.

By default (``nouns_from_relations=True``) those noun-relation cliques are factors of loopy BP joining the
nouns and the relations, as in the paper's hybrid MRF. As an option (``False``) each is folded into its
relation variable's unary instead, averaged over the noun detectors' probabilities of the two objects,
``log sum_{a,b} P_i(a) P_j(b) exp(psi(a, R, b))`` — a relation is read in the light of what the objects are
seen to be, and a noun is never renamed to fit a relation. See :class:`HybridMRF`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from .concept_web import ConceptWeb
from .evidence import SceneUnaries
from .factor_graph import CompiledGraph, FactorGraph, FloatArray, IntArray
from .lbp import BPResult, LoopyBP, Method
from .training_labels import AXES, axis_states

__all__ = ["HybridMRF", "RelationClique", "SceneGraph"]


class RelationClique(StrEnum):
    """How a relation variable is tied to the nouns of its two objects."""

    PAIR = "pair"  # two clique nodes (N_i, R) and (R, N_j) — the paper's hybrid MRF
    TRIPLE = "triple"  # one (N_i, R, N_j) table — the stronger variant


@dataclass(frozen=True)
class SceneGraph:
    """A scene's compiled factor graph and where each concept variable lives in it.

    ``relation_var[axis][i, j]`` (i < j, scene positions) is the variable of that axis; -1 elsewhere.
    ``verb_var[i, v]`` is the variable of verb v for object i, -1 where the verb is read out after BP
    (``verb_readout``) or the scene has no verbs (unaries without verbs). ``relation_factors[axis]`` holds, per pair
    i < j of ``iu = triu_indices(n, 1)`` order, the factor ids of that axis' noun-relation cliques: columns
    (N_i, R_ij) and (R_ij, N_j) for pair cliques, one (N_i, R_ij, N_j) column for the triple; -1 where the
    clique is not a factor of the graph (dropped as flat, folded into the unaries, or no web).
    """

    object_ids: tuple[int, ...]
    graph: CompiledGraph
    noun_var: IntArray
    adjective_var: IntArray
    verb_var: IntArray
    relation_var: Mapping[str, IntArray]
    use_web: bool
    relation_factors: Mapping[str, IntArray] = field(default_factory=dict)
    verb_applied: npt.NDArray[np.bool_] | None = None  # (n, 13): behaviours applied (their effects are evidence)
    #: the verbs outside loopy BP: (unary (n, 13, 2), noun-verb (13, 6, 2), adjective-verb (13, K, 2, 2)) tables
    verb_readout: tuple[FloatArray, FloatArray, FloatArray] | None = None

    def read_verbs(self, log_beliefs: FloatArray) -> FloatArray:
        """(n, 13) belief of each verb being active: BP's belief where the verb is a variable, else the
        readout ``u(s) + log sum_n b(n) exp(psi_NV(n, s)) + sum_k log sum_a b_k(a) exp(psi_AV(a, s))``."""
        n = self.n_objects
        out = np.full(self.verb_var.shape, np.nan)
        b = np.exp(log_beliefs)
        inside = self.verb_var >= 0
        out[inside] = b[self.verb_var[inside], 0]
        if self.verb_readout is not None and (~inside).any():
            unary, nv, av = self.verb_readout
            k_pairs = self.adjective_var.shape[1]
            bn = b[self.noun_var, : nv.shape[1]]  # (n, 6)
            ba = b[self.adjective_var.reshape(-1), :2].reshape(n, k_pairs, 2)
            log = unary + np.log(np.einsum("in,vns->ivs", bn, np.exp(nv)))
            log = log + np.log(np.einsum("ika,vkas->ivks", ba, np.exp(av))).sum(axis=2)
            p = np.exp(log - np.logaddexp(log[..., 0], log[..., 1])[..., None])
            out[~inside] = p[..., 0][~inside]
        return out

    @property
    def n_objects(self) -> int:
        return len(self.object_ids)

    def position(self, object_id: int) -> int:
        try:
            return self.object_ids.index(object_id)
        except ValueError:
            raise InputError(f"object {object_id} is not in the scene; it holds {list(self.object_ids)}") from None

    def relation_slot(self, i: int, j: int, relation: str) -> tuple[int, int]:
        """(variable, state) of "i RELATION j" for scene positions i != j."""
        if i == j:
            raise InputError("a relation needs two different objects")
        for axis, pair in AXES.items():
            if relation in pair:
                k = pair.index(relation)
                if i < j:
                    return int(self.relation_var[axis][i, j]), k
                return int(self.relation_var[axis][j, i]), 1 - k
        known = [r for p in AXES.values() for r in p]
        raise InputError(f"unknown spatial relation {relation!r}; expected one of {known}")


class HybridMRF:
    """Builds and runs a scene's hybrid MRF.

    Parameters
    ----------
    use_web : include the web factors (default True); False gives the prototypes-only baseline.
    relation_clique : :class:`RelationClique` (default ``"pair"``).
    web_weight : scale of the noun-adjective, noun-verb and adjective-verb clique log-potentials (default 1.0).
    noun_adjective_weight : a further scale of the noun-adjective cliques alone (default 1.0: the paper's web). The
        noun and adjective classifiers read one segment's features, so the cliques count part of one piece of
        evidence twice; the robot calibration fits this weight on out-of-fold readings of its percepts
        (:mod:`semantic_map.web.clique_weight`) and sets it here.
    relation_weight : scale of the relation clique log-potentials (default 1.0).
    relation_presence : add per pair the clique over its three axis variables that penalises "no relation
        on any axis" (:meth:`ConceptWeb.relation_presence_table`; default False). The formations are made to
        stand in a relation, so "never in no relation" is how they were sampled, not a regularity of tables:
        a ball in a cup, or an object leaning on another, stands in none. With the standardised relation
        distances the clique costs relations on the development seeds 100-109 (realistic: 99.3 % without,
        98.8 % with; before standardising 98.2 / 98.1).
    nouns_from_relations : whether the noun-relation cliques join the nouns and the relations in loopy BP
        (default True: the hybrid MRF of the paper and docs/design.md, the directed cliques as factor nodes), so
        that a relation can rename a noun, or are folded into the relation unaries under the noun detectors'
        probabilities (False; see the module docstring): the web then corrects a relation by the nouns (a ball
        seen on a ball is dismissed, Table IV) but never a noun by a relation. A relation
        unary is no better founded than a noun unary: a ball dropped into a cup is seen as stacked with
        probability 0.97, and joined, the clique "a ball carries nothing" (-4.15) then renamed a ball seen at
        0.83 as a tool. Development seeds 100-109 (realistic, 663 objects, 3699 relations, 3000 queries), web
        with True / False: nouns 650 / 652 (prototypes alone 652), relations 3673 / 3673 (3668), queries
        2921 / 2925 (2923).
    relation_exclusion : add to that clique the learned exclusion of "stacked and beside / behind"
        (:meth:`ConceptWeb.relation_exclusion_table`; default True).
    drop_flat_cliques : leave out cliques whose table is constant (every entry pruned to 0 by the web's
        significance test): they send uniform messages, so no belief changes, only the work (default True).
    unobserved_verbs : how a verb whose behaviour was not applied to the object enters: ``"readout"`` (default)
        — after BP, from the object's noun and adjective beliefs through the noun-verb and adjective-verb cliques
        under the verb's prior (what an object of that noun and those adjectives does: "can be knocked down"),
        so that a prediction adds no evidence; ``"joint"`` — a variable of loopy BP with the prior as its unary.
        Joined, the pairwise cliques count a verb's tie to the noun and to the adjectives twice and push the
        nouns: a short box, whose knock_down clique (+0.81) and the short one (-1.25) agree that it will not
        tip, then loses 0.27 in log belief against a cup (no clique) and is renamed a cup (held-out seeds
        10007, 20011, 30103, 60013, 5 realistic scenes each, model of datasets/tabletop_large: nouns with the
        web 87/91 joint, 88/91 readout; queries 381 / 386 of 400; the readout's are those of the former web, which
        had no verb cliques).
    method, damping, tol, max_iter : loopy BP options (defaults sum-product, 0.5, 1e-6, 100).
    """

    def __init__(
        self,
        use_web: bool = True,
        relation_clique: RelationClique | str = RelationClique.PAIR,
        web_weight: float = 1.0,
        relation_weight: float = 1.0,
        noun_adjective_weight: float = 1.0,
        relation_presence: bool = False,
        relation_exclusion: bool = True,
        nouns_from_relations: bool = True,
        drop_flat_cliques: bool = True,
        unobserved_verbs: str = "readout",
        method: Method | str = Method.SUM_PRODUCT,
        damping: float = 0.5,
        tol: float = 1e-6,
        max_iter: int = 100,
    ) -> None:
        self.use_web = bool(use_web)
        self.relation_clique = RelationClique(relation_clique)
        self.web_weight = float(web_weight)
        self.relation_weight = float(relation_weight)
        self.noun_adjective_weight = float(noun_adjective_weight)
        if not (np.isfinite(self.noun_adjective_weight) and self.noun_adjective_weight >= 0):
            raise InputError(f"noun_adjective_weight must be a finite number >= 0, got {noun_adjective_weight!r}")
        self.relation_presence = bool(relation_presence)
        self.relation_exclusion = bool(relation_exclusion)
        self.nouns_from_relations = bool(nouns_from_relations)
        self.drop_flat_cliques = bool(drop_flat_cliques)
        if unobserved_verbs not in ("readout", "joint"):
            raise InputError(f"unobserved_verbs must be 'readout' or 'joint', got {unobserved_verbs!r}")
        self.unobserved_verbs = unobserved_verbs
        self.bp = LoopyBP(method=method, damping=damping, tol=tol, max_iter=max_iter)

    def build(self, unaries: SceneUnaries, web: ConceptWeb | None) -> SceneGraph:
        use_web = self.use_web and web is not None
        n = len(unaries.object_ids)
        g = FactorGraph()
        nouns = web.nouns_ if web is not None else tuple(f"noun{c}" for c in range(unaries.noun.shape[1]))
        noun_var = g.add_variables([f"N{i}" for i in range(n)], len(nouns), unaries.noun, nouns)
        k_pairs = unaries.adjective.shape[1]
        names = [f"A{i}.{k}" for i in range(n) for k in range(k_pairs)]
        adjective_var = g.add_variables(names, 2, unaries.adjective.reshape(n * k_pairs, 2)).reshape(n, k_pairs)
        n_verbs = 0 if unaries.verb is None else unaries.verb.shape[1]
        verb_var = np.full((n, n_verbs), -1, dtype=np.intp)
        readout = None
        if unaries.verb is not None:
            joint = np.ones((n, n_verbs), dtype=bool)
            if self.unobserved_verbs == "readout":
                applied = unaries.verb_applied
                joint = np.zeros((n, n_verbs), dtype=bool) if applied is None else np.asarray(applied, dtype=bool)
                k_pairs = unaries.adjective.shape[1]
                nv = np.zeros((n_verbs, len(nouns), 2))
                av = np.zeros((n_verbs, k_pairs, 2, 2))
                if use_web:
                    assert web is not None
                    tables = web.clique_tables()
                    nv = self.web_weight * np.stack(tables.noun_verb)
                    av = self.web_weight * np.stack([np.stack(t) for t in tables.adjective_verb])
                readout = (np.asarray(unaries.verb, dtype=np.float64), nv, av)
            rows, cols = np.nonzero(joint)
            if len(rows):
                vnames = [f"V{i}.{v}" for i, v in zip(rows, cols, strict=True)]
                verb_var[rows, cols] = g.add_variables(vnames, 2, unaries.verb[rows, cols])
        relation_var: dict[str, IntArray] = {}
        iu = np.triu_indices(n, 1)
        relation = unaries.relation
        if use_web and not self.nouns_from_relations:
            assert web is not None
            relation = self.fold_relation_cliques(unaries, web)
        for axis in AXES:
            rv = np.full((n, n), -1, dtype=np.intp)
            names = [f"R{i},{j}.{axis}" for i, j in zip(*iu, strict=True)]
            rv[iu] = g.add_variables(names, 3, relation[axis][iu], axis_states(axis))
            relation_var[axis] = rv
        relation_factors = {axis: np.full((len(iu[0]), 2), -1, dtype=np.intp) for axis in AXES}
        if use_web:
            assert web is not None
            relation_factors = self._add_web(g, web, noun_var, adjective_var, verb_var, relation_var)
        return SceneGraph(
            unaries.object_ids,
            g.compile(),
            noun_var,
            adjective_var,
            verb_var,
            relation_var,
            use_web,
            relation_factors,
            unaries.verb_applied,
            readout,
        )

    def fold_relation_cliques(self, unaries: SceneUnaries, web: ConceptWeb) -> dict[str, FloatArray]:
        """The relation unaries (axis -> (n, n, 3), read "i STATE j") with the noun-relation cliques folded in
        under the noun unaries' probabilities ``P_i``: ``+ log sum_a P_i(a) exp(w psi_1(a, R))
        + log sum_b P_j(b) exp(w psi_2(R, b))`` (pair cliques) or ``+ log sum_{a,b} P_i(a) P_j(b)
        exp(w psi(a, R, b))`` (triple), ``w`` = ``relation_weight``."""
        tables = web.clique_tables()
        noun = np.asarray(unaries.noun, dtype=np.float64)
        p = np.exp(noun - noun.max(axis=1, keepdims=True))
        p /= p.sum(axis=1, keepdims=True)
        w = self.relation_weight
        out: dict[str, FloatArray] = {}
        for axis, rel in unaries.relation.items():
            if self.relation_clique is RelationClique.TRIPLE:
                t = np.exp(w * tables.relation_triple[axis])  # (6, 3, 6)
                extra = np.log(np.einsum("ia,arb,jb->ijr", p, t, p))
            else:
                first, second = tables.relation_pair[axis]
                a = np.log(p @ np.exp(w * first))  # (n, 3): i as first noun
                b = np.log(p @ np.exp(w * second).T)  # (n, 3): j as second noun
                extra = a[:, None, :] + b[None, :, :]
            out[axis] = np.asarray(rel + extra)
        return out

    def _add_web(
        self,
        g: FactorGraph,
        web: ConceptWeb,
        noun_var: IntArray,
        adjective_var: IntArray,
        verb_var: IntArray,
        relation_var: Mapping[str, IntArray],
    ) -> dict[str, IntArray]:
        """Adds the web factors; returns the noun-relation clique factor ids (``SceneGraph.relation_factors``)."""
        n = len(noun_var)
        tables = web.clique_tables()

        def add(variables: IntArray, table: FloatArray, name: str) -> IntArray:
            if self.drop_flat_cliques and np.ptp(table) == 0.0:
                # a constant clique sends uniform messages: leaving it out changes no belief
                return np.full(len(variables), -1, dtype=np.intp)
            return g.add_factors(variables, table, name)

        for k in range(adjective_var.shape[1]):
            table = self.web_weight * self.noun_adjective_weight * tables.noun_adjective[k]
            add(np.stack([noun_var, adjective_var[:, k]], axis=1), table, f"N-A.{k}")
        for v in range(verb_var.shape[1]):
            have = np.flatnonzero(verb_var[:, v] >= 0)
            if not len(have):
                continue
            vv = verb_var[have, v]
            add(np.stack([noun_var[have], vv], axis=1), self.web_weight * tables.noun_verb[v], f"N-V.{v}")
            for k in range(adjective_var.shape[1]):
                table = self.web_weight * tables.adjective_verb[v][k]
                add(np.stack([adjective_var[have, k], vv], axis=1), table, f"A.{k}-V.{v}")
        iu = np.triu_indices(n, 1)
        factors = {axis: np.full((len(iu[0]), 2), -1, dtype=np.intp) for axis in AXES}
        for axis, rv in relation_var.items() if self.nouns_from_relations else ():
            r, ni, nj = rv[iu], noun_var[iu[0]], noun_var[iu[1]]
            if self.relation_clique is RelationClique.TRIPLE:
                triple = self.relation_weight * tables.relation_triple[axis]
                factors[axis] = add(np.stack([ni, r, nj], axis=1), triple, f"N-R.{axis}-N")[:, None]
            else:
                first, second = tables.relation_pair[axis]
                factors[axis][:, 0] = add(np.stack([ni, r], axis=1), self.relation_weight * first, f"N-R.{axis}")
                factors[axis][:, 1] = add(np.stack([r, nj], axis=1), self.relation_weight * second, f"R.{axis}-N")
        trio_table = np.zeros((3, 3, 3))
        if self.relation_presence:
            trio_table = trio_table + tables.relation_presence
        if self.relation_exclusion:
            trio_table = trio_table + tables.relation_exclusion
        if n > 1 and (self.relation_presence or self.relation_exclusion):
            trio = np.stack([relation_var[axis][iu] for axis in AXES], axis=1)
            add(trio, self.relation_weight * trio_table, "R.vertical-R.lateral-R.depth")
        return factors

    def run(
        self,
        scene: SceneGraph,
        clamps: Mapping[int, int] | None = None,
        unary: FloatArray | None = None,
        init: FloatArray | None = None,
    ) -> BPResult:
        """Loopy BP on the scene graph, optionally with clamped variables (language input)."""
        return self.bp.run(scene.graph, unary=unary, init=init, clamps=clamps)
