"""The map as a graph: every map object, group and place a node (+ the building), their edges and the
door between the example bag's two rooms, in all three formats, each read back by its own library."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import networkx as nx
import pytest
from conftest import run_cli

from semantic_map import SemanticMap
from semantic_map.errors import InputError
from semantic_map.export import GraphFormat, graph_format_of, to_networkx, write_graph


def expected_counts(doc: dict[str, Any]) -> dict[str, int]:
    """Counted from the map document alone: nodes per kind, hierarchy edges and door pairs."""
    crossings = doc["state"]["segmentation"]["crossings"]
    door_pairs = {(min(a, b), max(a, b)) for _, _, a, b in crossings if a != b}
    return {
        "objects": len(doc["objects"]), "groups": len(doc["groups"]), "places": len(doc["places"]),
        "in_group": sum(o["group"] is not None for o in doc["objects"]),
        "in_place": sum(g["place"] is not None for g in doc["groups"]),
        "door": len(door_pairs),
    }  # fmt: skip


def counts_of(g: nx.DiGraph) -> dict[str, int]:
    kinds = [a["kind"] for _, a in g.nodes(data=True)]
    edges = [e["kind"] for *_, e in g.edges(data=True)]
    return {
        "objects": kinds.count("object"), "groups": kinds.count("group"), "places": kinds.count("place"),
        "in_group": edges.count("in_group"), "in_place": edges.count("in_place"), "door": edges.count("door"),
    }  # fmt: skip


def total(c: dict[str, int]) -> tuple[int, int]:
    nodes = c["objects"] + c["groups"] + c["places"] + 1
    return nodes, c["in_group"] + c["in_place"] + c["places"] + c["door"]


def test_example_map_graph_has_every_record_and_edge(example_replay: dict[str, Any]) -> None:
    doc = example_replay["doc"]
    want = expected_counts(doc)
    assert want["door"] == 1 and want["places"] == 2  # the walk crosses the one door from office to kitchen
    g = to_networkx(doc)
    assert counts_of(g) == want
    assert (g.number_of_nodes(), g.number_of_edges()) == total(want)
    for o in doc["objects"]:
        assert g.has_edge(f"object/{o['id']}", f"group/{o['group']}")
    for p in doc["places"]:
        assert g.nodes[f"place/{p['id']}"]["type"] == (p["type"] or "unknown")
        assert g.has_edge(f"place/{p['id']}", "building/0")


def test_semantic_map_method_matches_the_document(example_replay: dict[str, Any]) -> None:
    smap = SemanticMap.from_json((example_replay["dir"] / "map.json").read_text())
    a, b = smap.to_networkx(), to_networkx(example_replay["doc"])
    assert sorted(a.nodes) == sorted(b.nodes) and sorted(a.edges) == sorted(b.edges)


def test_graphml_written_by_replay_loads_with_networkx(example_replay: dict[str, Any]) -> None:
    doc = example_replay["doc"]
    h = nx.read_graphml(example_replay["dir"] / "map.graphml")
    assert counts_of(h) == expected_counts(doc)
    group = doc["groups"][0]
    node = h.nodes[f"group/{group['id']}"]
    assert json.loads(node["posterior"]) == pytest.approx(group["posterior"])  # dicts as JSON text
    assert node["outcome"] == group["outcome"]
    assert json.loads(h.nodes[f"object/{doc['objects'][0]['id']}"]["position"]) == doc["objects"][0]["position"]


def test_node_link_loads_with_networkx(example_replay: dict[str, Any], tmp_path: Path) -> None:
    doc = example_replay["doc"]
    assert write_graph(doc, tmp_path / "g.json") is GraphFormat.NODE_LINK
    h = nx.node_link_graph(json.loads((tmp_path / "g.json").read_text()), edges="edges")
    assert counts_of(h) == expected_counts(doc)
    assert (h.number_of_nodes(), h.number_of_edges()) == total(expected_counts(doc))


def test_spark_dsg_loads_with_spark_dsg(example_replay: dict[str, Any], tmp_path: Path) -> None:
    dsg = pytest.importorskip("spark_dsg")
    doc = example_replay["doc"]
    want = expected_counts(doc)
    path = tmp_path / "map.dsg.json"
    res = run_cli("export", str(example_replay["dir"] / "map.json"), "--format", "spark-dsg", "--out", str(path))
    assert res.returncode == 0, res.stderr
    G = dsg.DynamicSceneGraph.load(str(path))
    assert (G.num_nodes(), G.num_edges()) == total(want)
    layers = {name: G.get_layer(name) for name in ("OBJECTS", "GROUPS", "ROOMS", "BUILDINGS")}
    assert [layers[n].num_nodes() for n in layers] == [want["objects"], want["groups"], want["places"], 1]
    assert layers["ROOMS"].num_edges() == want["door"]
    objects = G.get_labelspace("OBJECTS")
    for o in doc["objects"][:5]:
        node = G.get_node(dsg.NodeSymbol("O", o["id"]))
        assert node.attributes.name == o["label"]
        assert objects.get_category(node.attributes.semantic_label) == o["label"]
        assert list(node.attributes.position) == pytest.approx(o["position"])
    for p in doc["places"]:
        room = G.get_node(dsg.NodeSymbol("R", p["id"])).attributes
        assert room.name == (p["type"] or "unknown")
        assert room.semantic_class_probabilities == pytest.approx(p["posterior"])
    g0 = doc["groups"][0]
    assert G.get_node(dsg.NodeSymbol("G", g0["id"])).attributes.metadata.get()["outcome"] == g0["outcome"]


def _two_room_map() -> SemanticMap:
    smap = SemanticMap(room_polygons=[[(0, 0), (4, 0), (4, 4), (0, 4)], [(4, 0), (8, 0), (8, 4), (4, 4)]])
    for label, xy in (("desk", (1, 1)), ("monitor", (1.2, 1.1)), ("keyboard", (1.1, 0.8)), ("fridge", (6, 2))):
        smap.add(__import__("semantic_map").Detection(label, (*xy, 0.7), 0.9, 1.0))
    smap.add(__import__("semantic_map").Detection("door", (4.0, 2.0, 1.0), 0.9, 1.0))
    return smap


def test_room_polygons_give_outlines_and_the_door_between_them() -> None:
    g = _two_room_map().to_networkx()
    assert g.nodes["place/0"]["polygon"] == [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
    assert g.nodes["place/1"]["polygon_source"] == "room"
    doors = [(a, b, e) for a, b, e in g.edges(data=True) if e["kind"] == "door"]
    assert [(a, b, e["doors"]) for a, b, e in doors] == [("place/0", "place/1", (0,))]


def test_a_known_box_is_exported() -> None:
    doc = json.loads(_two_room_map().to_json())
    doc["objects"][0]["box"] = {"size_m": [1.0, 0.5, 0.8], "quat_xyzw": [0.0, 0.0, 0.6, 0.8]}
    doc["objects"][1]["box"] = None
    x, y, z = doc["objects"][0]["position"]
    g = to_networkx(doc)
    assert g.nodes["object/0"]["box"] == {"center": [x, y, z], "size_m": [1.0, 0.5, 0.8],
                                          "quat_xyzw": [0.0, 0.0, 0.6, 0.8]}  # fmt: skip
    assert "box" not in g.nodes["object/1"]


def test_boxes_fused_by_the_map_reach_the_graph() -> None:
    from semantic_map import Box3D, Detection

    smap = SemanticMap()
    for k in range(3):
        box = Box3D(center_xyz=(1.0, 2.0, 0.4), size_xyz_m=(0.5 + 0.01 * k, 0.5, 0.8))
        smap.add(Detection(label="chair", position=(1.0, 2.0, 0.4), score=0.9, stamp=float(k), box=box))
    (node,) = [a for _, a in smap.to_networkx().nodes(data=True) if a["kind"] == "object"]
    assert node["box"]["center"] == list(smap.objects[0].position)
    assert node["box"]["size_m"] == pytest.approx([0.51, 0.5, 0.8])


def test_format_from_the_name_and_bad_names() -> None:
    assert graph_format_of("a/map.dsg.json") is GraphFormat.SPARK_DSG
    assert graph_format_of("map.GraphML") is GraphFormat.GRAPHML
    assert graph_format_of("map.json") is GraphFormat.NODE_LINK
    with pytest.raises(InputError, match=r"cannot tell the graph format of 'map\.txt'"):
        graph_format_of("map.txt")
    with pytest.raises(InputError, match=r"a spark-dsg file must end in \.json"):
        graph_format_of("map.dsg", "spark-dsg")


def test_cli_export_every_format_and_bad_input(tmp_path: Path) -> None:
    src = tmp_path / "tiny.json"
    smap = _two_room_map()
    src.write_text(smap.to_json())
    for fmt, name in (("graphml", "g.graphml"), ("node-link", "g.json")):
        res = run_cli("export", str(src), "--format", fmt, "--out", str(tmp_path / name))
        assert res.returncode == 0, res.stderr
        assert "4 objects" in res.stdout and "2 places" in res.stdout
    assert nx.read_graphml(tmp_path / "g.graphml").number_of_nodes() == 4 + len(smap.groups) + 2 + 1
    (tmp_path / "bad.json").write_text('{"format": "something/1"}')
    res = run_cli("export", str(tmp_path / "bad.json"), "--out", str(tmp_path / "x.graphml"))
    assert res.returncode == 2
    assert res.stderr.strip().splitlines() == [
        f"error: {tmp_path / 'bad.json'}: field 'format': expected one of "
        "['semantic_map.map/1', 'semantic_map.map/2'], "
        "got 'something/1'"
    ]
    res = run_cli("export", str(src), "--out", str(tmp_path / "x.txt"))
    assert res.returncode == 2 and res.stderr.startswith("error: cannot tell the graph format")


def test_missing_graph_extra_is_one_line(tmp_path: Path) -> None:
    src = tmp_path / "tiny.json"
    src.write_text(_two_room_map().to_json())
    res = run_cli("export", str(src), "--format", "spark-dsg", "--out", str(tmp_path / "g.dsg.json"),
                  prelude="import sys; sys.modules['spark_dsg'] = None")  # fmt: skip
    assert res.returncode == 2
    assert res.stderr.splitlines() == [
        "error: 'export --format spark-dsg' needs the graph extra: pip install 'semantic-map[graph]'"
    ]
    assert not (tmp_path / "g.dsg.json").exists()


def test_missing_extra_in_process(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from semantic_map.export import MissingExtraError, to_spark_dsg

    monkeypatch.setitem(sys.modules, "spark_dsg", None)  # import spark_dsg now raises ImportError
    with pytest.raises(MissingExtraError, match=r"needs the graph extra: pip install 'semantic-map\[graph\]'"):
        to_spark_dsg(json.loads(_two_room_map().to_json()))


def test_replay_outputs_write_the_graph_beside_the_map(tmp_path: Path) -> None:
    from semantic_map.fleet.tasks import OutputSpec, render_outputs
    from semantic_map.ros import ReplayStats
    from semantic_map.ros.outputs import default_outputs, write_replay_outputs

    smap = _two_room_map()
    bag = tmp_path / "walk.mcap"
    bag.write_bytes(b"")  # outputs are named after a bag file's stem
    outs = default_outputs(bag, tmp_path, markers=False, png=False, graph="graphml")
    written = write_replay_outputs(bag, smap, ReplayStats(), outs)
    assert [p.name for p in written] == ["walk_map.json", "walk_graph.graphml"]
    assert nx.read_graphml(tmp_path / "walk_graph.graphml").number_of_nodes() == 4 + len(smap.groups) + 2 + 1
    files = render_outputs(bag, smap, ReplayStats(), OutputSpec(png=False, graph="node-link"))
    assert sorted(files) == ["walk_graph.json", "walk_map.json"]  # what replay-batch --graph writes per bag
    assert len(json.loads(files["walk_graph.json"])["edges"]) == 4 + len(smap.groups) + 2 + 1
