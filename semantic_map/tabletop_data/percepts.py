"""A scene as a robot perceives it: percepts (segments of its own pipeline) beside the true objects.

In the robot regime a scene is segmented by the perception pipeline itself, so one percept may hold two
objects (a merged segment) and one object may fall into two percepts (a split one). A
:class:`PerceivedScene` keeps both sides:

- ``percepts``: a :class:`Scene` whose objects are the percepts (ids 0, 1, ... in segment order), with the
  features the robot measured; its nouns and pair axes are those of each percept's majority owner (for
  display only; scoring reads ``truth``);
- ``truth``: a :class:`Scene` of the true objects with their true pair relations (features unused);
- ``owners``: per percept, how many of its pixels belong to each true object (the simulator's instance
  mask, used for scoring only, never by the interpretation);
- ``visible``: per true object, the share of its unoccluded silhouette the camera saw.

The scoring rule (point-ownership majority), :meth:`PerceivedScene.host`: a true object is represented by
the percept holding the most of its pixels (ties: the lower percept id); an object no percept holds is
unmatched. A merged percept thus hosts several objects; the fragments of a split object that are not its
host represent nothing.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import DataFormatError, InputError
from ..vocabulary import load_tabletop_vocabulary
from .io import dump_scenes, scenes_from_json
from .records import Axis, FrozenMap, Scene, SceneObject, ScenePair

__all__ = ["PerceivedScene", "dump_perceived_scenes", "perceived_scenes_from_json"]


@dataclass(frozen=True)
class PerceivedScene:
    """Percepts and truth of one robot-regime scene (see the module docstring)."""

    percepts: Scene
    truth: Scene
    owners: Mapping[int, Mapping[int, int]]  # percept id -> {true object id: pixels}
    visible: Mapping[int, float]  # true object id -> visible share of its silhouette

    def __post_init__(self) -> None:
        pids = {o.id for o in self.percepts.objects}
        if set(self.owners) != pids:
            raise InputError(
                f"scene {self.id!r}: owners name percepts {sorted(self.owners)}, the percepts are {sorted(pids)}"
            )
        tids = {o.id for o in self.truth.objects}
        stray = {t for m in self.owners.values() for t in m} - tids
        if stray:
            raise InputError(f"scene {self.id!r}: owners name objects {sorted(stray)} that are not in the truth")

    @property
    def id(self) -> str:
        return self.truth.id

    @property
    def seed(self) -> int:
        return self.truth.seed

    def host(self, object_id: int) -> int | None:
        """The percept holding the most pixels of a true object (ties: lower id); None when none holds any."""
        best: tuple[int, int] | None = None
        for pid in sorted(self.owners):
            n = self.owners[pid].get(object_id, 0)
            if n > 0 and (best is None or n > best[1]):
                best = (pid, n)
        return None if best is None else best[0]

    def hosts(self) -> dict[int, int | None]:
        """``host`` of every true object."""
        return {o.id: self.host(o.id) for o in self.truth.objects}

    def represented(self, percept_id: int) -> frozenset[int]:
        """The true objects whose host is this percept (empty for a fragment or a stray segment)."""
        return frozenset(t for t, h in self.hosts().items() if h == percept_id)

    @property
    def merged(self) -> int:
        """Percepts that host more than one true object."""
        counts: dict[int, int] = {}
        for h in self.hosts().values():
            if h is not None:
                counts[h] = counts.get(h, 0) + 1
        return sum(1 for c in counts.values() if c > 1)

    @property
    def fragments(self) -> int:
        """Percepts that host no true object (pieces of split objects, stray segments)."""
        hosted = {h for h in self.hosts().values() if h is not None}
        return sum(1 for o in self.percepts.objects if o.id not in hosted)

    @property
    def unmatched(self) -> int:
        """True objects no percept holds."""
        return sum(1 for h in self.hosts().values() if h is None)


def dump_perceived_scenes(scenes: Iterable[PerceivedScene]) -> list[dict[str, Any]]:
    """JSON records: ``{"id", "seed", "percepts": <a scenes.json record>, "truth": {"objects": [{"id", "noun",
    "adjectives", "position"}], "pairs": [{"first", "second", "vertical", "lateral", "depth"}]},
    "owners": {percept id: {object id: pixels}}, "visible": {object id: share}}`` (ids as JSON strings)."""
    out = []
    for s in scenes:
        t = s.truth
        out.append(
            {
                "id": s.id,
                "seed": s.seed,
                "percepts": dump_scenes([s.percepts])[0],
                "truth": {
                    "objects": [
                        {"id": o.id, "noun": o.noun, "adjectives": dict(o.adjectives), "position": list(o.position)}
                        for o in t.objects
                    ],
                    "pairs": [
                        {"first": p.first, "second": p.second, **{a.value: p.axes[a] for a in Axis}} for p in t.pairs
                    ],
                },
                "owners": {str(k): {str(o): int(n) for o, n in m.items()} for k, m in s.owners.items()},
                "visible": {str(k): round(float(v), 4) for k, v in s.visible.items()},
            }
        )
    return out


def perceived_scenes_from_json(doc: Any, path: str = "robot_scenes.json") -> tuple[PerceivedScene, ...]:
    """The records of :func:`dump_perceived_scenes` back (features of the truth scene are zeros)."""
    voc = load_tabletop_vocabulary()
    if not isinstance(doc, list):
        raise DataFormatError(path, "<document>", "expected a list of robot-regime scenes")
    out = []
    for k, raw in enumerate(doc):
        w = f"[{k}]"
        if not isinstance(raw, dict) or not all(key in raw for key in ("id", "seed", "percepts", "truth", "owners")):
            raise DataFormatError(path, w, "expected an object with id, seed, percepts, truth, owners and visible")
        percepts = scenes_from_json([raw["percepts"]], path)[0]
        try:
            ent, spa = np.zeros(voc.entity_length), np.zeros(voc.spatial_length)
            ent.flags.writeable = spa.flags.writeable = False
            objs = tuple(
                SceneObject(int(o["id"]), str(o["noun"]), FrozenMap(o["adjectives"]), tuple(o["position"]), ent)
                for o in raw["truth"]["objects"]
            )
            pairs = tuple(
                ScenePair(int(p["first"]), int(p["second"]), FrozenMap({a: str(p[a.value]) for a in Axis}), spa, spa)
                for p in raw["truth"]["pairs"]
            )
            owners = FrozenMap(
                {int(pk): FrozenMap({int(o): int(n) for o, n in m.items()}) for pk, m in raw["owners"].items()}
            )
            visible = FrozenMap({int(o): float(v) for o, v in raw.get("visible", {}).items()})
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise DataFormatError(path, w, f"malformed truth, owners or visible: {exc!r}") from exc
        truth = Scene(str(raw["id"]), False, int(raw["seed"]), objs, pairs)
        out.append(PerceivedScene(percepts, truth, owners, visible))
    return tuple(out)
