"""Homes in the apartment simulation (``--kind home``): the plan, the rooms' boxes and doors, the detector's
vocabulary, the CLI end to end on a tiny home (simulate, replay with ``--models home``, rooms typed), bad kinds."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from semantic_map.errors import InputError
from semantic_map.sim.apartment import ApartmentParams, SimObject, generate_apartment, small_apartment
from semantic_map.sim.apartment.confusion import similar_types
from semantic_map.sim.apartment.home_rooms import DOOR_STRIP_HALF_M, DOOR_STRIP_M, home_size_m
from semantic_map.sim.apartment.params import HOME_ROOMS, ApartmentKind
from semantic_map.sim.apartment.path import plan_route
from semantic_map.vocabulary import load_home_vocabulary

HOME = ApartmentParams(kind=ApartmentKind.HOME)


def _extent_xy(o: SimObject) -> tuple[float, float]:
    """The object's box along world x and y (rooms are turned by quarter turns, and so are their objects)."""
    turned = abs(math.sin(o.yaw_rad)) > 0.5
    return (o.size_m[1], o.size_m[0]) if turned else (o.size_m[0], o.size_m[1])


def test_every_home_type_has_a_plausible_box() -> None:
    for t in load_home_vocabulary().object_types:
        w, d, h = home_size_m(t)
        assert 0 < w <= 2.5 and 0 < d <= 2.5 and 0 < h <= 2.3, t


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_home_has_bedrooms_and_one_room_of_each_other_type(seed: int) -> None:
    a = generate_apartment(seed, HOME)
    types = [r.place_type for r in a.rooms]
    n_bed = types.count("bedroom")
    assert HOME.bedrooms[0] <= n_bed <= HOME.bedrooms[1]
    assert sorted(t for t in types if t != "bedroom") == sorted(HOME_ROOMS)
    assert [r.name for r in a.rooms] == [f"bedroom_{i}" for i in range(n_bed)] + [f"{t}_0" for t in HOME_ROOMS]
    assert generate_apartment(seed, HOME) == a  # same seed, same home
    vocab = load_home_vocabulary()
    for r in a.rooms:
        assert r.plan is None and r.place.objects
        for o in r.place.objects:
            assert o.label in vocab.type_index
    # every box stands inside its room (no bed through a wall into the next room)
    for o in a.objects:
        x0, y0, x1, y1 = a.room(o.room).bounds_xy
        w, d = _extent_xy(o)
        assert x0 <= o.position[0] - w / 2 and o.position[0] + w / 2 <= x1, o
        assert y0 <= o.position[1] - d / 2 and o.position[1] + d / 2 <= y1, o
        assert o.bottom_z >= -1e-9


@pytest.mark.parametrize("seed", range(6))
def test_the_robot_can_walk_into_every_room(seed: int) -> None:
    for params in (HOME, small_apartment("home")):
        a = generate_apartment(seed, params)
        for r in a.rooms:  # nothing the robot would hit stands in the strip inside the door
            door = a.doors[r.door]
            nx, ny = door.normal_xy
            for o in a.objects:
                if o.room != r.name or o.bottom_z >= 1.4:
                    continue
                w, d = _extent_xy(o)
                along = abs(o.position[0] - door.position[0]) - w / 2
                depth = (o.position[1] - door.position[1]) * ny - d / 2
                assert along >= DOOR_STRIP_HALF_M - 1e-6 or depth >= DOOR_STRIP_M, (r.name, o)
            assert nx == 0.0
        route = plan_route(a)
        assert set(route.viewpoints) == {r.name for r in a.rooms}


def test_small_home_and_the_office_default() -> None:
    a = generate_apartment(3, small_apartment("home"))
    assert [r.place_type for r in a.rooms] == ["bedroom", "bathroom"]
    office = generate_apartment(3, small_apartment())
    assert {r.place_type for r in office.rooms} == {"office", "kitchen"}
    assert ApartmentParams().kind is ApartmentKind.OFFICE


def test_bad_kind_and_home_room_types() -> None:
    with pytest.raises(InputError, match="kind must be one of office, home, got 'garage'"):
        ApartmentParams(kind="garage")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="garage"):
        ApartmentParams(kind=ApartmentKind.HOME, home_rooms=("garage",))
    with pytest.raises(InputError, match="bedrooms"):
        ApartmentParams(kind=ApartmentKind.HOME, bedrooms=(2, 1))


def test_home_confusions_stay_in_the_home_vocabulary() -> None:
    table = similar_types("home")
    known = set(load_home_vocabulary().object_types)
    assert "sofa" in table and "armchair" in table["sofa"]
    assert all(t in known and set(v) <= known for t, v in table.items())


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "semantic_map", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=600)  # fmt: skip


@pytest.mark.parametrize("bag", ["run.mcap", "run.bag"])
def test_tiny_home_simulates_replays_and_types_its_rooms(tmp_path: Path, bag: str) -> None:
    """A ROS 1 bag carries integer class ids: only the home identity map the bag names reads them right."""
    r = _cli("simulate", "apartment", "--kind", "home", "--small", "--seed", "1", "--frames", "160", "--out", bag,
             "--truth", "truth.json", "--quiet", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "bedroom_0 (bedroom), bathroom_0 (bathroom)" in r.stdout
    truth = json.loads((tmp_path / "truth.json").read_text())
    assert sorted(p["place_type"] for p in truth) == ["bathroom", "bedroom"]
    r = _cli("replay", bag, "--models", "home", "--min-score", "0.6", "--out", "map.json", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    from semantic_map.sim.apartment import read_truth, score_map

    doc = json.loads((tmp_path / "map.json").read_text())
    scores = score_map(doc, read_truth(tmp_path / "truth.json"))
    assert {(s.true_type, s.classified_type) for s in scores.rooms} == {("bedroom", "bedroom"),
                                                                       ("bathroom", "bathroom")}
    assert not scores.fused_pairs


@pytest.mark.parametrize("command", [["simulate", "apartment", "--seed", "1", "--out", "r.mcap"],
                                     ["evaluate", "apartment", "--seeds", "1"],
                                     ["evaluate", "apartments", "--seeds", "1"]])
def test_bad_kind_is_one_error_line(tmp_path: Path, command: list[str]) -> None:
    r = _cli(*command, "--kind", "garage", cwd=tmp_path)
    assert r.returncode == 2
    errors = [line for line in r.stderr.splitlines() if line.startswith("error:")]
    assert errors == ["error: argument --kind: invalid kind 'garage': expected office or home"]
    assert "Traceback" not in r.stderr and not (tmp_path / "r.mcap").exists()
