"""A small progress bar for long work: counts, rate and time left, on stderr.

On a terminal it redraws one line; elsewhere (CI logs, pipes) it prints a line at most every
``interval_s`` seconds and a final line, so logs stay short.
"""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import TextIO

__all__ = ["Progress", "format_rate"]


def format_rate(per_s: float) -> str:
    """A rate for the bar: whole numbers from 10/s up (with thousands separators), two decimals below."""
    return f"{per_s:,.0f}" if per_s >= 10 else f"{per_s:.2f}"


class Progress:
    """``with Progress(total, "replay", unit="msg") as bar: bar.update(1, note="...")``."""

    def __init__(
        self,
        total: int | None,
        desc: str,
        *,
        unit: str = "it",
        stream: TextIO | None = None,
        enabled: bool = True,
        interval_s: float = 0.2,
    ) -> None:
        self.total = total
        self.desc = desc
        self.unit = unit
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.count = 0
        self.note = ""
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._interval_s = interval_s if self._tty else max(interval_s, 5.0)
        self._start = time.perf_counter()
        self._last = -1e9

    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    def update(self, n: int = 1, note: str | None = None) -> None:
        self.count += n
        if note is not None:
            self.note = note
        now = time.perf_counter()
        if self.enabled and now - self._last >= self._interval_s:
            self._last = now
            self._draw(now, final=False)

    def render(self, now: float | None = None) -> str:
        """The bar's text for the current state."""
        now = time.perf_counter() if now is None else now
        elapsed = max(now - self._start, 1e-9)
        rate = self.count / elapsed
        speed = f"{format_rate(rate)} {self.unit}/s"
        if self.total:
            frac = min(self.count / self.total, 1.0)
            filled = round(24 * frac)
            left = (self.total - self.count) / rate if rate > 0 else float("inf")
            eta = f"{left:5.0f}s left" if left != float("inf") else "  ?s left"
            text = (
                f"{self.desc} [{'#' * filled}{'.' * (24 - filled)}] {self.count}/{self.total} {self.unit} "
                f"{speed} {eta}"
            )
        else:
            text = f"{self.desc} {self.count} {self.unit} {speed} {elapsed:5.1f}s"
        return f"{text} {self.note}".rstrip()

    def _draw(self, now: float, final: bool) -> None:
        text = self.render(now)
        if self._tty:
            self.stream.write("\r\x1b[2K" + text + ("\n" if final else ""))
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self._draw(time.perf_counter(), final=True)
            self.enabled = False
