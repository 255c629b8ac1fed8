"""The batch report: one row per bag (places and their types, counts, wall time, worker, error), written
as ``report.json`` and ``report.csv``.

``report.json`` (format ``semantic_map.fleet_report/1``)::

    {"format", "bags", "succeeded", "failed", "wall_s", "startup_s", "workers", "scheduler", "retries",
     "results": [{"bag", "folder", "status": "ok"|"failed", "error", "places": [{"id", "type", "outcome"}],
                  "objects", "groups", "messages", "detections_seen", "detections_used",
                  "detections_dropped", "dropped": {reason: n}, "wall_s", "cpu_s", "worker", "pid", "attempts",
                  "map_sha256", "files", "summary"}, ...]}

``report.csv`` has the columns of :data:`CSV_COLUMNS`, one row per bag in bag order; counts of a failed
bag are empty, ``place_types`` is ``id:type`` joined by ``;`` (``-`` for an untyped place), ``dropped``
is ``reason=n`` joined by ``;``.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any

__all__ = ["CSV_COLUMNS", "REPORT_FORMAT", "BagResult", "BagStatus", "BatchReport", "PlaceSummary", "write_report"]

REPORT_FORMAT = "semantic_map.fleet_report/1"
CSV_COLUMNS = (
    "bag", "folder", "status", "error", "places", "place_types", "objects", "groups", "messages",
    "detections_seen", "detections_used", "detections_dropped", "dropped", "wall_s", "cpu_s", "worker", "attempts",
    "map_sha256",
)  # fmt: skip


class BagStatus(StrEnum):
    """How a bag's task ended."""

    OK = "ok"
    FAILED = "failed"


@dataclass(frozen=True)
class PlaceSummary:
    """A place of a replayed map: its id, its type (None when not classified) and the outcome."""

    id: int
    type: str | None
    outcome: str


@dataclass(frozen=True)
class BagResult:
    """What one bag's replay gave (counts are None for a failed bag)."""

    index: int
    bag: str
    folder: str
    status: BagStatus
    error: str | None = None
    places: tuple[PlaceSummary, ...] = ()
    objects: int | None = None
    groups: int | None = None
    messages: int | None = None
    detections_seen: int | None = None
    detections_used: int | None = None
    detections_dropped: int | None = None
    dropped: tuple[tuple[str, int], ...] = ()
    wall_s: float | None = None
    cpu_s: float | None = None  # CPU time of the worker process during the task
    worker: str | None = None
    pid: int | None = None
    attempts: int = 1
    map_sha256: str | None = None
    summary: str | None = None
    files: tuple[str, ...] = ()  # output files, relative to the batch's output folder
    map_json: str | None = field(default=None, repr=False, compare=False)  # the map text, when kept

    @property
    def ok(self) -> bool:
        return self.status is BagStatus.OK

    def as_dict(self) -> dict[str, Any]:
        """The JSON row (without the map text)."""
        return {
            "bag": self.bag, "folder": self.folder, "status": self.status.value, "error": self.error,
            "places": [{"id": p.id, "type": p.type, "outcome": p.outcome} for p in self.places],
            "objects": self.objects, "groups": self.groups, "messages": self.messages,
            "detections_seen": self.detections_seen, "detections_used": self.detections_used,
            "detections_dropped": self.detections_dropped, "dropped": dict(self.dropped),
            "wall_s": None if self.wall_s is None else round(self.wall_s, 4),
            "cpu_s": None if self.cpu_s is None else round(self.cpu_s, 4), "worker": self.worker,
            "pid": self.pid, "attempts": self.attempts, "map_sha256": self.map_sha256,
            "files": list(self.files), "summary": self.summary,
        }  # fmt: skip

    def csv_row(self) -> dict[str, str]:
        failed = not self.ok

        def num(v: int | None) -> str:
            return "" if v is None else str(v)

        return {
            "bag": self.bag, "folder": self.folder, "status": self.status.value, "error": self.error or "",
            "places": "" if failed else str(len(self.places)),
            "place_types": ";".join(f"{p.id}:{p.type or '-'}" for p in self.places),
            "objects": num(self.objects), "groups": num(self.groups), "messages": num(self.messages),
            "detections_seen": num(self.detections_seen), "detections_used": num(self.detections_used),
            "detections_dropped": num(self.detections_dropped),
            "dropped": ";".join(f"{r}={n}" for r, n in self.dropped),
            "wall_s": "" if self.wall_s is None else f"{self.wall_s:.3f}",
            "cpu_s": "" if self.cpu_s is None else f"{self.cpu_s:.3f}", "worker": self.worker or "",
            "attempts": str(self.attempts), "map_sha256": self.map_sha256 or "",
        }  # fmt: skip


@dataclass(frozen=True)
class BatchReport:
    """Every bag's result in bag order, and how the batch ran."""

    results: tuple[BagResult, ...]
    wall_s: float  # from the first task submitted to the last result in (cluster start-up excluded)
    workers: int
    scheduler: str
    retries: int
    startup_s: float = 0.0  # starting (or connecting to) the cluster

    @property
    def succeeded(self) -> tuple[BagResult, ...]:
        return tuple(r for r in self.results if r.ok)

    @property
    def failed(self) -> tuple[BagResult, ...]:
        return tuple(r for r in self.results if not r.ok)

    @property
    def bags_per_minute(self) -> float:
        return 60.0 * len(self.results) / self.wall_s if self.wall_s > 0 else float("nan")

    def as_dict(self) -> dict[str, Any]:
        return {
            "format": REPORT_FORMAT, "bags": len(self.results), "succeeded": len(self.succeeded),
            "failed": len(self.failed), "wall_s": round(self.wall_s, 3), "startup_s": round(self.startup_s, 3),
            "workers": self.workers,
            "scheduler": self.scheduler, "retries": self.retries,
            "results": [r.as_dict() for r in self.results],
        }  # fmt: skip

    def to_json(self) -> str:
        return json.dumps(self.as_dict(), indent=1) + "\n"

    def to_csv(self) -> str:
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        for r in self.results:
            writer.writerow(r.csv_row())
        return buf.getvalue()

    def summary(self) -> str:
        """One line: how many bags replayed and failed, the wall time and the rate."""
        return (f"replay-batch: {len(self.succeeded)} of {len(self.results)} bags replayed, {len(self.failed)} "
                f"failed; {self.wall_s:.1f} s on {self.workers} worker{'s' if self.workers != 1 else ''} "
                f"({self.bags_per_minute:.1f} bags/min)")  # fmt: skip


def write_report(report: BatchReport, out_dir: str | Path) -> tuple[Path, Path]:
    """Write ``report.json`` and ``report.csv`` into ``out_dir`` (atomically); returns their paths."""
    from ..atomic import atomic_write_text

    out = Path(out_dir)
    json_path, csv_path = out / "report.json", out / "report.csv"
    atomic_write_text(json_path, report.to_json())
    atomic_write_text(csv_path, report.to_csv())
    return json_path, csv_path
