"""A tabletop interpretation as a graph: objects with noun and adjective beliefs, decided relations as edges."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import networkx as nx

from semantic_map.export import interpretation_to_networkx
from semantic_map.export.writers import graphml_ready, node_link_text
from semantic_map.web.interpret import ObjectReading, RelationReading


def _interpretation() -> SimpleNamespace:
    nouns = {"cup": 0.7, "box": 0.2, "ball": 0.1}
    objects = (
        ObjectReading(1, "cup", nouns, ("hollow", "light"), (0.8, 0.6)),
        ObjectReading(2, "box", {"cup": 0.1, "box": 0.85, "ball": 0.05}, ("hollow", "heavy"), (0.55, 0.9)),
    )
    rel = (
        RelationReading(1, 2, "vertical", "on", 0.9, {"on": 0.9, "below": 0.05, "neither": 0.05}),
        RelationReading(1, 2, "lateral", "left", 0.6, {"left": 0.6, "right": 0.1, "neither": 0.3}),
        RelationReading(1, 2, "depth", "neither", 0.7, {"front": 0.2, "behind": 0.1, "neither": 0.7}),
    )
    return SimpleNamespace(objects=objects, relations=rel, converged=True, iterations=12, use_web=True)


def test_objects_and_decided_relations(tmp_path: Path) -> None:
    g = interpretation_to_networkx(_interpretation())
    assert sorted(g.nodes) == ["object/1", "object/2"]
    cup = g.nodes["object/1"]
    assert (cup["noun"], cup["noun_belief"], cup["adjectives"]) == ("cup", 0.7, ("hollow", "light"))
    edges = sorted((a, b, e["relation"], e["belief"]) for a, b, e in g.edges(data=True))
    assert edges == [("object/1", "object/2", "left", 0.6), ("object/1", "object/2", "on", 0.9)]  # no "neither"
    (tmp_path / "s.graphml").write_bytes(b"")
    nx.write_graphml(graphml_ready(g), tmp_path / "s.graphml")
    back = nx.read_graphml(tmp_path / "s.graphml", force_multigraph=True)
    assert back.number_of_edges() == 2
    assert json.loads(back.nodes["object/2"]["noun_beliefs"])["box"] == 0.85
    nl = nx.node_link_graph(json.loads(node_link_text(g)), edges="edges")
    assert nl.number_of_edges() == 2 and nl.nodes["object/2"]["adjective_beliefs"] == [0.55, 0.9]
