"""argparse value types that check numbers where they are parsed, so an error names the flag
(``argument --tf-wait: ...``), never an internal field, and no NaN, infinity or overflow gets through."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

__all__ = ["bounded_float"]


def bounded_float(low: float, high: float, *, low_open: bool = False, unit: str = "") -> Callable[[str], float]:
    """A type for ``add_argument(type=...)``: a finite float in ``[low, high]`` (``(low, high]`` with ``low_open``)."""
    left = "(" if low_open else "["
    expected = f"a number in {left}{low:g}, {high:g}]" + (f" {unit}" if unit else "")

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"invalid value {text!r}: expected {expected}") from None
        inside = (value > low if low_open else value >= low) and value <= high
        if not (math.isfinite(value) and inside):
            raise argparse.ArgumentTypeError(f"invalid value {text!r}: expected {expected}")
        return value

    return parse
