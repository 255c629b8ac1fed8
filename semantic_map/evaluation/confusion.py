"""The place confusion matrix: true place type × typed place type, with an ``unknown`` column.

A place is typed T when its place decision accepts exactly T (``place.type == T``); otherwise — no type
accepted, or several — it is ``unknown`` (``place.type is None``). Per-type accuracy is the fraction of a
true type's places typed as that type.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..concepts import Decision

__all__ = ["UNKNOWN", "confusion_matrix", "format_confusion", "per_type_accuracy"]

UNKNOWN = "unknown"


def confusion_matrix(
    truth: Sequence[str], decisions: Sequence[Decision], columns: Sequence[str]
) -> dict[str, dict[str, int]]:
    """``{true type: {typed type or "unknown": count}}``; rows in first-seen order of ``columns`` then truth,
    every column of ``columns`` and ``unknown`` present in every row."""
    rows = [t for t in columns if t in set(truth)] + sorted(set(truth) - set(columns))
    cols = [*columns, UNKNOWN]
    out = {t: dict.fromkeys(cols, 0) for t in rows}
    for t, d in zip(truth, decisions, strict=True):
        typed = d.label if d.label is not None else UNKNOWN
        out[t][typed if typed in out[t] else UNKNOWN] += 1
    return out


def per_type_accuracy(confusion: dict[str, dict[str, int]]) -> dict[str, float]:
    """Fraction of each true type's places typed as that type."""
    return {t: (row.get(t, 0) / n if (n := sum(row.values())) else 0.0) for t, row in confusion.items()}


def format_confusion(confusion: dict[str, dict[str, int]], title: str = "") -> str:
    """The matrix as text, rows true types, columns typed types, with per-type accuracy."""
    if not confusion:
        return ""
    cols = list(next(iter(confusion.values())))
    width = max(8, *(len(c) + 1 for c in cols))
    lines = [title] if title else []
    corner = "true / typed"
    lines.append(f"{corner:<14}" + "".join(f"{c:>{width}}" for c in cols) + f"{'accuracy':>10}")
    acc = per_type_accuracy(confusion)
    for t, row in confusion.items():
        cells = "".join(f"{row[c]:>{width}}" for c in cols)
        lines.append(f"{t:<14}{cells}{100 * acc[t]:>9.1f}%")
    n = sum(sum(r.values()) for r in confusion.values())
    ok = sum(r.get(t, 0) for t, r in confusion.items())
    lines.append(f"{'all':<14}{'':>{width * len(cols)}}{(100 * ok / n if n else 0):>9.1f}%  ({ok}/{n})")
    return "\n".join(lines) + "\n"
