"""The one rule for numbers that enter the library: finite, of the right type, and within a sane range.

Positions are metres in a map or place frame; no building is kilometres across, so a coordinate beyond
:data:`MAX_ABS_COORDINATE_M` is a unit or parsing error, and refusing it keeps sums of positions (running
means, centroids, grid cells) far from float overflow.
"""

from __future__ import annotations

import math
from typing import Any

from .errors import InputError

__all__ = ["MAX_ABS_COORDINATE_M", "finite_number", "position_m"]

MAX_ABS_COORDINATE_M = 1.0e6


def finite_number(value: Any, name: str, *, low: float | None = None, high: float | None = None,
                  what: str = "a number") -> float:
    """``value`` as a float, refused (InputError naming ``name``) unless a finite real in [low, high].

    Booleans and strings are refused (``"0.4"`` is no number); integers too large for a float are refused.
    """
    if type(value) is float:  # the common case, without the checks below
        number = value
    elif isinstance(value, bool | str | bytes) or value is None:
        raise InputError(f"{name} must be {what}, got {_short(value)}")
    else:
        number = _to_float(value, name, what)
    if not math.isfinite(number):
        raise InputError(f"{name} must be finite, got {number!r}")
    if (low is not None and number < low) or (high is not None and number > high):
        if high is None:
            raise InputError(f"{name} must be >= {low:g}, got {_short(value)}")
        if low is None:
            raise InputError(f"{name} must be <= {high:g}, got {_short(value)}")
        raise InputError(f"{name} must lie in [{low:g}, {high:g}], got {number!r}")
    return number


def _to_float(value: Any, name: str, what: str) -> float:
    try:
        return float(value)
    except OverflowError as exc:
        raise InputError(f"{name} must be {what} of float range, got {_short(value)}") from exc
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be {what}, got {_short(value)}") from exc


def position_m(value: Any, name: str = "position") -> tuple[float, float, float]:
    """Three finite coordinates in metres, each within ±MAX_ABS_COORDINATE_M."""
    if type(value) is tuple and len(value) == 3:  # the common case, without the per-coordinate calls below
        x, y, z = value
        bound = MAX_ABS_COORDINATE_M
        if (type(x) is float and type(y) is float and type(z) is float
                and -bound <= x <= bound and -bound <= y <= bound and -bound <= z <= bound):  # fmt: skip
            return value  # NaN fails every comparison, so it takes the checks below
    try:
        items = value if type(value) is tuple else tuple(value)
    except TypeError as exc:
        raise InputError(f"{name} must be three numbers (x, y, z) in metres, got {_short(value)}") from exc
    if len(items) != 3:
        raise InputError(f"{name} must be three numbers (x, y, z) in metres, got {_short(value)}")
    x, y, z = (coordinate_m(v, name) for v in items)
    return (x, y, z)


def coordinate_m(value: Any, name: str) -> float:
    """One coordinate in metres: finite and within ±MAX_ABS_COORDINATE_M."""
    bound = MAX_ABS_COORDINATE_M
    number = finite_number(value, name, what="a coordinate in metres")
    if abs(number) > bound:
        raise InputError(
            f"{name} has the coordinate {number:g} m, beyond ±{bound:g} m (positions are metres in a map "
            "frame); check the units"
        )
    return number


def _short(value: Any, limit: int = 80) -> str:
    """``repr(value)`` cut to ``limit`` characters; a huge integer by its number of digits."""
    if isinstance(value, int) and value.bit_length() > 64:  # repr could exceed Python's digit limit
        return f"an integer of about {int(value.bit_length() * math.log10(2)) + 1} digits"
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 1] + "…"
