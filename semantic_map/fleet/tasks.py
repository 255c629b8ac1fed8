"""The work of one task, run on a Dask worker: replay one bag and render its outputs.

A task replays the bag with :func:`semantic_map.ros.replay` and renders the files ``semantic-map replay``
writes (``<stem>_map.json``, ``<stem>_map.png``, ``<stem>_markers.mcap``) into a worker-local temporary
folder, then returns their bytes with the result: the driver writes them under ``--out``, so workers need
no file system shared with the driver (they do need to read the bags). Bad input (a
:class:`~semantic_map.errors.SemanticMapError` or an ``OSError``: corrupt, truncated, missing bags) is
deterministic, so it is caught here and becomes a failed :class:`~semantic_map.fleet.report.BagResult`
instead of an exception Dask would retry; anything else propagates, Dask retries it, and the driver
reports it if the retries run out.

This module imports neither dask nor distributed at import time; :func:`announce_start` does, on a worker.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import SemanticMapError
from ..ros.outputs import default_outputs, write_replay_outputs
from .report import BagResult, BagStatus, PlaceSummary

if TYPE_CHECKING:
    from ..mapping import SemanticMap
    from ..ros import ReplayOptions, ReplayStats

__all__ = [
    "EVENT_TOPIC",
    "BagTask",
    "OutputSpec",
    "TaskOutput",
    "announce_start",
    "error_text",
    "event_topic",
    "render_outputs",
    "replay_bag",
]

EVENT_TOPIC = "semantic_map.fleet"  # workers log a start event per attempt under EVENT_TOPIC.<batch id>


def event_topic(batch: str) -> str:
    """The topic of a batch's start events."""
    return f"{EVENT_TOPIC}.{batch}"


@dataclass(frozen=True)
class OutputSpec:
    """Which of ``replay``'s outputs a batch writes per bag (the map JSON always is rendered)."""

    png: bool = True
    markers: bool = False
    graph: str | None = None  # a graph format of semantic_map.export, or None


@dataclass(frozen=True)
class BagTask:
    """One bag of a batch: where it is, its output folder name, the replay options and the models."""

    batch: str  # the batch id (names the topic of its start events)
    index: int
    bag: str  # the path as given (the report shows it)
    folder: str  # output folder name under --out (see discover.folder_names)
    options: ReplayOptions
    models: Any = None  # a ModelBundle loaded by the driver, or None for the shipped models
    outputs: OutputSpec = field(default_factory=OutputSpec)
    path: str = ""  # the absolute path the worker reads (default: ``bag``)


@dataclass(frozen=True)
class TaskOutput:
    """A task's result and the bytes of its output files (file name -> content)."""

    result: BagResult
    files: tuple[tuple[str, bytes], ...] = ()


def error_text(exc: BaseException) -> str:
    """``"BagError: cannot open bag ..."``: the exception's type and message, on one line."""
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def announce_start(batch: str, index: int) -> tuple[str | None, int]:
    """Log a start event for this attempt (the driver counts running tasks and attempts from them);
    returns (worker address or None when not on a Dask worker, process id)."""
    pid = os.getpid()
    try:
        from distributed import get_worker

        worker = get_worker()
    except (ImportError, ValueError):
        return None, pid
    worker.log_event(event_topic(batch), {"index": index, "worker": worker.address, "pid": pid})
    return str(worker.address), pid


def render_outputs(bag: Path, smap: SemanticMap, stats: ReplayStats, outputs: OutputSpec) -> dict[str, bytes]:
    """The files ``semantic-map replay BAG`` writes (through the same writer), as name -> bytes."""
    with tempfile.TemporaryDirectory(prefix="semantic_map_fleet_") as tmp:
        spec = default_outputs(bag, Path(tmp), markers=outputs.markers, png=outputs.png, graph=outputs.graph)
        return {p.name: p.read_bytes() for p in write_replay_outputs(bag, smap, stats, spec)}


def _places(map_json: bytes) -> tuple[PlaceSummary, ...]:
    doc = json.loads(map_json)
    return tuple(PlaceSummary(int(p["id"]), p.get("type"), str(p.get("outcome", ""))) for p in doc.get("places", []))


def replay_bag(task: BagTask) -> TaskOutput:
    """Replay ``task.bag`` and render its outputs; bad input becomes a failed result (see the module)."""
    from ..ros import ReplayStats, format_summary, replay

    start, cpu = time.perf_counter(), time.process_time()
    worker, pid = announce_start(task.batch, task.index)
    bag = Path(task.path or task.bag)
    stats = ReplayStats()
    try:
        smap = replay(bag, task.options, models=task.models, stats=stats)
        files = render_outputs(bag, smap, stats, task.outputs)
    except (SemanticMapError, OSError) as exc:
        failed = BagResult(task.index, task.bag, task.folder, BagStatus.FAILED, error=error_text(exc),
                           wall_s=time.perf_counter() - start, cpu_s=time.process_time() - cpu, worker=worker,
                           pid=pid)  # fmt: skip
        return TaskOutput(failed)
    map_path = default_outputs(bag).map_json
    assert map_path is not None  # default_outputs always names the map
    map_bytes = files[map_path.name]
    result = BagResult(
        task.index, task.bag, task.folder, BagStatus.OK,
        places=_places(map_bytes), objects=stats.objects, groups=stats.groups, messages=stats.messages_read,
        detections_seen=stats.detections_seen, detections_used=stats.detections_used,
        detections_dropped=stats.dropped_total,
        dropped=tuple((r.value, n) for r, n in sorted(stats.dropped.items(), key=lambda kv: kv[0].value)),
        wall_s=time.perf_counter() - start, cpu_s=time.process_time() - cpu, worker=worker, pid=pid,
        map_sha256=hashlib.sha256(map_bytes).hexdigest(), summary=format_summary(stats),
        files=tuple(sorted(files)),
    )  # fmt: skip
    return TaskOutput(result, tuple(sorted(files.items())))
