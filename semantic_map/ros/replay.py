"""The replay API: a bag in, a :class:`~semantic_map.mapping.SemanticMap` (or map-frame detections) out.

```python
from semantic_map.ros import replay, iter_detections, ReplayStats
stats = ReplayStats()
smap = replay("run.mcap", label_map="coco80", min_score=0.3, stats=stats)
for det in iter_detections("run.bag", map_frame="odom"):   # your own stack
    ...
```
Keyword options are the fields of :class:`~semantic_map.ros.options.ReplayOptions`.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..records import Detection
from .stream import Pose, ReplayOptions, iter_events, open_stream, resolve_options
from .summary import DropReason, ReplayStats

if TYPE_CHECKING:
    from ..mapping import SemanticMap

__all__ = ["iter_detections", "map_document", "replay"]


def iter_detections(
    path: str | Path,
    options: ReplayOptions | None = None,
    *,
    stats: ReplayStats | None = None,
    progress: bool = False,
    **overrides: Any,
) -> Iterator[Detection]:
    """Map-frame detections of a bag, in time order (doors included, labelled ``door``)."""
    opts = resolve_options(options, overrides)
    st = stats if stats is not None else ReplayStats()
    for ev in iter_events(path, opts, st, progress=progress):
        if isinstance(ev, Detection):
            yield ev


def replay(
    path: str | Path,
    options: ReplayOptions | None = None,
    *,
    smap: SemanticMap | None = None,
    models: Any = None,
    stats: ReplayStats | None = None,
    progress: bool = False,
    observer: Callable[[SemanticMap, Detection | Pose], None] | None = None,
    **overrides: Any,
) -> SemanticMap:
    """Replay a bag into ``smap`` (default: a new ``SemanticMap(models, unknown="count")``) and return it.

    Detections and robot poses go in in time order; ``stats`` (if given) is filled with the counts.
    ``observer(smap, event)``, if given, is called after each detection or pose went into the map.
    """
    from ..mapping import SemanticMap

    opts = resolve_options(options, overrides)
    st = stats if stats is not None else ReplayStats()
    with open_stream(path, opts, st) as stream:  # bag errors come before the models load
        if smap is None:
            smap = SemanticMap(models, unknown="count")
        _label_map_for(stream, opts, smap)
        add, add_pose = smap.add, smap.add_pose
        unknown_before = sum(smap.unknown_labels.values())
        for ev in stream.events(progress):
            if isinstance(ev, Pose):
                add_pose(ev.stamp, ev.position)
                if observer is not None:
                    observer(smap, ev)
                continue
            oid = add(ev)
            if ev.label == "door" or oid is not None:
                st.detections_used += 1
                st.doors_used += ev.label == "door"
            if observer is not None:
                observer(smap, ev)
    rejected = sum(smap.unknown_labels.values()) - unknown_before
    if rejected > 0:
        st.dropped[DropReason.UNKNOWN_LABEL] += rejected
    st.objects, st.groups, st.places = len(smap.objects), len(smap.groups), len(smap.places)
    return smap


def _label_map_for(stream: Any, opts: ReplayOptions, smap: SemanticMap) -> None:
    """A named or file label map is the one for the models' vocabulary (``coco80`` for ``home`` models is
    the COCO map to the home types); without one, the shipped map the bag named (its VisionInfo), for the
    models' vocabulary."""
    from ..vocabulary import vocabulary_for_digest
    from .label_map import SHIPPED_LABEL_MAPS, LabelMap, load_label_map

    vocab = vocabulary_for_digest(smap.models.vocabulary_digest)
    if vocab is None:
        return
    if isinstance(opts.label_map, LabelMap):
        load_label_map(opts.label_map, vocabulary=vocab.name)  # raises when it maps to another vocabulary
    elif vocab.name != "places":
        spec = opts.label_map
        if spec is None and stream.labels.source in SHIPPED_LABEL_MAPS:
            spec = stream.labels.source  # the name _choose_label_map took from the bag (or its default)
        stream.labels = load_label_map(spec, vocabulary=vocab.name)


def map_document(smap: SemanticMap, stats: ReplayStats | None = None) -> dict[str, Any]:
    """The JSON map (``smap.to_json()``, with the trajectory), plus a ``replay`` block of counts when
    ``stats`` is given (its class ids are the bag's own, so they differ between a ROS 1 and a ROS 2 bag)."""
    doc: dict[str, Any] = json.loads(smap.to_json())
    if "trajectory" not in doc:
        doc["trajectory"] = [list(p) for p in smap.trajectory]
    if stats is not None:
        doc["replay"] = stats.as_dict()
    return doc
