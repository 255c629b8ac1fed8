"""The typical-room place rule: one type per room from the place layer's likelihoods, or none when the room
is typical of no type.

The paper's rule types a room when exactly one one-vs-rest place model accepts it. With many room types
that rule fails both ways: rooms whose concepts several types share (a dining table in a kitchen, a living
room and a dining room) are accepted by several types or by none, and the "rest" of a one-vs-rest model
never holds a room type it has not seen, so an unseen type's room is typed by elimination. The typical-room
rule instead reads the place layer's positive tables P(o_c | type) as class-conditional likelihoods:

- the room's type is the argmax over the known types of log P(type) + log P(x | type) (a multi-class naive
  Bayes over all concepts, nothing pruned; P(type) the training frequency), and
- the room gets **no type** when log P(x | best type) is below that type's ``min_log_likelihood`` — the
  ``quantile`` of the log-likelihoods of the type's own training rooms, less ``margin`` nats: the room is
  clearly less typical of its best type than (nearly) every training room of that type was. A concept no
  training room of a type held has a δ-smoothed rate of about δ/n there (log λδ/n ≈ −10 for 30 rooms), far
  beyond the margin, so a bedroom's sleeping-space makes it atypical of every type but bedroom, while a room
  that merely holds a rarer mix of known concepts stays typed.

Stray groups. A real room holds now and then a group of a concept typical of another room type (a kitchen's
sink seen apart from its counter is a washing-space, a wardrobe stands in a living room, a bedroom holds a
desk), more often than a few dozen training rooms of a type can show. With ``stray_share`` s > 0 the
rate of concept c in type t is at least s times its highest rate over the known types, rate(c, t) ≥
s · max_t' rate(c, t'): a concept some known type holds costs a room of another type about log s nats, not
the ≈ −10 of a never-seen entry. ``unknown_stray_share`` is that floor in the typicality test alone: a
room is unknown when it holds concepts no known type holds, or is far less typical than its training rooms
overall, not for one stray group of a known kind. A concept that no known type holds (a bedroom's
sleeping-space when no bedroom trained) has no rate anywhere to floor at and keeps its full cost. With
both shares 0 the rule is the plain one above.

Decision: CLASSIFIED with the best type, or NOT_CLASSIFIED; ``posterior`` holds the multi-class posteriors.

A group the concept layer accepts as several concepts counts as its best one only (``multiple_evidence =
"best"``), in training and at inference alike: a sofa with cushions that is also an acceptable sleeping-space
is a lounge, not a lounge and a bed.

Telling evidence. A group's concept is evidence of the room through the rooms the concept is at home in.
When every member of a group also belongs to concepts of other rooms (five knives grouped apart from their
table: counter-run or dining-space; a bowl of fruit with bottles; a pile of cushions: lounge or
sleeping-space), the concept layer's choice between them rests on small differences of rates, and the room
evidence with it. With ``telling`` (concept -> its telling types, :func:`telling_types`) a group counts
toward a concept only if it holds a telling type of it — a core type of the concept (a counter, a cabinet,
a sofa), or a type whose every concept is at home in the same rooms as this one (a notebook is work-space
or meeting-space, an office's either way) — in training and at inference alike (the evidence is counted by
``semantic_map.mapping.place_concept_counts``). Empty: every accepted group counts.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from ..records import Outcome
from ..vocabulary import PlacesVocabulary
from .likelihood import OccurrenceMode
from .tables import ConceptTables, Decision

__all__ = ["PLACE_RULES", "TypicalPlaceRule", "class_log_likelihood", "telling_types"]

PLACE_RULES = ("one_vs_rest", "typical")


def telling_types(vocab: PlacesVocabulary) -> dict[str, tuple[str, ...]]:
    """Per concept, the member types that tell its rooms: its core types, and the optional ones every
    concept of which (core or optional member) has the same rooms (``concept_places``) as this one."""
    owners: dict[str, set[str]] = {}
    for c in vocab.concepts:
        for t in (*vocab.core[c], *vocab.optional[c]):
            owners.setdefault(t, set()).add(c)
    rooms = {c: frozenset(vocab.concept_places.get(c) or (vocab.concept_place[c],)) for c in vocab.concepts}
    return {c: tuple(t for t in (*vocab.core[c], *vocab.optional[c])
                     if t in vocab.core[c] or all(rooms[o] == rooms[c] for o in owners[t]))
            for c in vocab.concepts}


def _floored(table: NDArray[np.float64], stray_share: float) -> NDArray[np.float64]:
    """``table`` (classes × features) with each entry raised to at least ``stray_share`` times the largest
    entry of its feature over the classes."""
    if stray_share <= 0.0:
        return table
    return np.maximum(table, stray_share * table.max(axis=0, keepdims=True))


def class_log_likelihood(model: ConceptTables, X: ArrayLike, stray_share: float = 0.0) -> NDArray[np.float64]:
    """log P(x | class) per class from the positive tables, every feature (shape (..., n_classes)); with
    ``stray_share`` > 0 a concept's rate in a class is at least that share of its highest rate in any class."""
    k = np.asarray(X, dtype=np.float64)
    p = np.clip(_floored(model.p_pos_, stray_share), 1e-12, 1 - 1e-12)
    mode = OccurrenceMode(model.occurrence_mode)
    if mode is OccurrenceMode.PRESENCE:
        present = (k > 0).astype(np.float64)
        return present @ np.log(p).T + (1 - present) @ np.log1p(-p).T
    if mode is OccurrenceMode.REPEAT:
        present = (k > 0).astype(np.float64)
        return k @ np.log(p).T + (1 - present) @ np.log1p(-p).T
    from scipy.special import gammaln  # here: a replay whose model has no typical rule never imports it

    rate = model.lam * _floored(model.x_pos_, stray_share)  # Poisson: k ~ Poisson(λx)
    return k @ np.log(rate).T - rate.sum(axis=1) - gammaln(k + 1).sum(axis=-1, keepdims=True)


