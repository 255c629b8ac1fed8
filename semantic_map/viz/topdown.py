"""A top-down figure of a semantic map: objects, groups as coloured regions numbered with their concept,
places with their type, doors, the robot's path (like Fig. 3/4 of seed 001).

It draws from the JSON map document (``SemanticMap.to_json()`` parsed), so any saved map can be drawn.
The geometry helpers (:func:`region_polygon`, :func:`concept_colour`) are pure Python and shared with the
marker export (:mod:`semantic_map.ros.markers`); matplotlib (Agg) is imported only to draw.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

from ..atomic import atomic_path
from ..vocabulary import load_places_vocabulary

__all__ = ["NO_CONCEPT_RGB", "box_footprint", "concept_colour", "place_centre", "region_polygon", "write_topdown_png"]

# matplotlib's tab20 (hex), so the PNG and the markers use the same colours without importing matplotlib
_PALETTE = (
    "1f77b4", "ff7f0e", "2ca02c", "d62728", "9467bd", "8c564b", "e377c2", "17becf", "bcbd22", "aec7e8",
    "ffbb78", "98df8a", "ff9896", "c5b0d5", "c49c94", "f7b6d2", "dbdb8d", "9edae5", "7f7f7f", "c7c7c7",
)  # fmt: skip
NO_CONCEPT_RGB = (0.55, 0.55, 0.55)


def concept_colour(concept: str | None) -> tuple[float, float, float]:
    """RGB in [0, 1] of a concept (fixed by its index in the vocabulary); grey for None or unknown."""
    if concept is None:
        return NO_CONCEPT_RGB
    names = load_places_vocabulary().concepts
    if concept not in names:
        return NO_CONCEPT_RGB
    h = _PALETTE[names.index(concept) % len(_PALETTE)]
    return (int(h[0:2], 16) / 255.0, int(h[2:4], 16) / 255.0, int(h[4:6], 16) / 255.0)


def _hull(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Convex hull, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def region_polygon(
    points_xy: Sequence[Sequence[float]], margin_m: float = 0.3, arc_points: int = 12
) -> list[tuple[float, float]]:
    """The convex hull of ``points_xy`` grown by ``margin_m`` (each point as a disc), counter-clockwise."""
    grown = [
        (float(p[0]) + margin_m * math.cos(2 * math.pi * k / arc_points),
         float(p[1]) + margin_m * math.sin(2 * math.pi * k / arc_points))
        for p in points_xy
        for k in range(arc_points)
    ]  # fmt: skip
    return _hull(grown)


def box_footprint(position: Sequence[float], box: Mapping[str, Any]) -> list[tuple[float, float]]:
    """The xy footprint (convex hull of the 8 corners, counter-clockwise) of a map object's box
    (``{"size_m", "quat_xyzw"}``, centred at ``position``)."""
    x, y, z, w = (float(v) for v in box["quat_xyzw"])
    r = ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
         (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)))  # the rotation's x and y rows
    hx, hy, hz = (0.5 * float(v) for v in box["size_m"])
    corners = [(float(position[0]) + r[0][0] * a + r[0][1] * b + r[0][2] * c,
                float(position[1]) + r[1][0] * a + r[1][1] * b + r[1][2] * c)
               for a in (-hx, hx) for b in (-hy, hy) for c in (-hz, hz)]  # fmt: skip
    return _hull(corners)


def place_centre(doc: Mapping[str, Any], place: Mapping[str, Any]) -> tuple[float, float] | None:
    """Mean xy of the objects of a place's groups (None for a place without objects)."""
    by_group = {g["id"]: g for g in doc.get("groups", [])}
    by_obj = {o["id"]: o for o in doc.get("objects", [])}
    pts = [by_obj[o]["position"] for gid in place.get("groups", []) for o in by_group.get(gid, {}).get("objects", [])
           if o in by_obj]  # fmt: skip
    if not pts:
        return None
    return (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))


