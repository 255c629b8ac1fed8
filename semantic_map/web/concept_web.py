"""The long-term concept web: concept nodes and co-occurrence cliques learned from training data.

Nodes are the vocabulary's concepts (nouns, adjectives, verbs, spatial relations). An edge joins two
concepts that co-occurred in a training instance (an object for noun/adjective/verb, a formation for a
relation and its nouns); relation edges are directed — (first noun -> relation) and (relation -> second
noun), the two clique nodes of a directed relation in the hybrid MRF.

Clique potentials are smoothed, PMI-style log-potentials (reconstruction; the paper leaves them open):

    log_potential(a, b) = log((n_ab + alpha) / (E_ab + alpha)),   E_ab = n_a * n_b / N

with ``alpha`` the parameter ``smoothing``. Frequent co-occurrence raises a configuration, co-occurrence
rarer than chance lowers it, and a pair that never co-occurred although chance expects it often (anything
*on* a ball) is strongly suppressed. For a relation variable the "neither" state carries no clique by
default (``neither_potential="zero"``): cliques exist only between active concepts, as in the paper's
energy, which sums over active concepts and their cliques.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

import numpy as np

from ..errors import InputError, ModelError
from ..vocabulary import TabletopVocabulary, load_tabletop_vocabulary
from .factor_graph import FloatArray
from .training_labels import (
    AXES,
    FormationLabels,
    TrainingFormation,
    TrainingObject,
)

__all__ = ["CliqueTables", "ConceptWeb", "NeitherPotential"]


class NeitherPotential(StrEnum):
    """What the relation cliques say about the "neither" state of an axis variable."""

    ZERO = "zero"  # no clique: log-potential 0 (default)
    PMI = "pmi"  # smoothed PMI like the active states


def _pmi(joint: FloatArray, row: FloatArray, col: FloatArray, total: float, alpha: float) -> FloatArray:
    expected = np.outer(row, col) / max(total, 1.0)
    return np.asarray(np.log((joint + alpha) / (expected + alpha)))


@dataclass(frozen=True)
class CliqueTables:
    """The clique log-potential tables of a fitted web (see the :class:`ConceptWeb` methods)."""

    noun_adjective: tuple[FloatArray, ...]  # per adjective pair, (6, 2)
    noun_verb: FloatArray  # (6, 13)
    relation_pair: Mapping[str, tuple[FloatArray, FloatArray]]  # axis -> (N_i, R) (6, 3), (R, N_j) (3, 6)
    relation_triple: Mapping[str, FloatArray]  # axis -> (6, 3, 6)
    relation_presence: FloatArray  # (3, 3, 3) over (vertical, lateral, depth)
    relation_exclusion: FloatArray  # (3, 3, 3) over (vertical, lateral, depth)


class ConceptWeb:
    """Co-occurrence counts and clique log-potentials (sklearn-style: parameters in ``__init__``, ``fit``).

    Parameters
    ----------
    smoothing : ``alpha`` of the smoothed PMI (pseudo-counts), default 0.5.
    augment_inverse : count every formation also in its inverse reading ("A on B" is "B below A");
        default True, so the two directions of a relation get consistent tables.
    neither_potential : see :class:`NeitherPotential`; default ``"zero"``.
    relation_reference : the chance level of the relation cliques. ``"objects"`` (default): a formation's
        two objects are drawn from the training objects, so without any physical preference a noun appears in
        a relation as often as its share among the training objects; E = n_state * share(noun). A relation
        physics spoils for a noun (anything on a ball) falls below it. ``"formations"``: the plain PMI
        against the nouns' frequency over all formations (which then also reflects how often *other*
        relations failed for that noun).
    formation_labels : :class:`FormationLabels` — ``"axes"`` (default): count every formation on every axis
        by its physical truth (its ``axes``; formations without them fall back to the designed relation);
        ``"designed"``: the designed relation only (a formation tells its own axis, and stacked vs not).
    significance_z : a clique entry departs from 0 only where its count differs from chance by at least this
        many Poisson standard deviations, ``|n - E| >= z sqrt(E)`` (default 3.0; 0 keeps every entry). Chance
        fluctuations of a few hundred formations would otherwise add up over the many relations of a scene,
        and with 45 training objects a noun-adjective link at 2 sigma (edgy -> box) misleads as often as it
        helps (square cups).
    vocabulary : the tabletop vocabulary (default: the shipped one).
    """

    def __init__(
        self,
        smoothing: float = 0.5,
        augment_inverse: bool = True,
        neither_potential: NeitherPotential | str = NeitherPotential.ZERO,
        relation_reference: str = "objects",
        significance_z: float = 3.0,
        formation_labels: FormationLabels | str = FormationLabels.AXES,
        vocabulary: TabletopVocabulary | None = None,
    ) -> None:
        self.formation_labels = FormationLabels(formation_labels)
        if smoothing <= 0:
            raise InputError(f"smoothing must be positive (pseudo-counts), got {smoothing!r}")
        self.smoothing = float(smoothing)
        self.augment_inverse = bool(augment_inverse)
        self.neither_potential = NeitherPotential(neither_potential)
        if relation_reference not in ("objects", "formations"):
            raise InputError(f"relation_reference must be 'objects' or 'formations', got {relation_reference!r}")
        self.relation_reference = relation_reference
        if significance_z < 0:
            raise InputError(f"significance_z must be >= 0, got {significance_z!r}")
        self.significance_z = float(significance_z)
        self.vocabulary = vocabulary if vocabulary is not None else load_tabletop_vocabulary()

    # -- fitting ----------------------------------------------------------------------------------------
    def fit(self, objects: Sequence[TrainingObject], formations: Sequence[TrainingFormation]) -> ConceptWeb:
        voc = self.vocabulary
        nouns = {n: i for i, n in enumerate(voc.nouns)}
        adjectives = [a for pair in voc.adjective_pairs for a in pair]
        adj = {a: i for i, a in enumerate(adjectives)}
        verbs = {v: i for i, v in enumerate(voc.verbs)}
        rels = {r: i for i, r in enumerate(voc.spatial_relations)}
        if not objects or not formations:
            raise ModelError("the concept web needs training objects and training formations")
        na = np.zeros((len(nouns), len(adj)))
        aa = np.zeros((len(adj), len(adj)))
        nv = np.zeros((len(nouns), len(verbs)))
        n_count = np.zeros(len(nouns))
        for k, o in enumerate(objects):
            n = self._lookup(nouns, o.noun, "noun", k)
            a_idx = [self._lookup(adj, a, "adjective", k) for a in o.adjectives]
            n_count[n] += 1
            na[n, a_idx] += 1
            aa[np.ix_(a_idx, a_idx)] += 1
            for v in o.verbs:
                nv[n, self._lookup(verbs, v, "verb", k)] += 1
        observations: list[tuple[int, int, dict[str, int | None]]] = []
        for k, f in enumerate(formations):
            a, b = self._lookup(nouns, f.first, "noun", k), self._lookup(nouns, f.second, "noun", k)
            self._lookup(rels, f.relation, "relation", k)
            observations.append((a, b, f.states(self.formation_labels)))
            if self.augment_inverse:
                observations.append((b, a, f.inverse(voc).states(self.formation_labels)))
        triple = np.zeros((len(nouns), len(rels), len(nouns)))
        axis_triple = {axis: np.zeros((len(nouns), 3, len(nouns))) for axis in AXES}
        # per axis: the observations whose state on the axis is known, and how many of those are "neither"
        known_axis = {axis: 0 for axis in AXES}
        neither_axis = {axis: 0 for axis in AXES}
        # joint (vertical, horizontal) states of the observations that tell both
        vertical_joint = {axis: np.zeros((3, 3)) for axis in ("lateral", "depth")}
        no_relation = 0
        for a, b, states in observations:
            for axis, st in states.items():
                # an unknown state counts as the designed label reads it ("neither" off its axis), as before
                axis_triple[axis][a, 2 if st is None else st, b] += 1
                if st is not None:
                    known_axis[axis] += 1
                    neither_axis[axis] += int(st == 2)
                    if st < 2:
                        triple[a, rels[AXES[axis][st]], b] += 1
            for axis, joint in vertical_joint.items():
                s_v, s_h = states["vertical"], states[axis]
                if s_v is not None and s_h is not None:
                    joint[s_v, s_h] += 1
            no_relation += int(all(st == 2 for st in states.values()))
        self._clique_tables: CliqueTables | None = None
        self.nouns_: tuple[str, ...] = voc.nouns
        self.adjectives_: tuple[str, ...] = tuple(adjectives)
        self.verbs_: tuple[str, ...] = voc.verbs
        self.relations_: tuple[str, ...] = voc.spatial_relations
        self.n_objects_ = len(objects)
        self.n_observations_ = len(observations)
        self.axis_neither_share_: dict[str, float] = {
            axis: neither_axis[axis] / max(known_axis[axis], 1) for axis in AXES
        }
        self.no_relation_count_ = no_relation  # observations known to stand in no relation on any axis
        self.noun_counts_: FloatArray = n_count
        self.noun_adjective_counts_: FloatArray = na
        self.adjective_adjective_counts_: FloatArray = aa
        self.noun_verb_counts_: FloatArray = nv
        self.relation_triple_counts_: FloatArray = triple  # [first noun, relation, second noun]
        self.axis_triple_counts_: dict[str, FloatArray] = axis_triple  # [first noun, state, second noun]
        self.vertical_joint_counts_: dict[str, FloatArray] = vertical_joint  # horizontal axis -> [v state, h state]
        return self

    @staticmethod
    def _lookup(index: Mapping[str, int], name: str, kind: str, k: int) -> int:
        if name not in index:
            raise InputError(f"training instance {k}: unknown {kind} {name!r}; expected one of {tuple(index)}")
        return index[name]

    def _check(self) -> None:
        if not hasattr(self, "nouns_"):
            raise ModelError("ConceptWeb is not fitted; call fit(objects, formations) first")

    # -- clique tables ----------------------------------------------------------------------------------
    def noun_adjective_table(self, pair: int) -> FloatArray:
        """(6, 2) log-potentials between the noun and adjective pair ``pair`` (state 0: its first adjective)."""
        self._check()
        cols = [2 * pair, 2 * pair + 1]
        joint = self.noun_adjective_counts_[:, cols]
        return self._potential(joint, np.outer(self.noun_counts_, joint.sum(axis=0)) / max(self.n_objects_, 1))

    def noun_verb_table(self) -> FloatArray:
        """(6, 13) log-potentials between the noun and the verb applied to the object."""
        self._check()
        joint = self.noun_verb_counts_
        return self._potential(joint, np.outer(joint.sum(axis=1), joint.sum(axis=0)) / max(float(joint.sum()), 1.0))

    def relation_tables(self, axis: str) -> tuple[FloatArray, FloatArray]:
        """The two clique nodes of an axis variable R_ij: (N_i, R) of shape (6, 3) and (R, N_j) of shape (3, 6).

        States of R read "i STATE j" (see :func:`axis_states`); N_i is the first noun of states 0 and 1.
        """
        self._check()
        t = self.axis_triple_counts_[axis]
        first = t.sum(axis=2)  # [noun of i, state]
        second = t.sum(axis=0)  # [state, noun of j]
        if self.relation_reference == "objects":
            p = self._noun_share()
            f = self._potential(first, np.outer(p, first.sum(axis=0)))
            s = self._potential(second, np.outer(second.sum(axis=1), p))
        else:
            total = max(float(t.sum()), 1.0)
            f = self._potential(first, np.outer(first.sum(axis=1), first.sum(axis=0)) / total)
            s = self._potential(second, np.outer(second.sum(axis=1), second.sum(axis=0)) / total)
        if self.neither_potential is NeitherPotential.ZERO:
            f[:, 2] = 0.0
            s[2, :] = 0.0
        return f, s

    def _potential(self, joint: FloatArray, expected: FloatArray) -> FloatArray:
        """Smoothed log rate ratio; 0 (no clique) where the count is within ``significance_z`` Poisson
        standard deviations of chance."""
        alpha = self.smoothing
        table = np.log((joint + alpha) / (expected + alpha))
        if self.significance_z > 0:
            z = (joint - expected) / np.sqrt(np.maximum(expected, 1e-12))
            table = np.where(np.abs(z) >= self.significance_z, table, 0.0)
        return np.asarray(table)

    def _noun_share(self) -> FloatArray:
        """The share of each noun among the training objects (the population formations are drawn from)."""
        return np.asarray(self.noun_counts_ / max(float(self.noun_counts_.sum()), 1.0))

    def relation_triple_table(self, axis: str) -> FloatArray:
        """The single (N_i, R, N_j) clique of an axis variable, shape (6, 3, 6) (the stronger variant):
        the smoothed PMI between the noun pair and the relation state."""
        self._check()
        t = self.axis_triple_counts_[axis]
        state = t.sum(axis=(0, 2))
        if self.relation_reference == "objects":
            p = self._noun_share()
            expected = p[:, None, None] * state[None, :, None] * p[None, None, :]
        else:
            pair = t.sum(axis=1)  # [noun i, noun j]
            expected = pair[:, None, :] * state[None, :, None] / max(float(t.sum()), 1.0)
        table = self._potential(t, expected)
        if self.neither_potential is NeitherPotential.ZERO:
            table[:, 2, :] = 0.0
        return np.asarray(table)

    def relation_presence_table(self) -> FloatArray:
        """A (3, 3, 3) clique over the vertical, lateral and depth variables of one pair: 0 everywhere but
        at (neither, neither, neither), where it is the smoothed log ratio of the training pairs known to stand
        in no relation (none: every formation stands in its designed relation) to the number expected if the three axes
        were independent, ``N * prod_axis share(neither)`` (shares over the formations whose state on that
        axis is known). Two objects that are neither side by side, nor one behind the other, are stacked."""
        self._check()
        expected = float(self.n_observations_) * float(np.prod(list(self.axis_neither_share_.values())))
        table = np.zeros((3, 3, 3))
        table[2, 2, 2] = self._potential(np.array([float(self.no_relation_count_)]), np.array([expected]))[0]
        return table

    def relation_exclusion_table(self) -> FloatArray:
        """A (3, 3, 3) clique over the vertical, lateral and depth variables of one pair: at the entries where
        the pair is stacked (on / below) *and* side by side or one behind the other, the sum over the two
        horizontal axes of the smoothed log ratio of the training observations in that joint state to the
        number expected were the axes independent (over the observations that tell both states: stacked and
        same-axis formations); 0 wherever a state is "neither" (cliques join active concepts only). No
        formation stands on another *and* beside it, so the web learns that the two exclude each other."""
        self._check()
        table = np.zeros((3, 3, 3))
        for k, axis in enumerate(("lateral", "depth")):
            joint = self.vertical_joint_counts_[axis]
            total = max(float(joint.sum()), 1.0)
            expected = np.outer(joint.sum(axis=1), joint.sum(axis=0)) / total
            pot = self._potential(joint, expected)
            pot[2, :] = 0.0
            pot[:, 2] = 0.0
            table += pot[:, :, None] if k == 0 else pot[:, None, :]
        return table

    def clique_tables(self) -> CliqueTables:
        """Every table the per-scene hybrid MRF uses, computed once per fit."""
        self._check()
        if self._clique_tables is None:
            self._clique_tables = CliqueTables(
                noun_adjective=tuple(self.noun_adjective_table(k) for k in range(len(self.vocabulary.adjective_pairs))),
                noun_verb=self.noun_verb_table(),
                relation_pair={axis: self.relation_tables(axis) for axis in AXES},
                relation_triple={axis: self.relation_triple_table(axis) for axis in AXES},
                relation_presence=self.relation_presence_table(),
                relation_exclusion=self.relation_exclusion_table(),
            )
        return self._clique_tables

    # -- the web as a graph -----------------------------------------------------------------------------
    def edges(self) -> list[dict[str, Any]]:
        """Every co-occurrence edge: ``{"source", "target", "kind", "directed", "count", "pmi"}``.

        Only pairs that co-occurred (count > 0) are edges.
        """
        self._check()
        out: list[dict[str, Any]] = []
        alpha = self.smoothing
        na = self.noun_adjective_counts_
        na_pmi = _pmi(na, self.noun_counts_, na.sum(axis=0), self.n_objects_, alpha)
        for i, n in enumerate(self.nouns_):
            for j, a in enumerate(self.adjectives_):
                if na[i, j] > 0:
                    out.append(_edge(n, a, "noun-adjective", False, na[i, j], na_pmi[i, j]))
        aa = self.adjective_adjective_counts_
        a_count = np.diag(aa)
        aa_pmi = _pmi(aa, a_count, a_count, self.n_objects_, alpha)
        for i in range(len(self.adjectives_)):
            for j in range(i + 1, len(self.adjectives_)):
                if aa[i, j] > 0:
                    a, b = self.adjectives_[i], self.adjectives_[j]
                    out.append(_edge(a, b, "adjective-adjective", False, aa[i, j], aa_pmi[i, j]))
        nv, nv_pmi = self.noun_verb_counts_, self.noun_verb_table()
        for i, n in enumerate(self.nouns_):
            for j, v in enumerate(self.verbs_):
                if nv[i, j] > 0:
                    out.append(_edge(n, v, "noun-verb", False, nv[i, j], nv_pmi[i, j]))
        t = self.relation_triple_counts_
        total = float(t.sum())
        first, second = t.sum(axis=2), t.sum(axis=0)  # [noun, rel], [rel, noun]
        f_pmi = _pmi(first, first.sum(axis=1), first.sum(axis=0), total, alpha)
        s_pmi = _pmi(second, second.sum(axis=1), second.sum(axis=0), total, alpha)
        for r, rel in enumerate(self.relations_):
            for i, n in enumerate(self.nouns_):
                if first[i, r] > 0:
                    out.append(_edge(n, rel, "first-noun", True, first[i, r], f_pmi[i, r]))
                if second[r, i] > 0:
                    out.append(_edge(rel, n, "second-noun", True, second[r, i], s_pmi[r, i]))
        return out

    def to_networkx(self) -> Any:
        """The web as a ``networkx.DiGraph``: nodes carry ``kind`` and ``count``; an undirected co-occurrence
        is stored as two arcs with ``directed=False``; relation cliques are single arcs (first noun ->
        relation, relation -> second noun) with ``directed=True``. Edge attributes: ``kind``, ``count``,
        ``pmi`` and ``energy`` (= -pmi)."""
        import networkx as nx

        self._check()
        g = nx.DiGraph()
        for i, n in enumerate(self.nouns_):
            g.add_node(n, kind="noun", count=float(self.noun_counts_[i]))
        for j, a in enumerate(self.adjectives_):
            g.add_node(a, kind="adjective", count=float(self.adjective_adjective_counts_[j, j]))
        for j, v in enumerate(self.verbs_):
            g.add_node(v, kind="verb", count=float(self.noun_verb_counts_[:, j].sum()))
        for r, rel in enumerate(self.relations_):
            g.add_node(rel, kind="relation", count=float(self.relation_triple_counts_[:, r, :].sum()))
        for e in self.edges():
            attrs = {k: e[k] for k in ("kind", "directed", "count", "pmi")}
            attrs["energy"] = -e["pmi"]
            g.add_edge(e["source"], e["target"], **attrs)
            if not e["directed"]:
                g.add_edge(e["target"], e["source"], **attrs)
        return g


def _edge(a: str, b: str, kind: str, directed: bool, count: float, pmi: float) -> dict[str, Any]:
    return {"source": a, "target": b, "kind": kind, "directed": directed, "count": float(count), "pmi": float(pmi)}
