"""A greedy label placer: each label at the first candidate offset where its box overlaps no box placed before.

Pure Python, in whatever units the caller uses (the figures use display pixels). Labels are taken in the
order given (put the important ones first); a label tries its candidate offsets in order — its anchor,
then above, below, right, left and the diagonals, then the same at twice, three and four times the distance —
and is dropped (None) when every candidate collides with a label already placed or an obstacle box, or
leaves the ``bounds``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["Box", "boxes_overlap", "candidate_offsets", "place_labels"]


@dataclass(frozen=True, slots=True)
class Box:
    """An axis-aligned box: lower-left corner (x0, y0), upper-right (x1, y1)."""

    x0: float
    y0: float
    x1: float
    y1: float


def boxes_overlap(a: Box, b: Box) -> bool:
    """Whether two boxes share interior points (touching edges do not overlap)."""
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def candidate_offsets(width: float, height: float, rings: int = 4) -> list[tuple[float, float]]:
    """Offsets of a label's centre from its anchor, nearest first (module docstring)."""
    out = [(0.0, 0.0)]
    dirs = ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (-1, 1), (1, -1), (-1, -1))
    for k in range(1, rings + 1):
        out += [(dx * k * width * 0.6, dy * k * height * 1.1) for dx, dy in dirs]
    return out


def place_labels(
    anchors: Sequence[tuple[float, float]],
    sizes: Sequence[tuple[float, float]],
    *,
    obstacles: Sequence[Box] = (),
    bounds: Box | None = None,
    rings: int = 4,
) -> list[Box | None]:
    """Per label (anchor = wanted centre, size = (width, height)), the box it is placed in, or None."""
    placed: list[Box] = list(obstacles)
    out: list[Box | None] = []
    for (ax, ay), (w, h) in zip(anchors, sizes, strict=True):
        chosen = None
        for dx, dy in candidate_offsets(w, h, rings):
            cx, cy = ax + dx, ay + dy
            box = Box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
            if bounds is not None and not (
                bounds.x0 <= box.x0 and box.x1 <= bounds.x1 and bounds.y0 <= box.y0 and box.y1 <= bounds.y1
            ):
                continue
            if any(boxes_overlap(box, other) for other in placed):
                continue
            chosen = box
            break
        if chosen is not None:
            placed.append(chosen)
        out.append(chosen)
    return out