@dataclass(frozen=True)
class TypicalPlaceRule:
    """See the module docstring. ``min_log_likelihood[type]``: below it (the log-likelihood with the rates
    floored at ``unknown_stray_share``), a room is typical of no type."""

    quantile: float
    margin: float
    min_log_likelihood: Mapping[str, float]
    multiple_evidence: str = "best"
    stray_share: float = 0.0
    unknown_stray_share: float = 0.0
    telling: Mapping[str, tuple[str, ...]] = field(default_factory=dict)  # see "Telling evidence" above

    @classmethod
    def fit(cls, model: ConceptTables, X: ArrayLike, y: Sequence[str | None], quantile: float = 0.0,
            margin: float = 3.0, stray_share: float = 0.0, unknown_stray_share: float = 0.0,
            telling: Mapping[str, Sequence[str]] | None = None) -> TypicalPlaceRule:
        """Thresholds from the training rooms (``X`` the place layer's exemplars — counted with ``telling``
        evidence if given — and ``y`` their types)."""
        if not (0.0 <= quantile < 1.0):
            raise InputError(f"the typical-room quantile must lie in [0, 1), got {quantile!r}")
        if not (margin >= 0.0 and math.isfinite(margin)):
            raise InputError(f"the typical-room margin must be a finite number of nats >= 0, got {margin!r}")
        for name, share in (("stray share", stray_share), ("unknown stray share", unknown_stray_share)):
            if not (0.0 <= share < 1.0):
                raise InputError(f"the typical-room {name} must lie in [0, 1), got {share!r}")
        ll = class_log_likelihood(model, X, unknown_stray_share)
        out = {}
        for k, t in enumerate(model.classes_):
            rows = [i for i, label in enumerate(y) if label == t]
            out[t] = float(np.quantile(ll[rows, k], quantile)) - margin if rows else -math.inf
        return cls(quantile, margin, out, stray_share=stray_share, unknown_stray_share=unknown_stray_share,
                   telling={c: tuple(ts) for c, ts in sorted((telling or {}).items())})

    def decide(self, model: ConceptTables, x: ArrayLike) -> Decision:
        xs = np.asarray(x, dtype=np.float64).reshape(1, -1)
        ll = class_log_likelihood(model, xs, self.stray_share)[0]
        log_prior = np.log(np.maximum(model.n_pos_, model.delta) / np.maximum(model.n_pos_, model.delta).sum())
        joint = ll + log_prior
        post = np.exp(joint - np.logaddexp.reduce(joint))
        best = int(np.argmax(joint))
        name = model.classes_[best]
        posterior = {c: float(v) for c, v in zip(model.classes_, post, strict=True)}
        typical = (ll[best] if self.unknown_stray_share == self.stray_share
                   else class_log_likelihood(model, xs, self.unknown_stray_share)[0, best])
        if typical < self.min_log_likelihood.get(name, -math.inf):
            return Decision(Outcome.NOT_CLASSIFIED, (), None, posterior)
        return Decision(Outcome.CLASSIFIED, (name,), name, posterior)

    def to_dict(self) -> dict[str, Any]:
        doc: dict[str, Any] = {"rule": "typical", "quantile": self.quantile, "margin": self.margin,
                               "multiple_evidence": self.multiple_evidence}
        if self.stray_share or self.unknown_stray_share:  # older files stay byte-identical
            doc["stray_share"] = self.stray_share
            doc["unknown_stray_share"] = self.unknown_stray_share
        if self.telling:
            doc["telling_types"] = {c: list(ts) for c, ts in self.telling.items()}
        doc["min_log_likelihood"] = {k: round(v, 6) for k, v in self.min_log_likelihood.items()}
        return doc

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> TypicalPlaceRule:
        if doc.get("rule") != "typical":
            raise ValueError(f"unknown place rule {doc.get('rule')!r}; expected 'typical'")
        return cls(float(doc["quantile"]), float(doc["margin"]),
                   {str(k): float(v) for k, v in doc["min_log_likelihood"].items()},
                   str(doc.get("multiple_evidence", "best")), float(doc.get("stray_share", 0.0)),
                   float(doc.get("unknown_stray_share", 0.0)),
                   {str(c): tuple(str(t) for t in ts) for c, ts in doc.get("telling_types", {}).items()})
