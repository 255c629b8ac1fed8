"""Scene interpretation: the trained concept web applied to a scene -> active concepts and relations.

:class:`TabletopWebModel` bundles the trained detectors (data term), the long-term concept web (clique
tables) and the hybrid-MRF options. ``interpret(scene)`` builds the scene's hybrid MRF, runs loopy BP and
reads, per object, the noun, the five active adjectives (and the verb) with their beliefs, and per
unordered pair and axis the decided relation with its belief.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary
from .concept_web import ConceptWeb
from .evidence import ConceptDetectors, SceneEvidence, SceneUnaries
from .lbp import BPResult
from .scene_model import HybridMRF, SceneGraph
from .training_labels import AXES, TrainingFormation, TrainingObject, axis_states
from .verb_effects import active_verbs

__all__ = ["ObjectReading", "RelationReading", "SceneInterpretation", "TabletopWebModel"]


@dataclass(frozen=True)
class ObjectReading:
    """The concepts active for one object, with beliefs."""

    id: int
    noun: str
    noun_beliefs: Mapping[str, float]
    adjectives: tuple[str, ...]  # the active adjective of each pair, vocabulary order
    adjective_beliefs: tuple[float, ...]  # belief of each active adjective
    #: the verbs active for the object (belief > 0.5), vocabulary order: what its applied behaviours did, and
    #: for the others what the web expects of an object of its noun and adjectives ("can be knocked down")
    verbs: tuple[str, ...] = ()
    #: belief that each verb is active for the object, all 13 verbs
    verb_beliefs: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))
    #: belief of every adjective (both of each antonym pair: they sum to 1)
    adjective_probabilities: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))
    applied: tuple[str, ...] = ()  # the behaviours applied to the object (their effects were evidence)

    @property
    def active(self) -> tuple[str, ...]:
        return (self.noun, *self.adjectives, *self.verbs)


@dataclass(frozen=True)
class RelationReading:
    """One axis of one unordered pair: the decided value read as "first VALUE second"."""

    first: int
    second: int
    axis: str
    value: str  # a relation of the axis or "neither"
    belief: float
    beliefs: Mapping[str, float]  # over the axis' three states, read "first STATE second"


@dataclass(frozen=True)
class SceneInterpretation:
    """The outcome of interpreting one scene; keeps the graph and the BP result for queries."""

    object_ids: tuple[int, ...]
    objects: tuple[ObjectReading, ...]
    relations: tuple[RelationReading, ...]
    converged: bool
    iterations: int
    message_updates: int
    use_web: bool
    scene_graph: SceneGraph
    result: BPResult
    #: clamped reruns already made for queries: sorted clamps -> noun marginals (n, 6)
    conditioned: dict[tuple[tuple[int, int], ...], np.ndarray] = field(default_factory=dict, compare=False, repr=False)

    def object(self, object_id: int) -> ObjectReading:
        return self.objects[self.scene_graph.position(object_id)]

    @property
    def nouns(self) -> dict[int, str]:
        return {o.id: o.noun for o in self.objects}

    @property
    def verb_beliefs(self) -> dict[int, dict[str, float]]:
        """``verb_beliefs[object_id][verb]``: the belief that the verb is active for the object (13 verbs)."""
        return {o.id: dict(o.verb_beliefs) for o in self.objects}

    @property
    def adjective_beliefs(self) -> dict[int, dict[str, float]]:
        """``adjective_beliefs[object_id][adjective]``: the belief of each of the ten adjectives."""
        return {o.id: dict(o.adjective_probabilities) for o in self.objects}

    @property
    def noun_beliefs(self) -> dict[int, dict[str, float]]:
        """``noun_beliefs[object_id][noun]``: the belief of each noun."""
        return {o.id: dict(o.noun_beliefs) for o in self.objects}

    @property
    def active_verbs(self) -> dict[int, tuple[str, ...]]:
        """``active_verbs[object_id]``: the verbs whose belief is above 0.5."""
        return {o.id: o.verbs for o in self.objects}

    def reading(self, a: int, b: int, axis: str) -> RelationReading:
        i, j = self.scene_graph.position(a), self.scene_graph.position(b)
        if i == j:
            raise InputError("a relation needs two different objects")
        lo, hi = min(i, j), max(i, j)
        n = len(self.object_ids)
        k = list(AXES).index(axis)
        # relations are stored pair-major: for each i < j the three axes in AXES order
        index = (lo * (2 * n - lo - 1) // 2 + (hi - lo - 1)) * len(AXES) + k
        return self.relations[index]

    def value(self, a: int, axis: str, b: int) -> str:
        """The decided value of ``axis`` read as "a VALUE b"."""
        r = self.reading(a, b, axis)
        if r.first == a or r.value == "neither":
            return r.value
        return load_tabletop_vocabulary().inverse_relation[r.value]

    def holds(self, a: int, relation: str, b: int) -> bool:
        """Whether the interpretation decides "a RELATION b"."""
        if a == b:
            return False
        for axis, pair in AXES.items():
            if relation in pair:
                return self.value(a, axis, b) == relation
        raise InputError(f"unknown spatial relation {relation!r}")

    def belief(self, a: int, relation: str, b: int) -> float:
        """The belief of "a RELATION b"."""
        var, state = self.scene_graph.relation_slot(
            self.scene_graph.position(a), self.scene_graph.position(b), relation
        )
        return float(self.result.marginal(var)[state])

    def active_relations(self) -> list[RelationReading]:
        return [r for r in self.relations if r.value != "neither"]


class TabletopWebModel:
    """The trained concept web for tabletop scenes: detectors + co-occurrence web + hybrid-MRF options.

    Parameters
    ----------
    detectors : :class:`ConceptDetectors` (default: its defaults).
    web : :class:`ConceptWeb` (default: its defaults).
    mrf : :class:`HybridMRF` (default: its defaults); ``interpret(..., use_web=False)`` runs the same
        model with the web factors dropped (the prototypes alone).
    """

    def __init__(
        self, detectors: ConceptDetectors | None = None, web: ConceptWeb | None = None, mrf: HybridMRF | None = None
    ) -> None:
        self.detectors = detectors if detectors is not None else ConceptDetectors()
        self.web = web if web is not None else ConceptWeb()
        self.mrf = mrf if mrf is not None else HybridMRF()
        self._baseline = HybridMRF(
            use_web=False,
            unobserved_verbs=self.mrf.unobserved_verbs,
            method=self.mrf.bp.method,
            damping=self.mrf.bp.damping,
            tol=self.mrf.bp.tol,
            max_iter=self.mrf.bp.max_iter,
        )

    def fit(self, objects: Sequence[Any], formations: Sequence[Any]) -> TabletopWebModel:
        """Train on the *training* objects (records with ``split``; others are ignored) and the formations."""
        train = [o for o in objects if getattr(o, "split", "train") == "train"]
        by_id = {o.id: o for o in train}
        forms = [f for f in formations if f.first in by_id and f.second in by_id]
        if len(forms) < len(formations):
            raise InputError(f"{len(formations) - len(forms)} formations use objects outside the training split")
        self.detectors.fit(train, forms)
        rule = self.detectors.verb_rule
        self.web.fit(
            [TrainingObject(o.noun, tuple(o.adjective_labels), active_verbs(o.effects, rule)) for o in train],
            [
                TrainingFormation(
                    by_id[f.first].noun,
                    f.relation,
                    by_id[f.second].noun,
                    {str(a): str(v) for a, v in f.axes.items()},
                )
                for f in forms
            ],
        )
        self.n_train_objects_ = len(train)
        self.n_formations_ = len(forms)
        return self

    @classmethod
    def from_dataset(cls, dataset: Any, **kwargs: Any) -> TabletopWebModel:
        """Fit on a :class:`semantic_map.tabletop_data.TabletopDataset`."""
        return cls(**kwargs).fit(dataset.objects, dataset.formations)

    def evidence(self, scene: Any) -> SceneEvidence:
        return scene if isinstance(scene, SceneEvidence) else SceneEvidence.from_scene(scene)

    def unaries(self, scene: Any) -> SceneUnaries:
        return self.detectors.unaries(self.evidence(scene))

    def mrf_for(self, use_web: bool) -> HybridMRF:
        return self.mrf if use_web else self._baseline

    def build(self, scene: Any, use_web: bool = True) -> SceneGraph:
        return self.mrf_for(use_web).build(self.unaries(scene), self.web if use_web else None)

    def interpret(self, scene: Any, use_web: bool = True) -> SceneInterpretation:
        """Interpret a scene (a ``tabletop_data.Scene`` or a :class:`SceneEvidence`)."""
        sg = self.build(scene, use_web)
        return read_interpretation(sg, self.mrf_for(use_web).run(sg))


def read_interpretation(sg: SceneGraph, res: BPResult) -> SceneInterpretation:
    """Decode a BP result on a scene graph: the state of largest belief per variable."""
    voc = load_tabletop_vocabulary()
    beliefs = np.exp(res.log_beliefs)
    verb_p = sg.read_verbs(res.log_beliefs)
    objects = []
    for i, oid in enumerate(sg.object_ids):
        nb = beliefs[sg.noun_var[i], : len(voc.nouns)]
        adj, adj_b = [], []
        adj_p: dict[str, float] = {}
        for k, pair in enumerate(voc.adjective_pairs):
            ab = beliefs[sg.adjective_var[i, k], :2]
            s = int(np.argmax(ab))
            adj.append(pair[s])
            adj_b.append(float(ab[s]))
            adj_p.update({pair[0]: float(ab[0]), pair[1]: float(ab[1])})
        verb_b: dict[str, float] = {}
        if verb_p.size:
            verb_b = {v: float(verb_p[i, k]) for k, v in enumerate(voc.verbs)}
        applied = () if sg.verb_applied is None else tuple(v for k, v in enumerate(voc.verbs) if sg.verb_applied[i, k])
        objects.append(
            ObjectReading(
                id=oid,
                noun=voc.nouns[int(np.argmax(nb))],
                noun_beliefs=MappingProxyType({n: float(p) for n, p in zip(voc.nouns, nb, strict=True)}),
                adjectives=tuple(adj),
                adjective_beliefs=tuple(adj_b),
                verbs=tuple(v for v in voc.verbs if verb_b.get(v, 0.0) > 0.5),
                verb_beliefs=MappingProxyType(verb_b),
                adjective_probabilities=MappingProxyType(adj_p),
                applied=applied,
            )
        )
    relations = []
    n = len(sg.object_ids)
    for i in range(n):
        for j in range(i + 1, n):
            for axis in AXES:
                rb = beliefs[sg.relation_var[axis][i, j], :3]
                s = int(np.argmax(rb))
                states = axis_states(axis)
                relations.append(
                    RelationReading(
                        first=sg.object_ids[i],
                        second=sg.object_ids[j],
                        axis=axis,
                        value=states[s],
                        belief=float(rb[s]),
                        beliefs=MappingProxyType({st: float(p) for st, p in zip(states, rb, strict=True)}),
                    )
                )
    return SceneInterpretation(
        object_ids=sg.object_ids,
        objects=tuple(objects),
        relations=tuple(relations),
        converged=res.converged,
        iterations=res.iterations,
        message_updates=res.message_updates,
        use_web=sg.use_web,
        scene_graph=sg,
        result=res,
    )
