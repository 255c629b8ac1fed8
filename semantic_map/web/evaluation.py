"""The tabletop protocol (docs/protocols.md), with and without the web.

- noun rate: scene objects whose decided noun is the true one, over all scene objects;
- relation rate: over every unordered pair and each of the three axes, the decided value (i-rel-j,
  j-rel-i, neither) equals the truth — negatives count;
- query accuracy: a query is right when its answer set equals the true set exactly ("no such object"
  included).

The same model is run twice per scene: the full hybrid MRF, and the prototypes alone (the web factors
dropped); the paper's figures are 95.2 %, 91.8 % and 96 %.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from ..progress import Progress
from ..tabletop_data.percepts import PerceivedScene
from .interpret import SceneInterpretation, TabletopWebModel
from .percept_scoring import score_perceived_scene
from .queries import QueryEngine, WebQuery
from .training_labels import AXES

__all__ = ["PAPER", "Rates", "TabletopReport", "evaluate_tabletop"]

log = logging.getLogger("semantic_map.web.evaluation")

#: The concept-web paper's figures (Section IV).
PAPER = {"noun_rate": 0.952, "relation_rate": 0.918, "query_accuracy": 0.96}


@dataclass(frozen=True)
class Rates:
    """Counts and rates of one variant (with the web, or the prototypes alone)."""

    noun_correct: int
    nouns: int
    relation_correct: int
    relation_decisions: int
    query_correct: int
    queries: int
    wrong_queries: tuple[str, ...] = ()

    @property
    def noun_rate(self) -> float:
        return self.noun_correct / self.nouns if self.nouns else float("nan")

    @property
    def relation_rate(self) -> float:
        return self.relation_correct / self.relation_decisions if self.relation_decisions else float("nan")

    @property
    def query_accuracy(self) -> float:
        return self.query_correct / self.queries if self.queries else float("nan")

    def as_dict(self) -> dict[str, float]:
        return {"noun_rate": self.noun_rate, "relation_rate": self.relation_rate, "query_accuracy": self.query_accuracy}


@dataclass(frozen=True)
class TabletopReport:
    """Both variants' rates on a set of scenes and queries."""

    web: Rates
    prototypes_only: Rates
    scenes: int
    pairs: int
    queries: int
    not_converged: int = 0
    per_scene: tuple[dict[str, Any], ...] = field(default_factory=tuple)
    #: the cliques of the web inference used, by kind (:meth:`ConceptWeb.clique_counts`)
    cliques: dict[str, int] = field(default_factory=dict)

    def to_json_dict(self) -> dict[str, Any]:
        """``{"noun_rate", "relation_rate", "query_accuracy", "prototypes_only": {...}, "scenes",
        "relations", "queries", ..., "web": {"cliques": {"noun_adjective": n, "noun_verb": n,
        "adjective_verb": n, "noun_relation": n, "relation_relation": n}}}``; ``relations`` counts unordered
        pairs (as the paper's 37), ``relation_decisions`` the pair x axis decisions the relation rate is over."""
        return {
            **self.web.as_dict(),
            "prototypes_only": self.prototypes_only.as_dict(),
            "scenes": self.scenes,
            "relations": self.pairs,
            "relation_decisions": self.web.relation_decisions,
            "queries": self.queries,
            "objects": self.web.nouns,
            "paper": dict(PAPER),
            "counts": {"web": _counts(self.web), "prototypes_only": _counts(self.prototypes_only)},
            "not_converged": self.not_converged,
            "web": {"cliques": dict(self.cliques)},
            "wrong_queries": {
                "web": list(self.web.wrong_queries),
                "prototypes_only": list(self.prototypes_only.wrong_queries),
            },
        }

    def format_table(self) -> str:
        rows = [
            ("noun rate", "noun_rate", f"{self.web.nouns} objects"),
            ("relation rate", "relation_rate", f"{self.pairs} pairs x 3 axes"),
            ("query accuracy", "query_accuracy", f"{self.queries} queries"),
        ]
        out = [f"tabletop protocol: {self.scenes} scenes", f"{'':16}{'web':>9}{'prototypes':>12}{'paper':>9}"]
        for name, key, what in rows:
            w, p = self.web.as_dict()[key], self.prototypes_only.as_dict()[key]
            out.append(f"{name:16}{100 * w:8.1f}%{100 * p:11.1f}%{100 * PAPER[key]:8.1f}%   ({what})")
        if self.cliques:
            out.append("web cliques: " + ", ".join(f"{k.replace('_', '-')} {v}" for k, v in self.cliques.items()))
        if self.not_converged:
            out.append(f"loopy BP did not converge on {self.not_converged} scene runs (iteration cap)")
        return "\n".join(out)


