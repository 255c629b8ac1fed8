"""Incremental clustering of objects into functional groups: nearest neighbour + MAP (seed 001, III.B).

For an incoming object of label L (a one-hot count vector x_L):

  best = concept_model.best_class(x_L)   (None: the object raises no concept; it is free-standing)

  candidates = the groups of the same place whose centroid (mean of the members' positions) lies within
  ``join_radius_m`` (distance sqrt(dx² + dy² + (vertical_weight·dz)²)), found through a spatial hash keyed
  on the centroid, never a scan; groups whose concept is None are never candidates.

  (1) join the nearest candidate whose concept equals ``best``; else
  (2) join the nearest candidate whose concept c_G is "acceptably likely" for the object:
      P(c_G = 1 | {object}) >= likely_threshold; else
  (3) start a new group.
  A free-standing object (best is None) always starts its own group, which is never joined.

After a join the group's concept is re-estimated as best_class(counts of its members' labels). Ties in
distance go to the smaller group id. Membership is final: an object that later moves (fusion refines its
position) drags its group's centroid along but is never reassigned.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, UnknownLabelError
from ..records import Group, Vec3
from ..vocabulary import nearest
from .params import MapParams
from .protocols import ConceptModelLike, DecisionLike
from .spatial_index import SpatialHash

__all__ = ["Cluster", "GroupState", "IncrementalClusterer"]

_MEMO_LIMIT = 200_000


@dataclass(frozen=True, slots=True)
class Cluster:
    """A snapshot of one group of the clusterer. ``concept`` is the clustering concept
    best_class(member counts), or None (a free-standing object's group, or one no concept explains)."""

    id: int
    place: int
    objects: tuple[int, ...]
    centroid: Vec3
    concept: str | None


@dataclass(slots=True)
class GroupState:
    """Mutable state of one group. The centroid is (sum_x, sum_y, sum_z) / len(members); the sums are
    updated incrementally and serialised as they are, so a restored map continues bit for bit."""

    id: int
    place: int
    members: list[int]
    sum_x: float
    sum_y: float
    sum_z: float
    concept: str | None
    labels: Counter[str] = field(default_factory=Counter)

    @property
    def centroid(self) -> Vec3:
        n = len(self.members)
        return (self.sum_x / n, self.sum_y / n, self.sum_z / n)

    def composition(self) -> tuple[tuple[str, int], ...]:
        return tuple(sorted(self.labels.items()))


class IncrementalClusterer:
    """The three-step NN + MAP clustering rule over a stream of objects (usable without fusion).

    ``add(object_id, label, position_xyz, place=0) -> group_id``; ``move(object_id, position_xyz)`` when
    fusion refines an object; ``assignments()``, ``groups()``, ``group_records()``.
    """

    def __init__(self, concept_model: ConceptModelLike, params: MapParams | None = None) -> None:
        self.model = concept_model
        self.params = params if params is not None else MapParams()
        self._radius = self.params.join_radius_m
        self._vw = self.params.vertical_weight
        self._likely = self.params.likely_threshold
        self._features = dict(concept_model.feature_index_)
        self._n_features = len(concept_model.feature_names_)
        self._groups: dict[int, GroupState] = {}
        self._index: dict[int, SpatialHash] = {}  # place -> hash of the joinable groups' weighted centroids
        self._place_groups: dict[int, list[int]] = {}
        self._object_group: dict[int, int] = {}
        self._object_pos: dict[int, Vec3] = {}
        self._object_label: dict[int, str] = {}
        self.next_group_id = 0
        self._profile: dict[str, tuple[str | None, dict[str, float]]] = {}
        self._best_memo: dict[tuple[tuple[str, int], ...], str | None] = {}
        self._decision_memo: dict[tuple[tuple[str, int], ...], DecisionLike] = {}

    # ----------------------------------------------------------------- concept look-ups (memoised)
    def counts(self, composition: Iterable[tuple[str, int]]) -> np.ndarray:
        """Count vector over the model's features from (label, count) pairs."""
        x = np.zeros(self._n_features)
        for label, k in composition:
            x[self._features[label]] = k
        return x

    def check_label(self, label: str) -> str:
        if label not in self._features:
            raise UnknownLabelError(label, "object type", nearest(label, tuple(self._features)))
        return label

    def profile(self, label: str) -> tuple[str | None, dict[str, float]]:
        """(best_class of a one-hot ``label``, P(c=1 | {label}) per concept), cached per label."""
        hit = self._profile.get(label)
        if hit is None:
            self.check_label(label)
            x = self.counts([(label, 1)])
            best = self.model.best_class(x)
            post = np.asarray(self.model.posterior(x), dtype=float).reshape(-1)
            hit = (best, {c: float(p) for c, p in zip(self.model.classes_, post, strict=True)})
            self._profile[label] = hit
        return hit

    def best_for(self, composition: tuple[tuple[str, int], ...]) -> str | None:
        """best_class of a group composition (memoised)."""
        memo = self._best_memo
        if composition in memo:
            return memo[composition]
        if len(memo) >= _MEMO_LIMIT:
            memo.clear()
        best = memo[composition] = self.model.best_class(self.counts(composition))
        return best

    def decide_composition(self, composition: tuple[tuple[str, int], ...]) -> DecisionLike:
        """The concept model's decision on a group composition (memoised)."""
        memo = self._decision_memo
        hit = memo.get(composition)
        if hit is None:
            if len(memo) >= _MEMO_LIMIT:
                memo.clear()
            hit = memo[composition] = self.model.decide(self.counts(composition))
        return hit

    # ----------------------------------------------------------------- the clustering rule
    def _key(self, x: float, y: float, z: float) -> tuple[float, float, float]:
        return (x, y, self._vw * z)

    def choose(self, label: str, position_xyz: Sequence[float], place: int = 0) -> int | None:
        """The group an object would join (steps 1 and 2), or None for step 3. Does not change state."""
        best, post = self.profile(label)
        if best is None:
            return None
        index = self._index.get(place)
        if index is None:
            return None
        x, y, z = position_xyz
        candidates = index.within(x, y, self._vw * z)
        groups = self._groups
        for _, gid in candidates:  # (1) same concept as the best case
            if groups[gid].concept == best:
                return gid
        likely = self._likely
        for _, gid in candidates:  # (2) acceptably likely for the object
            c = groups[gid].concept
            if c is not None and post.get(c, 0.0) >= likely:
                return gid
        return None

    def add(self, object_id: int, label: str, position_xyz: Sequence[float], place: int = 0) -> int:
        """Cluster one new object; returns its group id."""
        if object_id in self._object_group:
            raise InputError(f"object {object_id} was already clustered; use move() to update its position")
        x, y, z = (float(v) for v in position_xyz)
        gid = self.choose(label, (x, y, z), place)
        if gid is None:
            best, _ = self.profile(label)
            gid = self.next_group_id
            self.next_group_id += 1
            group = GroupState(gid, place, [object_id], x, y, z, best, Counter({label: 1}))
            self._groups[gid] = group
            self._place_groups.setdefault(place, []).append(gid)
            if best is not None:
                self._place_index(place).insert(gid, x, y, self._vw * z)
        else:
            group = self._groups[gid]
            group.members.append(object_id)
            group.sum_x += x
            group.sum_y += y
            group.sum_z += z
            group.labels[label] += 1
            group.concept = self.best_for(group.composition())
            self._reindex(group)
        self._object_group[object_id] = gid
        self._object_pos[object_id] = (x, y, z)
        self._object_label[object_id] = label
        return gid

    def move(self, object_id: int, position_xyz: Sequence[float]) -> int:
        """Update an object's position (its group's centroid follows); returns its group id."""
        gid = self._object_group[object_id]
        x, y, z = position_xyz
        ox, oy, oz = self._object_pos[object_id]
        self._object_pos[object_id] = (x, y, z)
        group = self._groups[gid]
        group.sum_x += x - ox
        group.sum_y += y - oy
        group.sum_z += z - oz
        if group.concept is not None:
            n = len(group.members)
            self._index[group.place].move(gid, group.sum_x / n, group.sum_y / n, self._vw * group.sum_z / n)
        return gid

    def _place_index(self, place: int) -> SpatialHash:
        index = self._index.get(place)
        if index is None:
            index = self._index[place] = SpatialHash(self._radius)
        return index

    def _reindex(self, group: GroupState) -> None:
        index = self._place_index(group.place)
        if group.concept is None:
            if group.id in index:
                index.remove(group.id)
            return
        cx, cy, cz = group.centroid
        if group.id in index:
            index.move(group.id, cx, cy, self._vw * cz)
        else:
            index.insert(group.id, cx, cy, self._vw * cz)

    def relabel_place(self, old: int, new: int) -> list[int]:
        """Merge place ``old`` into ``new`` (two regions found to be one room); returns the moved groups."""
        if old == new:
            return []
        moved = self._place_groups.pop(old, [])
        for gid in moved:
            group = self._groups[gid]
            index = self._index.get(old)
            if index is not None and gid in index:
                index.remove(gid)
            group.place = new
            self._place_groups.setdefault(new, []).append(gid)
            self._reindex(group)
        self._index.pop(old, None)
        if new in self._place_groups:
            self._place_groups[new].sort()
        return moved

    # ----------------------------------------------------------------- restore (deserialisation)
    def restore_object(self, object_id: int, label: str, position_xyz: Vec3) -> None:
        self.check_label(label)
        self._object_pos[object_id] = position_xyz
        self._object_label[object_id] = label

    def restore_group(
        self, gid: int, place: int, members: Sequence[int], sums: Vec3, concept: str | None
    ) -> None:
        """Put back a group whose members were restored with restore_object()."""
        if gid in self._groups:
            raise InputError(f"group id {gid} restored twice")
        labels = Counter(self._object_label[m] for m in members)
        group = GroupState(gid, place, list(members), *sums, concept, labels)
        self._groups[gid] = group
        for m in members:
            self._object_group[m] = gid
        self._place_groups.setdefault(place, []).append(gid)
        self._place_groups[place].sort()
        self._reindex(group)
        self.next_group_id = max(self.next_group_id, gid + 1)

    # ----------------------------------------------------------------- queries
    def group_of(self, object_id: int) -> int:
        return self._object_group[object_id]

    def state(self, gid: int) -> GroupState:
        return self._groups[gid]

    def states(self) -> list[GroupState]:
        return [self._groups[g] for g in sorted(self._groups)]

    def place_groups(self, place: int) -> list[int]:
        return list(self._place_groups.get(place, ()))

    def position(self, object_id: int) -> Vec3:
        return self._object_pos[object_id]

    def assignments(self) -> dict[int, int]:
        """object id -> group id, in the order the objects arrived."""
        return dict(self._object_group)

    def groups(self) -> tuple[Cluster, ...]:
        return tuple(
            Cluster(g.id, g.place, tuple(g.members), g.centroid, g.concept) for g in self.states()
        )

    def decide(self, gid: int) -> DecisionLike:
        """The concept model's decision (outcome, accepted concepts, posteriors) on group ``gid``."""
        return self.decide_composition(self._groups[gid].composition())

    def group_record(self, gid: int) -> Group:
        """The :class:`~semantic_map.records.Group` record of ``gid``: ``concept`` is the decided concept
        (the accepted one when CLASSIFIED, else None); ``accepted`` and ``posterior`` come from decide()."""
        g = self._groups[gid]
        d = self.decide(gid)
        return Group(
            id=g.id, objects=tuple(g.members), centroid=g.centroid, concept=d.label, outcome=d.outcome,
            accepted=tuple(d.accepted), posterior=dict(d.posterior), place=g.place,
        )  # fmt: skip

    def group_records(self) -> tuple[Group, ...]:
        return tuple(self.group_record(g) for g in sorted(self._groups))
