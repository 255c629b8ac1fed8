"""Top-down figures of evaluated places, like Fig. 3/4 of seed 001.

The map on the left is drawn as :func:`semantic_map.viz.topdown.draw_map` draws a replayed map, with the
constrained model's decisions: the room outline with its type and posterior, each group a filled region in
its concept's colour with one label per classified group (no two overlapping), free-standing objects as
plain markers. The panel on the right lists every group of more than one object (or classified) under both
models (distinctiveness only, constrained) with its objects, and the place type each model infers.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ..atomic import atomic_path
from ..concepts import Decision
from ..evaluation.protocol import PlaceResult, PlacesReport
from ..extras import Extra, import_extra
from ..records import Outcome

__all__ = ["draw_place", "write_place_figures"]

import_extra("matplotlib", Extra.VIZ, "semantic_map.viz.places_figure").use("Agg")
plt = import_extra("matplotlib.pyplot", Extra.VIZ, "semantic_map.viz.places_figure")


def _describe(d: Decision) -> str:
    if d.outcome is Outcome.CLASSIFIED:
        return str(d.label)
    if d.outcome is Outcome.MULTIPLE:
        return "multiple: " + "/".join(d.accepted)
    return "not classified"


def place_document(result: PlaceResult, variant: str = "constrained") -> dict[str, Any]:
    """The place as a map document (the ``semantic_map.map/1`` keys ``draw_map`` reads), ``variant``'s decisions."""
    place = result.place
    members: dict[Any, list[Any]] = {}
    for obj in place.objects:
        members.setdefault(result.assignment[obj.id], []).append(obj.id)
    decisions = result.group_decisions[variant]
    pd = result.place_decisions[variant]
    return {
        "objects": [{"id": o.id, "label": o.label, "position": list(o.position), "group": result.assignment[o.id]}
                    for o in place.objects],
        "groups": [{"id": g, "objects": ids, "concept": decisions[g].label, "outcome": decisions[g].outcome.value}
                   for g, ids in members.items()],
        "places": [{"id": 0, "type": pd.label, "posterior": dict(pd.posterior), "groups": list(members)}],
        "state": {"room_polygons": [list(place.polygon_xy)] if place.polygon_xy else None},
    }  # fmt: skip


def draw_place(result: PlaceResult, path: str | os.PathLike[str]) -> None:
    """Write one place's figure (PNG, atomically)."""
    from .topdown import draw_map

    place = result.place
    labels = {o.id: o.label for o in place.objects}
    members: dict[Any, list[Any]] = {}
    for obj in place.objects:
        members.setdefault(result.assignment[obj.id], []).append(obj.id)
    fig = plt.figure(figsize=(15, 7.5))
    ax = fig.add_axes((0.05, 0.08, 0.42, 0.84))
    panel = fig.add_axes((0.60, 0.04, 0.39, 0.92))
    draw_map(ax, place_document(result))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{place.place_id} (true type: {place.place_type}, {len(place.objects)} objects)")
    panel.axis("off")
    lines = ["group: distinctiveness only | distinctiveness + constraint", ""]
    free = 0
    for g, ids in sorted(members.items(), key=lambda kv: (-len(kv[1]), str(kv[0]))):
        d = result.group_decisions["distinctiveness"][g]
        c = result.group_decisions["constrained"][g]
        if len(ids) == 1 and d.outcome is Outcome.NOT_CLASSIFIED and c.outcome is Outcome.NOT_CLASSIFIED:
            free += 1
            continue
        names = sorted(labels[i] for i in ids)
        what = ", ".join(names[:3]) + (f" +{len(names) - 3}" if len(names) > 3 else "")
        lines.append(f"{_describe(d)}  |  {_describe(c)}   ({what})")
    lines.append(f"{free} free-standing objects (not classified by either model)")
    lines.append("")
    for variant, title in (("distinctiveness", "distinctiveness only"), ("constrained", "with constraint")):
        lines.append(f"place ({title}): {_describe(result.place_decisions[variant])}")
    size = 7.5 if len(lines) < 34 else max(4.5, 7.5 * 34 / len(lines))
    panel.text(0.0, 1.0, "\n".join(lines), va="top", ha="left", family="monospace", fontsize=size,
               transform=panel.transAxes)
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def write_place_figures(report: PlacesReport, folder: str | os.PathLike[str]) -> list[Path]:
    """One PNG per place into ``folder``; returns the paths."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for result in report.results:
        path = out / f"{result.place.place_id}.png"
        draw_place(result, path)
        paths.append(path)
    return paths
