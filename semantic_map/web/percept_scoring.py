"""Scoring an interpretation of percepts against the true objects (the robot regime's protocol).

The interpretation names percepts; the truth names objects. Each true object is represented by its host
percept (point-ownership majority, :meth:`semantic_map.tabletop_data.percepts.PerceivedScene.host`):

- noun: a true object is right when it has a host and the host's decided noun is the object's noun; an
  unmatched object (no percept holds it) is wrong. The rate is over true objects: the fragments of a split
  object are interpreted but carry no noun of their own to score.
- relation: per unordered pair of true objects and axis, the decided value between their hosts; when both
  objects share one host (a merged segment) the decision is "neither" (a percept bears no relation to
  itself); a pair with an unmatched object is wrong on all three axes.
- query: the answer's percepts are read as the true objects they represent; a percept that represents no
  object (a fragment) stands for a spurious object. The query is right when that set equals the true one.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..tabletop_data import NEITHER, Axis
from ..tabletop_data.percepts import PerceivedScene
from .interpret import SceneInterpretation, TabletopWebModel
from .queries import QueryEngine, WebQuery
from .training_labels import AXES

__all__ = ["answer_as_objects", "score_perceived_scene"]


def answer_as_objects(scene: PerceivedScene, percept_ids: Sequence[int]) -> frozenset[int]:
    """The true objects a set of percepts stands for; a percept hosting none adds ``-1 - percept id``."""
    out: set[int] = set()
    for pid in percept_ids:
        rep = scene.represented(pid)
        out |= rep if rep else {-1 - int(pid)}
    return frozenset(out)


def score_perceived_scene(
    interp: SceneInterpretation,
    scene: PerceivedScene,
    queries: Sequence[Any],
    model: TabletopWebModel,
    engine: QueryEngine,
    use_web: bool,
) -> tuple[int, int, int, int, list[str]]:
    """(nouns right, relation decisions right, relation decisions, queries right, wrong query ids)."""
    hosts = scene.hosts()
    noun_ok = 0
    for o in scene.truth.objects:
        h = hosts[o.id]
        noun_ok += int(h is not None and interp.object(h).noun == o.noun)
    rel_ok = 0
    for p in scene.truth.pairs:
        ha, hb = hosts[p.first], hosts[p.second]
        if ha is None or hb is None:
            continue
        for axis in AXES:
            decided = NEITHER if ha == hb else interp.value(ha, axis, hb)
            rel_ok += int(decided == p.axes[Axis(axis)])
    q_ok, wrong = 0, []
    for q in queries:
        ans = engine.answer(interp, WebQuery(q.first, q.relation, q.second, q.asked), model.mrf_for(use_web))
        if answer_as_objects(scene, ans.objects) == set(q.answer):
            q_ok += 1
        else:
            wrong.append(q.id)
    return noun_ok, rel_ok, 3 * len(scene.truth.pairs), q_ok, wrong
