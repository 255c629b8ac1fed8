"""Writers of the exported map: GraphML, node-link JSON (networkx) and Spark-DSG JSON, each atomic.

GraphML holds only scalar attributes, so :func:`graphml_ready` rewrites each attribute that is a dict, list
or tuple (``position``, ``posterior``, ``polygon``, ``box`` ...) as its JSON text under the same key
(``json.loads`` reads it back) and leaves out attributes that are None (GraphML has no null); numbers,
strings and booleans stay as they are. Node-link JSON keeps every attribute as JSON (tuples as lists).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..atomic import atomic_path, atomic_write_bytes, atomic_write_text
from ..errors import InputError

if TYPE_CHECKING:
    import networkx as nx

    from ..mapping import SemanticMap

__all__ = ["GraphFormat", "graph_format_of", "graphml_ready", "node_link_text", "write_graph"]


class GraphFormat(StrEnum):
    """The export formats."""

    SPARK_DSG = "spark-dsg"  # Hydra's scene-graph JSON (spark_dsg.DynamicSceneGraph.save)
    GRAPHML = "graphml"  # networkx.write_graphml
    NODE_LINK = "node-link"  # networkx.node_link_data as JSON


_SUFFIXES = ((".dsg.json", GraphFormat.SPARK_DSG), (".graphml", GraphFormat.GRAPHML), (".json", GraphFormat.NODE_LINK))


def graph_format_of(path: str | os.PathLike[str], given: str | GraphFormat | None = None) -> GraphFormat:
    """``given`` if set, else the format of the file name: ``.dsg.json`` Spark-DSG, ``.graphml`` GraphML,
    ``.json`` node-link. A Spark-DSG file must end in ``.json`` (its loader picks the encoding by name)."""
    name = Path(path).name.lower()
    if given is not None:
        try:
            form = GraphFormat(given)
        except ValueError:
            choices = ", ".join(f.value for f in GraphFormat)
            raise InputError(f"unknown graph format {given!r}; choose one of {choices}") from None
        if form is GraphFormat.SPARK_DSG and not name.endswith(".json"):
            raise InputError(
                f"a spark-dsg file must end in .json (spark_dsg.DynamicSceneGraph.load reads JSON by its name), "
                f"got {str(path)!r}; name it e.g. map.dsg.json"
            )
        return form
    for suffix, fmt in _SUFFIXES:
        if name.endswith(suffix):
            return fmt
    raise InputError(
        f"cannot tell the graph format of {str(path)!r} from its name; name it .dsg.json (spark-dsg), "
        ".graphml or .json (node-link), or give the format"
    )


def _scalar(value: Any) -> Any:
    if isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, Mapping):
        return json.dumps(dict(value), sort_keys=True)
    if isinstance(value, list | tuple):
        return json.dumps(list(value))
    return str(value)


def graphml_ready(g: nx.Graph) -> nx.Graph:
    """A copy of ``g`` with scalar attributes only (module docstring)."""
    out = g.__class__()
    out.graph.update({k: _scalar(v) for k, v in g.graph.items() if v is not None})
    for n, attrs in g.nodes(data=True):
        out.add_node(n, **{k: _scalar(v) for k, v in attrs.items() if v is not None})
    if g.is_multigraph():
        for a, b, key, attrs in g.edges(keys=True, data=True):
            out.add_edge(a, b, key=key, **{k: _scalar(v) for k, v in attrs.items() if v is not None})
        return out
    for a, b, attrs in g.edges(data=True):
        out.add_edge(a, b, **{k: _scalar(v) for k, v in attrs.items() if v is not None})
    return out


def node_link_text(g: nx.Graph) -> str:
    import networkx as nx

    return json.dumps(nx.node_link_data(g, edges="edges"), indent=1, allow_nan=True) + "\n"


def write_graph(
    source: SemanticMap | Mapping[str, Any], path: str | os.PathLike[str], fmt: str | GraphFormat | None = None
) -> GraphFormat:
    """Export the map ``source`` (a SemanticMap or its JSON document) to ``path`` in ``fmt`` (default: from
    the file name, see :func:`graph_format_of`), atomically; returns the format written."""
    from .graph import to_networkx

    form = graph_format_of(path, fmt)
    if form is GraphFormat.SPARK_DSG:
        import tempfile

        from .spark import to_spark_dsg

        dsg = to_spark_dsg(source)
        with tempfile.TemporaryDirectory() as tmp:  # spark-dsg picks its encoding from the name: end in .json
            saved = Path(tmp) / "graph.json"
            dsg.save(str(saved), include_mesh=False)
            atomic_write_bytes(path, saved.read_bytes())
        return form
    g = to_networkx(source)
    if form is GraphFormat.GRAPHML:
        import networkx as nx

        with atomic_path(path, suffix=".graphml") as tmp:
            nx.write_graphml(graphml_ready(g), tmp)
    else:
        atomic_write_text(path, node_link_text(g))
    return form
