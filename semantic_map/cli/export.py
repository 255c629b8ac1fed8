"""``semantic-map export MAP.json --format spark-dsg|graphml|node-link --out FILE``: the map as a scene graph."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

__all__ = ["add_graph_options", "add_rerun_option", "graph_outputs", "live_logger", "register", "run_export"]

_DESCRIPTION = """\
Export a map file (semantic_map.map/1 or /2, as `replay --out` writes it) as a graph: objects -> functional groups
-> places -> the building, and doors between places. Formats: spark-dsg (Hydra's scene-graph JSON, loads with
spark_dsg.DynamicSceneGraph.load; needs the graph extra), graphml and node-link (networkx: read_graphml,
node_link_graph(..., edges="edges")). Without --format the format follows the name of --out:
.dsg.json spark-dsg, .graphml graphml, .json node-link."""

FORMATS = ("spark-dsg", "graphml", "node-link")


def add_graph_options(p: argparse.ArgumentParser) -> None:
    """``--graph FILE`` and ``--graph-format`` of ``replay``."""
    p.add_argument("--graph", metavar="FILE", type=Path,
                   help="also write the map as a graph here (.dsg.json spark-dsg, .graphml, .json node-link)")
    p.add_argument("--graph-format", choices=FORMATS, help="the --graph format (default: from its name)")


def graph_outputs(args: argparse.Namespace) -> tuple[Path | None, str | None]:
    """(path, format) of ``--graph``, checked before a replay starts (a bad name, a missing extra)."""
    if args.graph is None:
        return None, None
    from ..export import GraphFormat, graph_format_of
    from ..extras import Extra, require

    fmt = graph_format_of(args.graph, args.graph_format)
    if fmt is GraphFormat.SPARK_DSG:
        require("--graph in spark-dsg format", Extra.GRAPH)
    return args.graph, fmt.value


def add_rerun_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--rerun", nargs="?", const="", metavar="OUT.rrd",
                   help="log the map as it grows on the bag's timeline: into a Rerun recording OUT.rrd, or "
                        "without a file into a spawned Rerun viewer (needs the live extra)")  # fmt: skip


def live_logger(args: argparse.Namespace, feature: str) -> Any:
    """A :class:`~semantic_map.export.live.RerunMapLogger` for ``--rerun`` (None without it)."""
    if args.rerun is None:
        return None
    from ..export.live import RerunMapLogger

    return RerunMapLogger(Path(args.rerun) if args.rerun else None, spawn=not args.rerun, feature=feature)


def register(top: Any, groups: dict[str, Any]) -> None:
    del groups
    p = top.add_parser("export", help="export a map file as a scene graph (spark-dsg, graphml, node-link)",
                       description=_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    p.add_argument("map", type=Path, metavar="MAP.json", help="a map file (replay --out)")
    p.add_argument("--format", choices=FORMATS, help="the format (default: from the name of --out)")
    p.add_argument("--out", type=Path, required=True, metavar="FILE", help="the file to write")
    p.set_defaults(func=run_export)


def run_export(args: argparse.Namespace) -> int:
    from ..errors import DataFormatError
    from ..export import graph_format_of, to_networkx, write_graph
    from ..jsonio import load_json_file
    from ..mapping.serialization import READABLE_FORMATS

    fmt = graph_format_of(args.out, args.format)  # a bad name fails before the map is read
    doc = load_json_file(args.map, what="map file")
    if not isinstance(doc, dict) or doc.get("format") not in READABLE_FORMATS:
        found = doc.get("format") if isinstance(doc, dict) else type(doc).__name__
        raise DataFormatError(str(args.map), "format", f"expected one of {list(READABLE_FORMATS)!r}, got {found!r}")
    write_graph(doc, args.out, fmt)
    g = to_networkx(doc)
    kinds = [a["kind"] for _, a in g.nodes(data=True)]
    sys.stdout.write(
        f"wrote {args.out} ({fmt.value}): {kinds.count('object')} objects, {kinds.count('group')} groups, "
        f"{kinds.count('place')} places, 1 building; {g.number_of_edges()} edges\n"
    )
    return 0
