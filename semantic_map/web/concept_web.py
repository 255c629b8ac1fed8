"""The long-term concept web: concept nodes and co-occurrence cliques learned from training data.

Nodes are the vocabulary's concepts (nouns, adjectives, verbs, spatial relations). A clique joins two
concepts whose co-occurrence in the training instances (an object for noun/adjective/verb — a verb is active
for an object where its behaviour had its effect, :mod:`semantic_map.web.verb_effects` — a formation for a
relation and its nouns) departs from chance beyond the significance test; relation cliques are
directed — (first noun -> relation) and (relation -> second noun), the two clique nodes of a directed
relation in the hybrid MRF.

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


@dataclass(frozen=True)
class CliqueTables:
    """The clique log-potential tables of a fitted web (see the :class:`ConceptWeb` methods)."""

    noun_adjective: tuple[FloatArray, ...]  # per adjective pair, (6, 2)
    noun_verb: tuple[FloatArray, ...]  # per verb, (6, 2) over (noun, verb active / not)
    adjective_verb: tuple[tuple[FloatArray, ...], ...]  # per verb, per adjective pair, (2, 2)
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
        av = np.zeros((len(adj), len(verbs)))
        n_count = np.zeros(len(nouns))
        for k, o in enumerate(objects):
            n = self._lookup(nouns, o.noun, "noun", k)
            a_idx = [self._lookup(adj, a, "adjective", k) for a in o.adjectives]
            n_count[n] += 1
            na[n, a_idx] += 1
            aa[np.ix_(a_idx, a_idx)] += 1
            for v in o.verbs:
                nv[n, self._lookup(verbs, v, "verb", k)] += 1
                av[a_idx, verbs[v]] += 1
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
        self.noun_verb_counts_: FloatArray = nv  # [noun, verb]: objects of the noun the verb is active for
        self.adjective_verb_counts_: FloatArray = av  # [adjective, verb]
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

    def noun_verb_table(self, verb: int) -> FloatArray:
        """(6, 2) log-potentials between the noun and verb ``verb`` (state 0: active, 1: not active).

        Every training object had every behaviour applied; a verb is active for it where the behaviour had its
        effect (:mod:`semantic_map.web.verb_effects`). The significance test keeps or drops a noun's row as a
        whole (see :meth:`_potential`), so that a verb no behaviour was applied to, under its prior, leaves the
        noun's belief where it was."""
        self._check()
        active = self.noun_verb_counts_[:, verb]
        joint = np.stack([active, self.noun_counts_ - active], axis=1)
        expected = np.outer(self.noun_counts_, joint.sum(axis=0)) / max(self.n_objects_, 1)
        return self._potential(joint, expected, rows=True)

    def adjective_verb_table(self, pair: int, verb: int) -> FloatArray:
        """(2, 2) log-potentials between adjective pair ``pair`` (state 0: its first adjective) and verb
        ``verb`` (state 0: active); rows kept or dropped as a whole, as for :meth:`noun_verb_table`."""
        self._check()
        a_count = np.diag(self.adjective_adjective_counts_)[[2 * pair, 2 * pair + 1]]
        active = self.adjective_verb_counts_[[2 * pair, 2 * pair + 1], verb]
        joint = np.stack([active, a_count - active], axis=1)
        return self._potential(joint, np.outer(a_count, joint.sum(axis=0)) / max(self.n_objects_, 1), rows=True)

    def verb_prior(self) -> FloatArray:
        """The share of the training objects each verb is active for, (13,)."""
        self._check()
        return np.asarray(self.noun_verb_counts_.sum(axis=0) / max(self.n_objects_, 1))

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

    def _potential(self, joint: FloatArray, expected: FloatArray, rows: bool = False) -> FloatArray:
        """Smoothed log rate ratio; 0 (no clique) where the count is within ``significance_z`` Poisson
        standard deviations of chance. ``rows``: a row (one value of the first variable) is kept whole where
        any of its entries passes the test, else dropped whole — the two states of a binary variable are one
        clique."""
        alpha = self.smoothing
        table = np.log((joint + alpha) / (expected + alpha))
        if self.significance_z > 0:
            z = (joint - expected) / np.sqrt(np.maximum(expected, 1e-12))
            keep = np.abs(z) >= self.significance_z
            if rows:
                keep = np.broadcast_to(keep.any(axis=1, keepdims=True), keep.shape)
            table = np.where(keep, table, 0.0)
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
        for k, pot in enumerate(self._exclusion_potentials().values()):
            table += pot[:, :, None] if k == 0 else pot[:, None, :]
        return table

    def _exclusion_potentials(self) -> dict[str, FloatArray]:
        """Per horizontal axis the (3, 3) log-potentials over (vertical state, that axis' state) of
        :meth:`relation_exclusion_table`."""
        out = {}
        for axis in ("lateral", "depth"):
            joint = self.vertical_joint_counts_[axis]
            total = max(float(joint.sum()), 1.0)
            expected = np.outer(joint.sum(axis=1), joint.sum(axis=0)) / total
            pot = self._potential(joint, expected)
            pot[2, :] = 0.0
            pot[:, 2] = 0.0
            out[axis] = pot
        return out

    def clique_tables(self) -> CliqueTables:
        """Every table the per-scene hybrid MRF uses, computed once per fit."""
        self._check()
        if self._clique_tables is None:
            self._clique_tables = CliqueTables(
                noun_adjective=tuple(self.noun_adjective_table(k) for k in range(len(self.vocabulary.adjective_pairs))),
                noun_verb=tuple(self.noun_verb_table(v) for v in range(len(self.verbs_))),
                adjective_verb=tuple(
                    tuple(self.adjective_verb_table(k, v) for k in range(len(self.vocabulary.adjective_pairs)))
                    for v in range(len(self.verbs_))
                ),
                relation_pair={axis: self.relation_tables(axis) for axis in AXES},
                relation_triple={axis: self.relation_triple_table(axis) for axis in AXES},
                relation_presence=self.relation_presence_table(),
                relation_exclusion=self.relation_exclusion_table(),
            )
        return self._clique_tables

    # -- the web as a graph (semantic_map.web.clique_graph) -------------------------------------------
    def edges(self, relation_exclusion: bool = True) -> list[dict[str, Any]]:
        """The cliques of the web inference uses, after the significance test (see
        :func:`semantic_map.web.clique_graph.edges`)."""
        from .clique_graph import edges

        return edges(self, relation_exclusion)

    def clique_counts(self, relation_exclusion: bool = True) -> dict[str, int]:
        """How many cliques of each kind the web inference uses holds: ``{"noun_adjective", "noun_verb",
        "adjective_verb", "noun_relation", "relation_relation"}`` (see
        :func:`semantic_map.web.clique_graph.clique_counts`)."""
        from .clique_graph import clique_counts

        return clique_counts(self, relation_exclusion)

    def to_networkx(self, relation_exclusion: bool = True) -> Any:
        """The web inference uses as a ``networkx.DiGraph`` (see :func:`semantic_map.web.clique_graph.to_networkx`)."""
        from .clique_graph import to_networkx

        return to_networkx(self, relation_exclusion)
