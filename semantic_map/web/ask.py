"""Answers to a :class:`~semantic_map.web.grammar.Question` on an interpreted scene.

A question is "subject [RELATION reference]" with a noun (or any object), adjectives and verbs on each side.
Its relation part is the :class:`~semantic_map.web.queries.QueryEngine`'s pattern — the chained clique belief
``P(R) P(N_a | R) P(N_b | R, N_a)`` of every ordered pair from the scene's one BP run, no rerun — once per
directed relation the question's relation holds through ("next to": left, right, in front of, behind; a pair
matches when one of them does, with the largest belief). Adjectives and verbs are filters: each multiplies a
candidate's belief by the object's belief in it (:func:`object_concept_beliefs`) and must itself be decided
(belief >= 0.5). Without a relation a candidate is one object: belief ``P(N = noun)`` times its filters,
matched when the noun is its decided one and every filter holds.

The answer is the asked side's objects (``decision="map"``: the matches; ``"probability"``: belief >= the
engine's threshold). A yes/no question is "yes" when the answer holds at least one object ("Is the ball on the
box?", "Is there a cup on the plate?") or exactly ``count`` ("Are there two balls?"); its belief is the
probability of that, the candidate objects taken as independent with their best beliefs. An "every" question
("Are all the balls soft?") is "yes" when every object whose decided noun is the subject's (every object when
it names none) is in the answer, and there is at least one; its belief is the product of their beliefs. A
"how many" question answers the number of objects in the answer, with the probability of exactly that many.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import InputError
from ..tabletop_data.queries import RELATION_PHRASE
from ..vocabulary import load_tabletop_vocabulary
from .concept_web import ConceptWeb
from .interpret import SceneInterpretation
from .queries import QueryEngine, WebQuery
from .question import AnswerKind, Asked, Description, Question

__all__ = ["Answer", "RelationMatch", "answer_question", "object_concept_beliefs"]


@dataclass(frozen=True)
class RelationMatch:
    """An accepted pair "first RELATION second" (object ids, a web relation) with its belief."""

    first: int
    relation: str
    second: int
    belief: float


@dataclass(frozen=True)
class Answer:
    """The answer to a question: a yes/no ``value`` with its ``belief``, the objects (ids, ascending), or how many
    objects (``value`` an int, ``belief`` the probability of exactly that many).

    ``objects`` are the asked side's matches in both kinds; ``beliefs`` each candidate's best belief.
    """

    question: Question
    value: bool | tuple[int, ...] | int
    belief: float | None
    objects: tuple[int, ...]
    beliefs: Mapping[int, float]
    matches: tuple[RelationMatch, ...]

    @property
    def kind(self) -> AnswerKind:
        return self.question.kind

    def to_json_dict(self) -> dict[str, Any]:
        """``{"kind": "yes_no", "value": bool, "belief": p, ...}``, ``{"kind": "objects", "value": [ids], ...}`` or
        ``{"kind": "count", "value": n, "belief": p, ...}``."""
        doc: dict[str, Any] = {"kind": self.kind.value}
        if self.kind is AnswerKind.YES_NO:
            doc |= {"value": bool(self.value), "belief": self.belief, "objects": list(self.objects)}
        elif self.kind is AnswerKind.COUNT:
            doc |= {"value": len(self.objects), "belief": self.belief, "objects": list(self.objects)}
        else:
            doc["value"] = list(self.objects)
        doc["beliefs"] = {str(k): v for k, v in sorted(self.beliefs.items())}
        doc["matches"] = [
            {"first": m.first, "relation": m.relation, "second": m.second, "belief": m.belief} for m in self.matches
        ]
        return doc

    def describe(self, nouns: Mapping[int, str]) -> str:
        """One line, e.g. ``yes (belief 0.93): ball 3 on box 1`` or ``cup 4 (0.90), cup 7 (0.81)``."""
        parts = []
        for oid in self.objects:
            if self.question.asked is Asked.SUBJECT:
                why = [f"{RELATION_PHRASE[m.relation]} {nouns.get(m.second, 'object')} {m.second}"
                       for m in self.matches if m.first == oid]  # fmt: skip
            else:
                why = [f"{nouns.get(m.first, 'object')} {m.first} {RELATION_PHRASE[m.relation]} it"
                       for m in self.matches if m.second == oid]  # fmt: skip
            parts.append(f"{nouns.get(oid, 'object')} {oid} ({self.beliefs[oid]:.2f})" + (": " + ", ".join(why)
                                                                                          if why else ""))  # fmt: skip
        found = "; ".join(parts)
        if self.kind is AnswerKind.COUNT:
            return f"{len(self.objects)} (belief {self.belief:.2f})" + (f": {found}" if found else "")
        if self.kind is AnswerKind.YES_NO:
            head = f"{'yes' if self.value else 'no'} (belief {self.belief:.2f})"
            if self.question.count is not None:
                head += f": {len(self.objects)} found"
            return head + (f": {found}" if found and self.question.count is None else "")
        return found or "No such object"


def object_concept_beliefs(
    interpretation: SceneInterpretation, web: ConceptWeb | None
) -> tuple[Mapping[str, float], ...]:
    """Per scene object (graph order), the belief of every adjective and verb: the one place filters read them.

    Adjectives: the interpretation's belief of each of the ten (an antonym pair sums to 1). Verbs ("can be
    knocked down"): the web's per-object verb beliefs, from the applied behaviour's effect where one was
    applied and read out from the noun and adjective beliefs elsewhere. A scene graph without verb variables
    falls back on the web's noun -> verb knowledge, ``sum_n P(N = n) P(verb | n)``
    with ``P(verb | n)`` the share of the training objects of noun n the verb is active for.
    """
    voc = load_tabletop_vocabulary()
    if web is not None and hasattr(web, "noun_verb_counts_"):
        counts = np.asarray(web.noun_counts_, dtype=np.float64)
        verb_given_noun = np.asarray(web.noun_verb_counts_) / np.maximum(counts, 1.0)[:, None]
    else:
        verb_given_noun = None
    out = []
    for reading in interpretation.objects:
        beliefs = {a: float(p) for a, p in reading.adjective_probabilities.items()}
        if reading.verb_beliefs:
            beliefs |= {v: float(p) for v, p in reading.verb_beliefs.items()}
        elif verb_given_noun is not None:
            p_noun = np.array([reading.noun_beliefs[n] for n in voc.nouns])
            beliefs |= {v: float(p) for v, p in zip(voc.verbs, p_noun @ verb_given_noun, strict=True)}
        out.append(MappingProxyType(beliefs))
    return tuple(out)


def _filters(desc: Description, concepts: Mapping[str, float]) -> tuple[float, bool]:
    p, ok = 1.0, True
    for c in (*desc.adjectives, *desc.verbs):
        if c not in concepts:
            raise InputError(f"no belief for {c!r}: a verb filter needs the model's concept web (pass model=)")
        p *= concepts[c]
        ok = ok and concepts[c] >= 0.5
    return p, ok


def _count_belief(beliefs: Sequence[float], count: int | None) -> float:
    """P(exactly ``count`` of independent events) — or of at least one when ``count`` is None."""
    if count is None:
        return float(1.0 - np.prod([1.0 - b for b in beliefs]))
    dist = np.zeros(len(beliefs) + 1)
    dist[0] = 1.0
    for b in beliefs:
        dist[1:] = dist[1:] * (1.0 - b) + dist[:-1] * b
        dist[0] *= 1.0 - b
    return float(dist[count]) if count < len(dist) else 0.0


def answer_question(
    interpretation: SceneInterpretation,
    question: Question,
    model: Any = None,
    engine: QueryEngine | None = None,
) -> Answer:
    """Answer ``question`` on ``interpretation``; ``model`` (the :class:`TabletopWebModel` that made it) gives
    the verb knowledge and, for ``QueryEngine(conditioning="rerun")``, the MRF to rerun."""
    engine = engine if engine is not None else QueryEngine()
    web = getattr(model, "web", None)
    mrf = model.mrf_for(interpretation.use_web) if model is not None else None
    concepts = object_concept_beliefs(interpretation, web)
    sg = interpretation.scene_graph
    ids = sg.object_ids
    map_mode = engine.decision == "map"
    best: dict[int, float] = {}
    matches: list[RelationMatch] = []
    subject, ref = question.subject, question.reference
    if question.relation is None or ref is None:
        chosen: list[int] = []
        for i, reading in enumerate(interpretation.objects):
            p, ok = _filters(subject, concepts[i])
            if subject.noun is not None:
                p *= reading.noun_beliefs[subject.noun]
                ok = ok and reading.noun == subject.noun
            best[ids[i]] = p
            if ok if map_mode else p >= engine.threshold:
                chosen.append(ids[i])
        found = tuple(sorted(chosen))
    else:
        first_side = question.asked is Asked.SUBJECT
        for rel in question.relation.directed:
            scores, _ = engine.score_pairs(
                interpretation, WebQuery(subject.noun, rel, ref.noun, question.asked.value), mrf
            )
            for (i, j), (p, active) in scores.items():
                ps, oks = _filters(subject, concepts[i])
                pr, okr = _filters(ref, concepts[j])
                p, active = p * ps * pr, active and oks and okr
                asked = ids[i] if first_side else ids[j]
                best[asked] = max(best.get(asked, 0.0), p)
                if active if map_mode else p >= engine.threshold:
                    matches.append(RelationMatch(ids[i], rel, ids[j], p))
        found = tuple(sorted({m.first if first_side else m.second for m in matches}))
        matches.sort(key=lambda m: (-m.belief, m.first, m.second, m.relation))
    beliefs = MappingProxyType(dict(sorted(best.items())))
    value: bool | tuple[int, ...] | int
    belief: float | None
    if question.kind is AnswerKind.YES_NO and question.every:
        universe = [ids[i] for i, o in enumerate(interpretation.objects) if subject.noun in (None, o.noun)]
        value = bool(universe) and set(universe) <= set(found)
        belief = float(np.prod([best.get(o, 0.0) for o in universe])) if universe else 0.0
    elif question.kind is AnswerKind.YES_NO:
        value = len(found) >= 1 if question.count is None else len(found) == question.count
        belief = _count_belief(list(best.values()), question.count)
    elif question.kind is AnswerKind.COUNT:
        value, belief = len(found), _count_belief(list(best.values()), len(found))
    else:
        value, belief = found, None
    return Answer(question, value, belief, found, beliefs, tuple(matches))
