"""A top-down figure of a semantic map, read at a glance (like Fig. 3/4 of seed 001).

Rooms are outlined (their polygons where the map knows them, else the hull of their objects) and labelled
with their type and its posterior; each group is a filled region (its objects' hull, grown by
``group_margin_m``) coloured by its concept, and each *classified* group carries one label, its concept,
placed so that no two labels overlap (:mod:`.labels`; a label that finds no free spot is left out — the
legend still names its colour); groups of several accepted concepts are grey, hatched; free-standing
objects (a group of one that is not classified) are plain grey markers; the legend names the concepts drawn,
and the robot's path is faint. The canvas grows with the map (``inches_per_m``).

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

__all__ = [
    "NO_CONCEPT_RGB", "box_footprint", "concept_colour", "draw_map", "place_centre", "region_polygon",
    "write_topdown_png",
]  # fmt: skip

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


def _place_outline(doc: Mapping[str, Any], place: Mapping[str, Any], margin_m: float) -> list[tuple[float, float]]:
    polygons = (doc.get("state") or {}).get("room_polygons")
    if polygons and 0 <= place["id"] < len(polygons):
        return [(float(p[0]), float(p[1])) for p in polygons[place["id"]]]
    by_group = {g["id"]: g for g in doc.get("groups", [])}
    by_obj = {o["id"]: o for o in doc.get("objects", [])}
    members = [o for gid in place.get("groups", []) for o in by_group.get(gid, {}).get("objects", [])]
    pts = [by_obj[o]["position"][:2] for o in members if o in by_obj]
    return region_polygon(pts, margin_m) if pts else []


def _place_text(place: Mapping[str, Any]) -> str:
    kind = place.get("type")
    if not kind:
        return f"place {place['id']}: unknown"
    return f"place {place['id']}: {kind} ({float((place.get('posterior') or {}).get(kind, 0.0)):.2f})"


def draw_map(
    ax: Any, doc: Mapping[str, Any], *, group_margin_m: float = 0.3, place_margin_m: float = 0.6,
    text_pt: float = 8.0, legend: bool = True, inches_per_m: float | None = None,
) -> dict[str, int]:  # fmt: skip
    """Draw the map document ``doc`` on the matplotlib axes ``ax`` (module docstring); returns counts:
    ``labels`` placed, ``dropped`` labels that found no free spot. With ``inches_per_m`` the figure (of this
    one axes, legend to its right) is sized to the map first: that many inches per metre, 7 to 30 inches."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Polygon

    from .labels import Box, place_labels

    objects = doc.get("objects", [])
    groups = doc.get("groups", [])
    by_obj = {o["id"]: o for o in objects}
    ax.set_aspect("equal")
    ax.grid(True, linewidth=0.3, alpha=0.35)
    xs = [o["position"][0] for o in objects] + [p[1] for p in doc.get("trajectory", [])]
    ys = [o["position"][1] for o in objects] + [p[2] for p in doc.get("trajectory", [])]
    labels: list[tuple[tuple[float, float], str, dict[str, Any]]] = []  # anchor (data), text, style; by priority

    for place in doc.get("places", []):
        outline = _place_outline(doc, place, place_margin_m)
        if len(outline) < 3:
            continue
        xs += [p[0] for p in outline]
        ys += [p[1] for p in outline]
        ax.add_patch(Polygon(outline, closed=True, fill=False, edgecolor="0.3", linestyle="--", linewidth=1.2,
                             zorder=1))  # fmt: skip
        top = max(outline, key=lambda p: (p[1], -p[0]))
        cx = sum(p[0] for p in outline) / len(outline)
        style = {"fontsize": text_pt + 2, "weight": "bold", "color": "0.15", "above": True}
        labels.append(((cx, top[1]), _place_text(place), style))

    seen: dict[str, tuple[float, float, float]] = {}
    multiple = False
    free = set()
    group_labels = []
    for g in groups:
        pts = [by_obj[o]["position"][:2] for o in g.get("objects", []) if o in by_obj]
        if not pts:
            continue
        concept = g.get("concept") if g.get("outcome") == "classified" else None
        if concept is None and g.get("outcome") != "multiple" and len(pts) == 1:
            free.update(g["objects"])  # free-standing: a marker only
            continue
        region = region_polygon(pts, group_margin_m)
        if concept is not None:
            colour = concept_colour(concept)
            seen[concept] = colour
            ax.add_patch(Polygon(region, closed=True, facecolor=(*colour, 0.35), edgecolor=(*colour, 0.95),
                                 linewidth=1.0, zorder=2))  # fmt: skip
            cx, cy = sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts)
            group_labels.append((-len(pts), g["id"], (cx, cy), concept, colour))
        else:
            multiple = multiple or g.get("outcome") == "multiple"
            hatch = "///" if g.get("outcome") == "multiple" else None
            ax.add_patch(Polygon(region, closed=True, facecolor=(*NO_CONCEPT_RGB, 0.12),
                                 edgecolor=(*NO_CONCEPT_RGB, 0.8), hatch=hatch, linewidth=0.8, zorder=2))  # fmt: skip
    for _, _, anchor, concept, colour in sorted(group_labels, key=lambda t: (t[0], t[1])):
        labels.append((anchor, concept, {"fontsize": text_pt, "color": "black",
                                         "bbox": {"boxstyle": "round,pad=0.2", "fc": "white", "ec": colour, "lw": 0.8,
                                                  "alpha": 0.85}}))  # fmt: skip

    concept_of = {g["id"]: (g.get("concept") if g.get("outcome") == "classified" else None) for g in groups}
    for o in objects:
        x, y = o["position"][0], o["position"][1]
        concept = None if o["id"] in free else concept_of.get(o.get("group"))
        if o.get("box"):  # the object's footprint at its size
            ax.add_patch(Polygon(box_footprint(o["position"], o["box"]), closed=True, fill=False, linewidth=0.6,
                                 edgecolor="0.45" if concept is None else concept_colour(concept), zorder=4))
        if concept is None:
            ax.plot([x], [y], marker="o", markersize=3.5, color="0.45", linestyle="", zorder=4)
        else:
            ax.plot([x], [y], marker="s", markersize=3.5, color=concept_colour(concept), markeredgecolor="black",
                    markeredgewidth=0.3, linestyle="", zorder=4)  # fmt: skip
    for d in doc.get("doors", []):
        ax.plot([d["position"][0]], [d["position"][1]], marker="D", markersize=7, color="saddlebrown", zorder=5)
    traj = doc.get("trajectory", [])
    if traj:
        ax.plot([p[1] for p in traj], [p[2] for p in traj], color="black", linewidth=0.7, alpha=0.25, zorder=3)
        ax.plot([traj[0][1]], [traj[0][2]], marker="o", color="black", markersize=4, alpha=0.5, zorder=3)
    if xs:
        pad = 0.5
        ax.set_xlim(min(xs) - pad, max(xs) + pad)
        ax.set_ylim(min(ys) - pad, max(ys) + pad)
        if inches_per_m is not None:
            _fit_figure(ax, inches_per_m, (max(xs) - min(xs) + 2 * pad, max(ys) - min(ys) + 2 * pad))

    if legend:
        handles: list[Any] = [Patch(facecolor=(*c, 0.35), edgecolor=c, label=n) for n, c in sorted(seen.items())]
        if multiple:
            handles.append(Patch(facecolor=(*NO_CONCEPT_RGB, 0.12), edgecolor=NO_CONCEPT_RGB, hatch="///",
                                 label="several concepts"))  # fmt: skip
        handles.append(Line2D([0], [0], marker="o", linestyle="", color="0.45", markersize=4,
                              label="unclassified object"))  # fmt: skip
        if doc.get("places"):
            handles.append(Line2D([0], [0], color="0.3", linestyle="--", label="room (type, posterior)"))
        if doc.get("doors"):
            handles.append(Line2D([0], [0], marker="D", linestyle="", color="saddlebrown", label="door"))
        if traj:
            handles.append(Line2D([0], [0], color="black", alpha=0.35, label="robot path"))
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=text_pt, frameon=False)

    # labels last, where the layout is final: measure each text, place them in display pixels, then draw
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    ax.apply_aspect()
    to_px, to_data = ax.transData, ax.transData.inverted()
    texts, anchors, sizes = [], [], []
    for anchor, text, style in labels:
        above = style.pop("above", False)  # a room's label sits just above its outline
        t = ax.text(0, 0, text, ha="center", va="center", zorder=6, **style)
        ext = t.get_window_extent(renderer)
        texts.append(t)
        px, py = to_px.transform(anchor)
        anchors.append((float(px), float(py + (ext.height / 2 + 3.0 if above else 0.0))))
        sizes.append((ext.width + 2.0, ext.height + 2.0))
    frame = ax.get_window_extent(renderer)
    boxes = place_labels(anchors, sizes, bounds=Box(frame.x0, frame.y0, frame.x1, frame.y1))
    dropped = 0
    for t, anchor, box in zip(texts, anchors, boxes, strict=True):
        if box is None:
            t.remove()
            dropped += 1
            continue
        cx, cy = (box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2
        t.set_position(tuple(to_data.transform((cx, cy))))
        if math.hypot(cx - anchor[0], cy - anchor[1]) > 1.0:  # moved off its anchor: a thin leader line
            (ax_, ay_), (bx_, by_) = to_data.transform(anchor), to_data.transform((cx, cy))
            ax.plot([ax_, bx_], [ay_, by_], color="0.35", linewidth=0.5, zorder=5)
    return {"labels": len(labels) - dropped, "dropped": dropped}


def _fit_figure(ax: Any, inches_per_m: float, span_m: tuple[float, float]) -> None:
    """Size the figure so that the axes show ``span_m`` at ``inches_per_m`` (clamped), the legend beside."""
    sx, sy = span_m
    scale = min(max(inches_per_m, 7.0 / sx), 30.0 / max(sx, sy))
    w, h = sx * scale, sy * scale
    left, bottom, right, top = 0.8, 0.6, 2.6, 0.5  # inches: axis labels, legend, title
    fig = ax.figure
    fig.set_size_inches(w + left + right, h + bottom + top)
    W, H = w + left + right, h + bottom + top
    ax.set_position((left / W, bottom / H, w / W, h / H))


def write_topdown_png(
    doc: Mapping[str, Any],
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    dpi: int = 120,
    group_margin_m: float = 0.3,
    place_margin_m: float = 0.6,
    inches_per_m: float = 0.55,
) -> dict[str, int]:
    """Draw the map document ``doc`` (format ``semantic_map.map/1`` or ``/2``) top-down into a PNG, atomically; the
    canvas has ``inches_per_m`` per metre of the map (7 to 30 inches). Returns :func:`draw_map`'s counts."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0, 8.0), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.08, 0.08, 0.7, 0.84))
    ax.set_xlabel(f"x [m] ({doc.get('frame', 'map')} frame)")
    ax.set_ylabel("y [m]")
    if title:
        ax.set_title(title)
    counts = draw_map(ax, doc, group_margin_m=group_margin_m, place_margin_m=place_margin_m, inches_per_m=inches_per_m)
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png", metadata={"Software": None})
    return counts