def write_topdown_png(
    doc: Mapping[str, Any],
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    dpi: int = 120,
    group_margin_m: float = 0.3,
    place_margin_m: float = 0.6,
    show_labels: bool = True,
) -> None:
    """Draw the map document ``doc`` (format ``semantic_map.map/1`` or ``/2``) top-down into a PNG, atomically."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon

    objects = doc.get("objects", [])
    groups = doc.get("groups", [])
    by_obj = {o["id"]: o for o in objects}
    xs = [o["position"][0] for o in objects] + [p[1] for p in doc.get("trajectory", [])]
    ys = [o["position"][1] for o in objects] + [p[2] for p in doc.get("trajectory", [])]
    span = max((max(xs) - min(xs)) if xs else 1.0, (max(ys) - min(ys)) if ys else 1.0, 1.0)
    w = 8.0
    h = max(4.0, min(14.0, w * ((max(ys) - min(ys)) if ys else 1.0) / max((max(xs) - min(xs)) if xs else 1.0, 1e-3)))
    fig = Figure(figsize=(w + 2.5, h), dpi=dpi)
    ax = fig.add_subplot(1, 1, 1)
    ax.set_aspect("equal")
    ax.set_xlabel(f"x [m] ({doc.get('frame', 'map')} frame)")
    ax.set_ylabel("y [m]")
    ax.grid(True, linewidth=0.3, alpha=0.5)
    if title:
        ax.set_title(title)
    text_pt = max(5.0, min(8.0, 60.0 / span))

    # places: a light outline around their objects, and the type
    for place in doc.get("places", []):
        pts = [by_obj[o]["position"][:2] for gid in place.get("groups", [])
               for g in groups if g["id"] == gid for o in g.get("objects", []) if o in by_obj]  # fmt: skip
        if not pts:
            continue
        poly = region_polygon(pts, place_margin_m)
        ax.add_patch(Polygon(poly, closed=True, fill=False, edgecolor="0.35", linestyle="--", linewidth=1.0))
        cx, cy = place_centre(doc, place) or (pts[0][0], pts[0][1])
        top = max(p[1] for p in poly)
        ax.text(cx, top + 0.15, f"place {place['id']}: {place.get('type') or 'unknown'}", ha="center",
                va="bottom", fontsize=text_pt + 3, weight="bold", color="0.2")  # fmt: skip

    # groups: filled regions in the concept's colour, numbered with their concept
    seen_concepts: dict[str, tuple[float, float, float]] = {}
    for g in groups:
        pts = [by_obj[o]["position"][:2] for o in g.get("objects", []) if o in by_obj]
        if not pts:
            continue
        colour = concept_colour(g.get("concept"))
        if g.get("concept"):
            seen_concepts[g["concept"]] = colour
        ax.add_patch(Polygon(region_polygon(pts, group_margin_m), closed=True, facecolor=(*colour, 0.28),
                             edgecolor=(*colour, 0.9), linewidth=1.0))  # fmt: skip
        cx = sum(p[0] for p in pts) / len(pts)
        cy = sum(p[1] for p in pts) / len(pts)
        concept = g.get("concept") or ("multiple" if g.get("outcome") == "multiple" else "none")
        ax.text(cx, cy, f"{g['id']}: {concept}", ha="center", va="center", fontsize=text_pt + 1, weight="bold",
                color="black", bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                                     "alpha": 0.6})  # fmt: skip

    # objects
    for o in objects:
        g = next((gg for gg in groups if gg["id"] == o.get("group")), None)
        colour = concept_colour(g.get("concept") if g else None)
        x, y = o["position"][0], o["position"][1]
        if o.get("box"):
            ax.add_patch(Polygon(box_footprint(o["position"], o["box"]), closed=True, fill=False,
                                 edgecolor=colour, linewidth=0.8))  # fmt: skip
        ax.plot([x], [y], marker="s", markersize=4, color=colour, markeredgecolor="black", markeredgewidth=0.4)
        if show_labels:
            ax.annotate(o["label"], (x, y), xytext=(2, -6), textcoords="offset points", fontsize=text_pt - 1,
                        color="0.15")  # fmt: skip

    # doors and the path
    for d in doc.get("doors", []):
        ax.plot([d["position"][0]], [d["position"][1]], marker="D", markersize=7, color="saddlebrown")
    traj = doc.get("trajectory", [])
    if traj:
        ax.plot([p[1] for p in traj], [p[2] for p in traj], color="black", linewidth=0.8, alpha=0.7, label="robot path")
        ax.plot([traj[0][1]], [traj[0][2]], marker="o", color="black", markersize=4)

    from matplotlib.lines import Line2D

    handles = [Line2D([0], [0], marker="s", linestyle="", color=c, label=n, markersize=7)
               for n, c in sorted(seen_concepts.items())]  # fmt: skip
    if traj:
        handles.append(Line2D([0], [0], color="black", linewidth=0.8, label="robot path"))
    if doc.get("doors"):
        handles.append(Line2D([0], [0], marker="D", linestyle="", color="saddlebrown", label="door"))
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    ax.autoscale_view()
    fig.tight_layout()
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png", metadata={"Software": None})
