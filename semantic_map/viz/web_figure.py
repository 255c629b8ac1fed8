"""PNG of a scene's concept web: the objects (top-down), their active concepts, and the relation edges.

The view is the robot's: left of the figure is the robot's left (+y), up is away from the robot (+x);
stacked objects are lifted in the drawing by their height so that both stay visible. Each object node
carries its short-term web — noun with belief and the five active adjectives —; each decided relation is
an arrow "a REL b" labelled with its belief (vertical red, lateral blue, depth green). Objects found by a
query are ringed.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

from ..atomic import atomic_path

__all__ = ["draw_scene_web"]

AXIS_COLOUR = {"vertical": "#c0392b", "lateral": "#2e6db4", "depth": "#2e8b57"}
NOUN_COLOUR = {
    "box": "#e9c46a",
    "ball": "#f4a261",
    "cylinder": "#8ab17d",
    "cup": "#2a9d8f",
    "plate": "#b8b8d1",
    "tool": "#e76f51",
}


def draw_scene_web(
    interpretation: Any,
    positions_xyz: Mapping[int, Sequence[float]],
    path: str | os.PathLike[str],
    answer: Any | None = None,
    title: str = "",
    axes: Sequence[str] = ("vertical", "lateral", "depth"),
    min_belief: float = 0.5,
) -> None:
    """Write the figure of ``interpretation`` (a :class:`semantic_map.web.interpret.SceneInterpretation`).

    ``positions_xyz`` maps object id -> robot-frame position (metres); ``answer`` (a
    :class:`semantic_map.web.queries.QueryAnswer`) rings the objects found; relations below ``min_belief``
    and axes not in ``axes`` are not drawn.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xyz = {oid: [float(v) for v in positions_xyz[oid]] for oid in interpretation.object_ids}
    floor = min(p[2] for p in xyz.values())
    pos = {oid: (-y, x + 1.5 * (z - floor)) for oid, (x, y, z) in xyz.items()}
    fig, ax = plt.subplots(figsize=(9, 7), dpi=100)
    found = set(answer.objects) if answer is not None else set()
    for r in interpretation.relations:
        if r.axis not in axes or r.value == "neither" or r.belief < min_belief:
            continue
        a, b = pos[r.first], pos[r.second]
        ax.annotate(
            "",
            xy=b,
            xytext=a,
            arrowprops={
                "arrowstyle": "-|>",
                "color": AXIS_COLOUR[r.axis],
                "lw": 2.2 if r.axis == "vertical" else 1.0,
                "alpha": 0.8,
                "shrinkA": 18,
                "shrinkB": 18,
                "connectionstyle": "arc3,rad=0.12",
            },
        )
        mx, my = (a[0] + b[0]) / 2, (a[1] + b[1]) / 2
        ax.text(
            mx,
            my,
            f"{r.value.replace('_', ' ')} {r.belief:.2f}",
            color=AXIS_COLOUR[r.axis],
            fontsize=7,
            ha="center",
            va="center",
            bbox={"fc": "white", "ec": "none", "alpha": 0.7, "pad": 0.5},
        )
    for o in interpretation.objects:
        px, py = pos[o.id]
        ring = "#d62828" if o.id in found else "#333333"
        ax.scatter(
            [px],
            [py],
            s=900,
            c=NOUN_COLOUR.get(o.noun, "#cccccc"),
            edgecolors=ring,
            linewidths=4.0 if o.id in found else 1.0,
            zorder=3,
        )
        ax.text(px, py, str(o.id), ha="center", va="center", fontsize=9, weight="bold", zorder=4)
        concepts = f"{o.noun} {o.noun_beliefs[o.noun]:.2f}\n" + " ".join(o.adjectives)
        if o.applied:
            concepts += "\n" + " ".join(v for v in o.verbs if v in o.applied)
        ax.text(px, py - 0.035, concepts, ha="center", va="top", fontsize=7, zorder=4)
    xs = [p[0] for p in pos.values()]
    ys = [p[1] for p in pos.values()]
    pad = 0.12
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad - 0.05, max(ys) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("robot's left  <-   -y (m)   ->  robot's right")
    ax.set_ylabel("x (m): away from the robot")
    heading = title or ("scene web" + ("" if interpretation.use_web else " (prototypes only)"))
    if answer is not None:
        heading += f"\nanswer: {', '.join(map(str, answer.objects)) or 'no such object'}"
    ax.set_title(heading, fontsize=10)
    handles = [plt.Line2D([0], [0], color=c, lw=2, label=a) for a, c in AXIS_COLOUR.items() if a in axes]
    ax.legend(handles=handles, loc="lower right", fontsize=8)
    fig.tight_layout()
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
