"""The batch progress bar: done, failed and running counts, and attempts per task."""

from __future__ import annotations

import io

from semantic_map.fleet.progress import BatchProgress


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_counts_running_done_failed_and_attempts() -> None:
    stream = _Tty()
    with BatchProgress(3, "replay-batch", stream=stream) as bar:
        assert bar.started(0, "w1") == 1 and bar.started(1, "w2") == 1
        assert bar.running == 2 and bar.note() == "0 done, 0 failed, 2 running"
        assert bar.started(0, "w2") == 2  # worker w1 was lost: a second attempt, still one running task
        assert bar.running == 2 and bar.attempts(0) == ["w1", "w2"]
        bar.finished(0, True)
        bar.finished(1, False)
        assert (bar.done, bar.failed, bar.running) == (1, 1, 0)
        bar.started(2, "w1")
        bar.refresh()
        bar.finished(2, True)
        bar.started(2, "w9")  # a late start event of a finished task does not count as running
        assert bar.running == 0
    text = stream.getvalue()
    assert "3/3 bag" in text and text.rstrip().endswith("2 done, 1 failed, 0 running")


def test_disabled_bar_writes_nothing() -> None:
    stream = io.StringIO()
    with BatchProgress(1, "x", enabled=False, stream=stream) as bar:
        bar.started(0, "w")
        bar.finished(0, True)
    assert stream.getvalue() == ""
