"""Marker export and the shared region geometry; the optical-frame convention of the simulated camera."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from ros_fixtures import toy_bundle

from semantic_map.ros import map_document, replay
from semantic_map.ros.markers import MARKER_TOPIC, build_marker_array, write_marker_bag
from semantic_map.ros.msgdefs import MARKER_ARRAY, shipped_typestore
from semantic_map.ros.reader import BagReader
from semantic_map.sim.walk import CameraModel, camera_transform
from semantic_map.viz.topdown import concept_colour, region_polygon

pts = st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=1, max_size=12)


def inside_or_on(poly, p, eps=1e-9):
    """Convex polygon (ccw): every edge has p on its left."""
    n = len(poly)
    return all((poly[(k + 1) % n][0] - poly[k][0]) * (p[1] - poly[k][1])
               - (poly[(k + 1) % n][1] - poly[k][1]) * (p[0] - poly[k][0]) >= -eps for k in range(n))  # fmt: skip


@settings(max_examples=40, deadline=None)
@given(pts)
def test_region_holds_every_point_with_its_margin(points):
    poly = region_polygon(points, margin_m=0.3, arc_points=16)
    assert len(poly) >= 3
    for x, y in points:
        # the point and its margin disc (inscribed 16-gon radius) lie inside
        r = 0.3 * math.cos(math.pi / 16)
        for k in range(8):
            assert inside_or_on(poly, (x + r * math.cos(k), y + r * math.sin(k)), eps=1e-6)


def test_concept_colours_are_fixed_and_distinct():
    assert concept_colour("work-space") != concept_colour("cooking-space")
    assert concept_colour(None) == concept_colour("no-such-concept")


def test_marker_array_covers_the_map(tiny_bags, tmp_path):
    paths, _ = tiny_bags
    smap = replay(paths["mcap"], models=toy_bundle(), label_map="vocabulary")
    doc = map_document(smap)
    store = shipped_typestore(2)
    arr = build_marker_array(store, doc, 123)
    by_ns: dict[str, int] = {}
    for m in arr.markers:
        by_ns[m.ns] = by_ns.get(m.ns, 0) + 1
    assert arr.markers[0].action == 3  # DELETEALL first
    n_groups = sum(1 for g in doc["groups"] if g["objects"])
    assert by_ns["objects"] == by_ns["object_labels"] == len(doc["objects"])
    assert by_ns["groups"] == by_ns["group_labels"] == n_groups
    assert by_ns["place_labels"] == len([p for p in doc["places"] if p["groups"]])
    assert by_ns["path"] == 1 and by_ns["doors"] == len(doc["doors"])
    texts = {m.text for m in arr.markers if m.ns == "place_labels"}
    assert texts == {f"place {p['id']}: {p['type']}" for p in doc["places"]}
    for form in ("m.mcap", "m.bag", "m_dir"):
        out = tmp_path / form
        n = write_marker_bag(out, doc, 456)
        with BagReader(out) as bag:
            (msg,) = [m for m in bag.messages([MARKER_TOPIC])]
            assert msg.msgtype == MARKER_ARRAY and len(msg.msg.markers) == n == len(arr.markers)
            assert msg.log_time_ns == 456


def test_optical_frame_looks_along_camera_x_with_y_down():
    link, opt = camera_transform(CameraModel(camera_pitch_rad=0.0))
    # optical z (forward) is camera_link x, optical x (right) is -y, optical y (down) is -z
    R = opt.rotation_matrix
    assert np.allclose(R @ [0, 0, 1], [1, 0, 0]) and np.allclose(R @ [1, 0, 0], [0, -1, 0])
    assert np.allclose(R @ [0, 1, 0], [0, 0, -1])
    link, _ = camera_transform(CameraModel(camera_pitch_rad=math.radians(30)))
    ahead = link.rotation_matrix @ [1, 0, 0]
    assert ahead[2] < 0  # a positive pitch looks down
