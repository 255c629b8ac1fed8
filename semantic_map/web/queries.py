"""Spatial queries on an interpreted scene: clamp the mentioned concepts, reset, rerun, read the cliques.

A query is the pattern "first RELATION second" (a noun or ``None`` = any other object on each side) and
the side whose objects are asked for (Table V of the concept-web paper). For every ordered pair (a, b) the
belief that the directed clique "a RELATION b" is active with a's noun = first and b's noun = second is
computed by language clamping (reconstruction of the paper's procedure):

1. ``P(R = a REL b)`` from the scene's converged interpretation;
2. the relation is clamped (the commanded concept stays active), every message is reset
   (``reset_messages``) and BP reruns to convergence: ``P(N_a = first | R)``;
3. the first noun is clamped too — the noun in *first* position — and BP reruns: ``P(N_b = second | R, N_a)``.

The clique belief is the product (the chain rule; exact on trees). Unnamed nouns are not clamped and
contribute 1. A pair matches when the commanded concepts remain active through the steps (``decision=
"map"``, default: the relation is its variable's decided state, each named noun its object's most probable
noun under the clamps) or when its clique belief reaches ``threshold`` (``"probability"``). The answer is
the asked side of every match; an empty answer is "no such object". Pairs whose running product falls
below ``prune`` are not rerun; reruns with the same clamps are made once per interpretation (its
``conditioned`` cache).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary
from .interpret import SceneInterpretation
from .scene_model import HybridMRF

__all__ = ["RELATION_TEXT", "Match", "QueryAnswer", "QueryEngine", "WebQuery"]

#: How an answer names a relation.
RELATION_TEXT = {
    "on": "on",
    "below": "below",
    "left": "on the left of",
    "right": "on the right of",
    "in_front_of": "in front of",
    "behind": "behind",
}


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
    reset_messages : rerun from fresh messages (the paper's reset; default True) instead of warm-starting
        from the scene's fixed point.
    """

    def __init__(
        self, decision: str = "map", threshold: float = 0.5, prune: float = 1e-3, reset_messages: bool = True
    ) -> None:
        if decision not in ("map", "probability"):
            raise InputError(f"decision must be 'map' or 'probability', got {decision!r}")
        if not 0.0 < threshold <= 1.0:
            raise InputError(f"threshold must lie in (0, 1], got {threshold!r}")
        self.decision = decision
        self.threshold = float(threshold)
        self.prune = float(prune)
        self.reset_messages = bool(reset_messages)

    def answer(self, interpretation: SceneInterpretation, query: WebQuery, mrf: HybridMRF) -> QueryAnswer:
        """Answer ``query``; ``mrf`` must be the model that produced ``interpretation``."""
        sg = interpretation.scene_graph
        base = interpretation.result
        voc = load_tabletop_vocabulary()
        init = None if self.reset_messages else base.messages
        map_mode = self.decision == "map"
        n = sg.n_objects
        scores: dict[tuple[int, int], tuple[float, bool]] = {}
        reruns = 0
        for i in range(n):
            for j in range(n):
                if i == j:
                    continue
                var, state = sg.relation_slot(i, j, query.relation)
                marg = base.marginal(var)
                p = float(marg[state])
                active = int(np.argmax(marg)) == state
                clamps = {var: state}
                for pos, noun in ((i, query.first), (j, query.second)):
                    if noun is None or p < self.prune or (map_mode and not active):
                        continue
                    key = tuple(sorted(clamps.items()))
                    nouns = interpretation.conditioned.get(key)
                    if nouns is None:
                        res = mrf.run(sg, clamps=clamps, init=init)
                        reruns += 1
                        nouns = np.exp(res.log_beliefs[sg.noun_var, : len(voc.nouns)])
                        interpretation.conditioned[key] = nouns
                    k = voc.nouns.index(noun)
                    p *= float(nouns[pos, k])
                    active = active and int(np.argmax(nouns[pos])) == k
                    clamps[int(sg.noun_var[pos])] = k
                if p >= self.prune:
                    scores[(i, j)] = (p, active)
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
