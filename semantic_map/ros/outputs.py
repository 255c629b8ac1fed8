"""The files a replay writes: the JSON map, the MarkerArray bag and the top-down PNG.

One writer for ``semantic-map replay`` and for each bag of ``semantic-map replay-batch``, so both write the
same bytes for the same bag: the map document carries the frame the replay used, JSON with ``indent=1``, the
marker bag is stamped at the trajectory's last pose and the figure is titled with the bag's name and counts.
Each file is written atomically.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from ..mapping import SemanticMap
from .replay import map_document
from .summary import ReplayStats

__all__ = ["ReplayOutputs", "bag_stem", "default_outputs", "write_replay_outputs"]


@dataclass(frozen=True)
class ReplayOutputs:
    """Where each output goes; None leaves that file out."""

    map_json: Path | None = None
    markers: Path | None = None
    png: Path | None = None
    graph: Path | None = None  # the map as a graph (semantic_map.export), in graph_format or by its name
    graph_format: str | None = field(default=None, kw_only=True)

    def paths(self) -> list[Path]:
        return [p for p in (self.map_json, self.markers, self.png, self.graph) if p is not None]


def bag_stem(bag: Path) -> str:
    """The name outputs are named after: a bag file's stem, a ROS 2 bag folder's name."""
    return bag.stem if bag.is_file() else bag.name


_GRAPH_SUFFIX = {"spark-dsg": ".dsg.json", "graphml": ".graphml", "node-link": ".json"}


def default_outputs(
    bag: Path, folder: Path = Path(), *, markers: bool = True, png: bool = True, graph: str | None = None
) -> ReplayOutputs:
    """``<stem>_map.json``, ``<stem>_markers.mcap`` and ``<stem>_map.png`` in ``folder``; with ``graph`` (a
    format of semantic_map.export) also ``<stem>_graph.dsg.json`` / ``.graphml`` / ``.json``."""
    stem = bag_stem(bag)
    return ReplayOutputs(
        folder / f"{stem}_map.json",
        folder / f"{stem}_markers.mcap" if markers else None,
        folder / f"{stem}_map.png" if png else None,
        folder / f"{stem}_graph{_GRAPH_SUFFIX[graph]}" if graph else None,
        graph_format=graph,
    )


def write_replay_outputs(bag: Path, smap: SemanticMap, stats: ReplayStats, outputs: ReplayOutputs) -> list[Path]:
    """Write the outputs of replaying ``bag`` into ``smap`` (``stats`` from the same replay); the paths written."""
    doc = map_document(smap)
    doc["frame"] = stats.map_frame
    if outputs.map_json is not None:
        from ..atomic import atomic_write_text

        atomic_write_text(outputs.map_json, json.dumps(doc, indent=1, sort_keys=False) + "\n")
    if outputs.markers is not None:
        from .markers import write_marker_bag

        traj = doc.get("trajectory") or []
        stamp_ns = round(traj[-1][0] * 1e9) if traj else 0
        write_marker_bag(outputs.markers, doc, stamp_ns)
    if outputs.png is not None:
        from ..viz.topdown import write_topdown_png

        write_topdown_png(doc, outputs.png, title=f"{bag.name}: {stats.objects} objects, {stats.groups} groups")
    if outputs.graph is not None:
        from ..export import write_graph

        write_graph(doc, outputs.graph, outputs.graph_format)
    return outputs.paths()
