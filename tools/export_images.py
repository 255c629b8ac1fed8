"""The README's pictures of the export: the exported scene graph drawn by networkx, and the content of a
``replay --rerun`` recording rendered with matplotlib (the Rerun viewer needs a display and a GPU to take a
screenshot; this draws what the recording holds, read back with ``rerun.chunk.RrdReader``).

    semantic-map replay datasets/bags/office_kitchen.mcap --label-map vocabulary \\
        --out out/ok/map.json --graph out/ok/map.graphml --rerun out/ok/map.rrd
    .venv/bin/python tools/export_images.py out/ok/map.json out/ok/map.rrd --out docs/images

writes ``export_graph.png`` and ``rerun_recording.png`` into ``--out`` (``docs/images/apartment_map.png`` is
``make demo``'s ``apartment_map.png``, drawn at 72 dpi and shrunk with :func:`shrink`).
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import networkx as nx

from semantic_map.export import to_networkx
from semantic_map.viz.topdown import concept_colour

LAYER = {"object": 0, "group": 1, "place": 2, "building": 3}


def draw_graph(doc: dict[str, Any], out: Path) -> None:
    g = to_networkx(doc)
    # x: each node's map x (the building and places spread), y: its layer
    pos = {}
    for n, a in g.nodes(data=True):
        pos[n] = (a.get("x", 0.0) * 1.0 + (0.25 * (a["id"] % 3) if a["kind"] == "object" else 0.0),
                  3.0 * LAYER[a["kind"]] + (0.6 * ((a["id"] % 2) - 0.5) if a["kind"] == "object" else 0.0))
    xs = [p[0] for p in pos.values()]
    pos["building/0"] = ((min(xs) + max(xs)) / 2, pos["building/0"][1])
    colours, sizes = [], []
    for _, a in g.nodes(data=True):
        if a["kind"] == "object":
            group = g.nodes[f"group/{a['group']}"]
            colours.append(concept_colour(group.get("concept")))
            sizes.append(25)
        elif a["kind"] == "group":
            colours.append(concept_colour(a.get("concept")))
            sizes.append(80 + 25 * a["size"])
        elif a["kind"] == "place":
            colours.append((0.85, 0.85, 0.85))
            sizes.append(900)
        else:
            colours.append((0.6, 0.6, 0.6))
            sizes.append(1200)
    fig, ax = plt.subplots(figsize=(11, 5.5))
    hier = [(a, b) for a, b, e in g.edges(data=True) if e["kind"] != "door"]
    doors = [(a, b) for a, b, e in g.edges(data=True) if e["kind"] == "door"]
    nx.draw_networkx_edges(g, pos, edgelist=hier, ax=ax, edge_color="0.6", width=0.6, arrows=False)
    nx.draw_networkx_edges(g, pos, edgelist=doors, ax=ax, edge_color="saddlebrown", width=2.5, style="--",
                           arrows=True, arrowstyle="-")
    nx.draw_networkx_nodes(g, pos, ax=ax, node_color=colours, node_size=sizes, edgecolors="0.2", linewidths=0.5)
    labels = {n: (a["type"] if a["kind"] == "place" else "building") for n, a in g.nodes(data=True)
              if a["kind"] in ("place", "building")}
    nx.draw_networkx_labels(g, pos, labels=labels, ax=ax, font_size=9)
    for n, a in g.nodes(data=True):
        if a["kind"] == "group" and a.get("concept"):
            ax.annotate(a["concept"], pos[n], xytext=(0, 9), textcoords="offset points", ha="center", fontsize=6.5,
                        rotation=30)
    ax.set_yticks([3.0 * v for v in LAYER.values()], [f"{k}s" for k in LAYER])
    ax.tick_params(left=False, bottom=False, labelbottom=False)
    for side in ("top", "right", "bottom", "left"):
        ax.spines[side].set_visible(False)
    kinds = [a["kind"] for _, a in g.nodes(data=True)]
    ax.set_title(f"exported graph: {kinds.count('object')} objects -> {kinds.count('group')} groups -> "
                 f"{kinds.count('place')} places -> building; the door joins the two places (dashed)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def read_recording(path: Path) -> dict[str, list[dict[str, Any]]]:
    import importlib

    reader = importlib.import_module("rerun.chunk").RrdReader  # the live extra
    rows: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for chunk in reader(path).stream():
        if not chunk.entity_path.startswith("/world/") or "bag_time" not in chunk.timeline_names:
            continue
        batch = chunk.to_record_batch().to_pydict()
        for k in range(chunk.num_rows):
            rows[chunk.entity_path].append({name: col[k] for name, col in batch.items()})
    for r in rows.values():
        r.sort(key=lambda row: row["bag_time"])
    return rows


def _latest(rows: list[dict[str, Any]], t: Any) -> dict[str, Any] | None:
    before = [r for r in rows if r["bag_time"] <= t]
    return before[-1] if before else None


def draw_recording(path: Path, out: Path) -> None:
    rows = read_recording(path)
    times = [r["bag_time"] for r in rows["/world/robot/pose"]]
    picks = [times[len(times) // 4], times[(2 * len(times)) // 3], times[-1]]
    final = rows["/world/places"][-1]["LineStrips3D:strips"]
    xs = [p[0] for strip in final for p in strip]
    ys = [p[1] for strip in final for p in strip]
    fig = plt.figure(figsize=(15, 5.6))
    for k, t in enumerate(picks):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        objects = _latest(rows["/world/objects"], t)
        if objects:
            for c, h, col in zip(objects["Boxes3D:centers"], objects["Boxes3D:half_sizes"], objects["Boxes3D:colors"],
                                 strict=True):
                rgb = ((col >> 24) & 255, (col >> 16) & 255, (col >> 8) & 255)
                ax.bar3d(c[0] - h[0], c[1] - h[1], c[2] - h[2], 2 * h[0], 2 * h[1], 2 * h[2],
                         color=[v / 255 for v in rgb], alpha=0.8, shade=True)
        for entity, colour, width in (("/world/places", "0.35", 1.2), ("/world/groups", None, 1.0)):
            row = _latest(rows[entity], t)
            if not row:
                continue
            for strip, label, col in zip(row["LineStrips3D:strips"], row["LineStrips3D:labels"],
                                         row["LineStrips3D:colors"], strict=True):
                strip_rgb = [((col >> s) & 255) / 255 for s in (24, 16, 8)]
                ax.plot([p[0] for p in strip], [p[1] for p in strip], [p[2] for p in strip],
                        color=colour or strip_rgb, linewidth=width)
                if entity == "/world/places":
                    top = max(strip, key=lambda p: p[1])
                    ax.text(top[0], top[1], 1.6, label, fontsize=7, color="0.1")
        path_row = _latest(rows["/world/robot/path"], t)
        if path_row:
            strip = path_row["LineStrips3D:strips"][0]
            ax.plot([p[0] for p in strip], [p[1] for p in strip], [p[2] for p in strip], color="black", alpha=0.5)
        pose = _latest(rows["/world/robot/pose"], t)
        if pose:
            p = pose["Points3D:positions"][0]
            ax.scatter([p[0]], [p[1]], [p[2]], color="black", s=40)
        dets = _latest(rows["/world/detections"], t)
        if dets:
            q = dets["Points3D:positions"]
            ax.scatter([v[0] for v in q], [v[1] for v in q], [v[2] for v in q], color=(0.9, 0.25, 0.1), s=10)
        n = len(objects["Boxes3D:centers"]) if objects else 0
        elapsed = (t - times[0]).total_seconds()
        ax.set_title(f"bag time +{elapsed:.0f} s: {n} objects", fontsize=10)
        ax.set_xlim(min(xs), max(xs))
        ax.set_ylim(min(ys), max(ys))
        ax.set_zlim(0, 2)
        ax.view_init(elev=55, azim=-60)
        ax.set_box_aspect((max(xs) - min(xs), max(ys) - min(ys), 2))
        ax.tick_params(labelsize=6)
    fig.suptitle("replay --rerun recording, read back from the .rrd and drawn with matplotlib: objects (boxes "
                 "by group concept), group hulls, rooms with type and posterior, robot path, pose and "
                 "detections", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=80)
    plt.close(fig)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("map", type=Path)
    p.add_argument("rrd", type=Path)
    p.add_argument("--out", type=Path, default=Path("docs/images"))
    args = p.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    draw_graph(json.loads(args.map.read_text()), args.out / "export_graph.png")
    draw_recording(args.rrd, args.out / "rerun_recording.png")
    for name in ("export_graph.png", "rerun_recording.png"):  # 256-colour PNGs: a few tens of KB each
        shrink(args.out / name)


def shrink(path: Path) -> None:
    from PIL import Image

    Image.open(path).convert("RGB").quantize(colors=256, method=Image.Quantize.FASTOCTREE).save(path, optimize=True)


if __name__ == "__main__":
    main()
