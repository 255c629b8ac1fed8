"""The batch's progress bar: tasks done, failed and running, on :class:`semantic_map.progress.Progress`.

``started`` is called from the Dask client's event thread (a worker's start event), ``finished`` and
``refresh`` from the driver's loop; the bar is drawn only from the driver's thread.
"""

from __future__ import annotations

import threading
from collections import defaultdict
from types import TracebackType
from typing import TextIO

from ..progress import Progress

__all__ = ["BatchProgress"]


class BatchProgress:
    """``with BatchProgress(n, "replay-batch", unit="bag") as bar: bar.started(i, w); bar.finished(i, ok)``."""

    def __init__(
        self, total: int, desc: str, *, unit: str = "bag", enabled: bool = True, stream: TextIO | None = None
    ) -> None:
        self._bar = Progress(total, desc, unit=unit, enabled=enabled, stream=stream)
        self._lock = threading.Lock()
        self._starts: defaultdict[int, list[str]] = defaultdict(list)  # task -> workers of its attempts
        self._running: set[int] = set()
        self._finished: set[int] = set()
        self.done = 0
        self.failed = 0

    def __enter__(self) -> BatchProgress:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    @property
    def running(self) -> int:
        with self._lock:
            return len(self._running)

    def note(self) -> str:
        return f"{self.done} done, {self.failed} failed, {self.running} running"

    def started(self, index: int, worker: str) -> int:
        """A worker began an attempt at task ``index``; returns the attempt number (1 = first)."""
        with self._lock:
            self._starts[index].append(worker)
            if index not in self._finished:
                self._running.add(index)
            return len(self._starts[index])

    def attempts(self, index: int) -> list[str]:
        """The workers that started task ``index``, in order (one per attempt seen so far)."""
        with self._lock:
            return list(self._starts.get(index, ()))

    def finished(self, index: int, ok: bool) -> None:
        with self._lock:
            self._finished.add(index)
            self._running.discard(index)
        if ok:
            self.done += 1
        else:
            self.failed += 1
        self._bar.update(1, note=self.note())

    def refresh(self) -> None:
        """Redraw with the current counts (at most as often as the bar's interval allows)."""
        self._bar.update(0, note=self.note())

    def close(self) -> None:
        self._bar.note = self.note()
        self._bar.close()
