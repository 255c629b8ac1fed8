"""The protocol on the committed dataset with the shipped models: the paper's figures are the floor."""

from pathlib import Path

import pytest

from semantic_map.concepts import load_model_set
from semantic_map.evaluation import evaluate_places, format_tables
from semantic_map.places_dataset import load_places

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def places():
    return load_places(ROOT / "datasets" / "places")


@pytest.fixture(scope="module")
def n_objects(places):
    return sum(len(p.objects) for p in places)


@pytest.fixture(scope="module")
def report(places):
    return evaluate_places(places, load_model_set())


def test_every_object_counts_once(report, n_objects):
    assert report.clustering["total"] == n_objects
    assert sum(report.clustering[k] for k in ("singleton", "fused_or_broken", "correct")) == n_objects
    for table in report.conceptualization.values():
        assert sum(table.values()) == n_objects


def test_clustering_floor(report, n_objects):
    assert report.clustering["correct"] / n_objects >= 0.705


def test_constrained_conceptualization_floor(report, n_objects):
    t = report.conceptualization["constrained"]
    assert t["correct"] / (t["correct"] + t["incorrect"]) >= 0.915
    assert t["correct"] / n_objects >= 0.551


def test_places_all_typed_with_the_constrained_model(report):
    assert report.places["constrained"] == {"office": [11, 11], "kitchen": [8, 8]}


def test_the_constrained_model_classifies_more_objects(report):
    # as in the paper (Tables II/III: 493 classified without the constraint, 597 with it)
    c = report.conceptualization
    classified = {v: c[v]["correct"] + c[v]["incorrect"] for v in c}
    assert classified["constrained"] > classified["distinctiveness"]
    # (not "fewer not classified" too: with the kitchens' cupboards the constraint turns 8 unanswered objects
    # into right answers but 12 wrong ones — broken-off dining chairs taken for a meeting-space — into "not
    # classified", 232 against 228; the README gives the counts)


def test_tables_print_ours_beside_the_paper(report):
    text = format_tables(report)
    assert "TABLE I " in text and "TABLE II " in text and "TABLE III " in text and "TABLE IV " in text
    assert "699" in text and "546" in text  # the paper's correct counts stand beside ours


def test_place_types_hold_on_layouts_never_seen():
    from semantic_map.layout import generate_dataset

    places = [room.place for room in generate_dataset(11)]
    rep = evaluate_places(places, load_model_set())
    assert rep.places["constrained"]["office"][0] == rep.places["constrained"]["office"][1]
    assert rep.places["constrained"]["kitchen"][0] == rep.places["constrained"]["kitchen"][1]
