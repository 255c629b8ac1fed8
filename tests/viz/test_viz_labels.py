"""The label placer never places two labels overlapping, keeps them inside the bounds, and keeps a label
at its anchor when nothing is in the way."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.viz.labels import Box, boxes_overlap, place_labels

coord = st.floats(0, 500, allow_nan=False)
size = st.tuples(st.floats(1, 80, allow_nan=False), st.floats(1, 30, allow_nan=False))


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.tuples(coord, coord), size), min_size=1, max_size=40),
       st.lists(st.tuples(coord, coord, size), max_size=5))  # fmt: skip
def test_no_two_placed_labels_overlap(labels, obstacle_specs) -> None:  # type: ignore[no-untyped-def]
    anchors = [a for a, _ in labels]
    sizes = [s for _, s in labels]
    obstacles = [Box(x, y, x + w, y + h) for x, y, (w, h) in obstacle_specs]
    bounds = Box(-50, -50, 550, 550)
    boxes = place_labels(anchors, sizes, obstacles=obstacles, bounds=bounds)
    placed = [b for b in boxes if b is not None]
    for a, b in itertools.combinations(placed, 2):
        assert not boxes_overlap(a, b)
    for b in placed:
        assert not any(boxes_overlap(b, o) for o in obstacles)
        assert bounds.x0 <= b.x0 and b.x1 <= bounds.x1 and bounds.y0 <= b.y0 and b.y1 <= bounds.y1
    for b, (w, h) in zip(boxes, sizes, strict=True):
        if b is not None:
            assert abs((b.x1 - b.x0) - w) < 1e-6 and abs((b.y1 - b.y0) - h) < 1e-6


def test_free_label_stays_at_its_anchor_and_a_second_moves() -> None:
    a, b = place_labels([(10.0, 10.0), (10.0, 10.0)], [(20.0, 10.0), (20.0, 10.0)])
    assert a == Box(0.0, 5.0, 20.0, 15.0)
    assert b is not None and not boxes_overlap(a, b) and b.y0 >= 15.0  # first candidate: just above


def test_example_map_figure_labels_classified_groups_once_without_overlap(tmp_path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from semantic_map import Detection, SemanticMap
    from semantic_map.viz.topdown import draw_map

    smap = SemanticMap()
    rows = [("desk", 1, 1), ("monitor", 1.2, 1.1), ("keyboard", 1.1, 0.9), ("mug", 1.15, 1.0), ("mug", 1.3, 1.0),
            ("pot_plant", 3, 3), ("bookcase", 3.5, 0.2), ("filing_cabinet", 3.9, 0.3), ("desk", 1.3, 1.3)]  # fmt: skip
    for label, x, y in rows:
        smap.add(Detection(label, (x, y, 0.7), 0.9, 0.0))
    doc = json.loads(smap.to_json())
    fig = Figure(figsize=(6, 6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    counts = draw_map(ax, doc)
    texts = [t for t in ax.texts if t.get_text()]
    classified = [g["concept"] for g in doc["groups"] if g["outcome"] == "classified"]
    assert len(classified) >= 2  # a work-space and a storage-space at least
    concepts = sorted(t.get_text() for t in texts if not t.get_text().startswith("place "))
    assert counts["dropped"] == 0 and concepts == sorted(classified)
    assert not any("none" in t.get_text() for t in texts)
    r = fig.canvas.get_renderer()
    extents = [t.get_window_extent(r) for t in texts]
    for e1, e2 in itertools.combinations(extents, 2):
        assert not boxes_overlap(Box(e1.x0, e1.y0, e1.x1, e1.y1), Box(e2.x0, e2.y0, e2.x1, e2.y1))