def _counts(r: Rates) -> dict[str, int]:
    d = asdict(r)
    d.pop("wrong_queries")
    return d


def _score_scene(
    interp: SceneInterpretation,
    scene: Any,
    queries: Sequence[Any],
    model: TabletopWebModel,
    engine: QueryEngine,
    use_web: bool,
) -> tuple[int, int, int, int, list[str]]:
    noun_ok = sum(int(interp.object(o.id).noun == o.noun) for o in scene.objects)
    rel_ok = 0
    for p in scene.pairs:
        for axis in AXES:
            rel_ok += int(interp.value(p.first, axis, p.second) == p.axes[axis])
    q_ok, wrong = 0, []
    mrf = model.mrf_for(use_web)
    for q in queries:
        ans = engine.answer(interp, WebQuery(q.first, q.relation, q.second, q.asked), mrf)
        if set(ans.objects) == set(q.answer):
            q_ok += 1
        else:
            wrong.append(q.id)
    return noun_ok, rel_ok, 3 * len(scene.pairs), q_ok, wrong


@dataclass
class _Tally:
    nouns_ok: int = 0
    nouns: int = 0
    relations_ok: int = 0
    relations: int = 0
    queries_ok: int = 0
    queries: int = 0
    wrong: list[str] = field(default_factory=list)

    def rates(self) -> Rates:
        return Rates(
            self.nouns_ok,
            self.nouns,
            self.relations_ok,
            self.relations,
            self.queries_ok,
            self.queries,
            tuple(self.wrong),
        )


def evaluate_tabletop(
    model: TabletopWebModel,
    scenes: Sequence[Any],
    queries: Sequence[Any],
    engine: QueryEngine | None = None,
    show_progress: bool = True,
) -> TabletopReport:
    """Score a fitted model on scenes (``tabletop_data.Scene``, or robot-regime ``PerceivedScene`` scored by
    :mod:`.percept_scoring`) and their queries (``tabletop_data.Query``)."""
    engine = engine if engine is not None else QueryEngine()
    by_scene: dict[str, list[Any]] = {}
    for q in queries:
        by_scene.setdefault(q.scene, []).append(q)
    tally = {True: _Tally(), False: _Tally()}
    not_converged = 0
    per_scene = []
    with Progress(len(scenes), "tabletop", unit="scene", enabled=show_progress) as bar:
        for scene in scenes:
            perceived = isinstance(scene, PerceivedScene)  # the robot regime: percepts scored against objects
            truth = scene.truth if perceived else scene
            row: dict[str, Any] = {"scene": scene.id, "objects": len(truth.objects), "pairs": len(truth.pairs)}
            if perceived:
                row["percepts"] = len(scene.percepts.objects)
            qs = by_scene.get(scene.id, [])
            for use_web in (True, False):
                interp = model.interpret(scene.percepts if perceived else scene, use_web=use_web)
                not_converged += int(not interp.converged)
                score = score_perceived_scene if perceived else _score_scene
                n_ok, r_ok, r_n, q_ok, wrong = score(interp, scene, qs, model, engine, use_web)
                t = tally[use_web]
                t.nouns_ok += n_ok
                t.nouns += len(truth.objects)
                t.relations_ok += r_ok
                t.relations += r_n
                t.queries_ok += q_ok
                t.queries += len(qs)
                t.wrong.extend(wrong)
                key = "web" if use_web else "prototypes_only"
                row[key] = {"nouns": n_ok, "relations": r_ok, "queries": q_ok, "of_queries": len(qs)}
            per_scene.append(row)
            bar.update(1)
    return TabletopReport(
        web=tally[True].rates(),
        prototypes_only=tally[False].rates(),
        scenes=len(scenes),
        pairs=sum(len(s.truth.pairs if isinstance(s, PerceivedScene) else s.pairs) for s in scenes),
        queries=tally[True].queries,
        not_converged=not_converged,
        per_scene=tuple(per_scene),
        cliques=model.web.clique_counts(relation_exclusion=model.mrf.relation_exclusion),
    )
