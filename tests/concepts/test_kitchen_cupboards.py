"""Kitchens full of cupboards stay kitchens, offices with a few stay offices (the shipped model, the API)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from semantic_map.places_dataset import load_places

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("check_kitchen_cupboards", ROOT / "tools" / "check_kitchen_cupboards.py")
assert _spec is not None and _spec.loader is not None
check = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check)


@pytest.fixture(scope="module")
def places():
    return {p.place_id: p for p in load_places(ROOT / "datasets" / "places")}


def test_cupboards_stand_in_a_run_along_the_walls(places) -> None:
    place = places["kitchen_04"]
    objects = check.with_cupboards(place, 12, np.random.default_rng(0), module_m=0.6)
    added = [p for label, p in objects if label == "cupboard"]
    assert len(added) == 12 and len(objects) == 12 + sum(o.label != "cupboard" for o in place.objects)
    assert sorted(p[2] for p in added) == [0.45] * 6 + [1.8] * 6  # a wall cabinet over each base cabinet
    xs = [p[0] for p in place.polygon_xy]
    ys = [p[1] for p in place.polygon_xy]
    for x, y, _ in added:  # 0.3 m inside a wall
        assert min(abs(x - min(xs)), abs(x - max(xs)), abs(y - min(ys)), abs(y - max(ys))) == pytest.approx(0.3)


@pytest.mark.parametrize("place_id", ["kitchen_01", "kitchen_04", "kitchen_05", "kitchen_07"])
@pytest.mark.parametrize("n", [10, 12])
def test_a_kitchen_full_of_cupboards_stays_a_kitchen(places, place_id: str, n: int) -> None:
    place = places[place_id]
    for seed in range(3):
        objects = check.with_cupboards(place, n, np.random.default_rng(seed), module_m=0.6)
        assert check.typed(place, objects, None) == "kitchen", (place_id, n, seed)


@pytest.mark.parametrize("place_id", ["office_01", "office_07", "office_11"])
def test_an_office_with_a_few_cupboards_stays_an_office(places, place_id: str) -> None:
    place = places[place_id]
    for seed, n in enumerate((2, 3, 4)):
        objects = check.with_cupboards(place, n, np.random.default_rng(seed), module_m=0.6)
        assert check.typed(place, objects, None) == "office", (place_id, n, seed)
