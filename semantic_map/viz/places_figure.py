"""Top-down figures of evaluated places, like Fig. 3/4 of seed 001.

Each predicted group has a colour and a number; the panel on the right gives every group's concept under
both models (distinctiveness only, constrained) and the place type each model infers.
"""

from __future__ import annotations

import os
from pathlib import Path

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


def draw_place(result: PlaceResult, path: str | os.PathLike[str]) -> None:
    """Write one place's figure (PNG, atomically)."""
    place = result.place
    groups = sorted(set(result.assignment.values()))
    number = {g: k + 1 for k, g in enumerate(groups)}
    cmap = plt.get_cmap("tab20")
    fig, (ax, panel) = plt.subplots(1, 2, figsize=(13, 6.5), gridspec_kw={"width_ratios": [1.25, 1]})
    if place.polygon_xy:
        xs = [p[0] for p in place.polygon_xy] + [place.polygon_xy[0][0]]
        ys = [p[1] for p in place.polygon_xy] + [place.polygon_xy[0][1]]
        ax.plot(xs, ys, color="0.3", lw=1.5)
    by_group: dict[int, list[tuple[float, float, str]]] = {}
    for obj in place.objects:
        by_group.setdefault(result.assignment[obj.id], []).append((obj.position[0], obj.position[1], obj.label))
    for g, pts in by_group.items():
        colour = cmap((number[g] - 1) % 20)
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=36, color=colour, edgecolor="k", lw=0.4, zorder=3)
        for x, y, label in pts:
            ax.annotate(label, (x, y), fontsize=5.5, xytext=(2, 2), textcoords="offset points", color="0.25")
        cx = sum(p[0] for p in pts) / len(pts)
        cy = sum(p[1] for p in pts) / len(pts)
        ax.text(cx, cy, f"({number[g]})", fontsize=9, weight="bold", color=colour, ha="center", va="bottom",
                bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": colour, "alpha": 0.8}, zorder=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{place.place_id} (true type: {place.place_type}, {len(place.objects)} objects)")
    ax.grid(alpha=0.2)
    panel.axis("off")
    lines = ["group: distinctiveness only | distinctiveness + constraint", ""]
    for g in groups:
        d = result.group_decisions["distinctiveness"][g]
        c = result.group_decisions["constrained"][g]
        lines.append(f"({number[g]}) {_describe(d)}  |  {_describe(c)}")
    lines.append("")
    for variant, title in (("distinctiveness", "distinctiveness only"), ("constrained", "with constraint")):
        lines.append(f"place ({title}): {_describe(result.place_decisions[variant])}")
    size = 8 if len(lines) < 34 else max(4.5, 8 * 34 / len(lines))
    panel.text(0.0, 1.0, "\n".join(lines), va="top", ha="left", family="monospace", fontsize=size,
               transform=panel.transAxes)
    fig.tight_layout()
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
