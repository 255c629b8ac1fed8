"""Bad scene files and queries end in one DataFormatError / InputError line, never a traceback."""

from __future__ import annotations

import copy
import json
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from semantic_map.errors import DataFormatError, InputError
from semantic_map.tabletop_data import default_dataset_dir, load_tabletop_dataset
from semantic_map.web import evidence_from_json, parse_query

DATA = default_dataset_dir()
needs_data = pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated")


def _scene() -> dict[str, Any]:
    return copy.deepcopy(json.loads((DATA / "scenes.json").read_text(encoding="utf-8"))[0])


def _query(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "semantic_map", "query", *args], capture_output=True, text=True,
                          timeout=300)


def _one_line(run: subprocess.CompletedProcess[str]) -> str:
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr and run.stderr.startswith("error: ") and run.stderr.count("\n") == 1
    return run.stderr


@needs_data
@pytest.mark.parametrize(("position", "problem"), [
    ([1e308, 0.0, 0.7], "beyond ±1e+06 m"),
    ([0.1, "x", 0.7], "must be a coordinate in metres, got 'x'"),
    ([0.1, 0.7], "three numbers"),
])
def test_scene_positions_are_checked(position: list[Any], problem: str) -> None:
    scene = _scene()
    scene["objects"][1]["position"] = position
    with pytest.raises(DataFormatError) as err:
        evidence_from_json(scene, "s.json")
    assert err.value.field == "objects[1].position" and problem in str(err.value)


@needs_data
def test_a_nan_scene_position_with_png_is_one_error_line(tmp_path: Path) -> None:
    scene = _scene()
    scene["objects"][0]["position"][0] = float("nan")
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scene))
    err = _one_line(_query("Cup that is on another object?", "--scene", str(path), "--png", str(tmp_path / "x.png")))
    assert "NaN is not a JSON number" in err and str(path) in err
    assert not (tmp_path / "x.png").exists()


@needs_data
def test_a_huge_scene_position_with_png_is_one_error_line(tmp_path: Path) -> None:
    scene = _scene()
    scene["objects"][0]["position"][0] = 1e308
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scene))
    err = _one_line(_query("Cup that is on another object?", "--scene", str(path), "--png", str(tmp_path / "x.png")))
    assert "objects[0].position" in err and "beyond" in err


@needs_data
def test_a_duplicate_object_id_is_named() -> None:
    scene = _scene()
    scene["objects"][1]["id"] = scene["objects"][0]["id"]
    with pytest.raises(DataFormatError) as err:
        evidence_from_json(scene, "s.json")
    assert err.value.field == "objects[1].id"
    assert f"duplicate object id {scene['objects'][0]['id']} (first at objects[0])" in str(err.value)


def test_a_scene_nested_100000_deep_is_one_error_line(tmp_path: Path) -> None:
    path = tmp_path / "s.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    assert "nests 100000 levels deep" in _one_line(_query("Cup that is on another object?", "--scene", str(path)))


@needs_data
def test_a_dataset_with_deeply_nested_scenes_is_refused(tmp_path: Path) -> None:
    data = tmp_path / "tabletop"
    shutil.copytree(DATA, data)
    (data / "scenes.json").write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(DataFormatError, match="nests 100000 levels deep"):
        load_tabletop_dataset(data)


def test_a_long_query_is_echoed_cut_short() -> None:
    text = "Dog " + "x" * 10_000 + " that is on the box?"
    with pytest.raises(InputError) as err:
        parse_query(text)
    message = str(err.value)
    assert len(message) < 600 and "…" in message and "10024 characters" in message and "\n" not in message
    err_line = _one_line(_query(text, "--scene", "nowhere.json"))
    assert len(err_line) < 600


@needs_data
def test_scene_effects_are_read_and_checked() -> None:
    scene = _scene()
    oid = scene["objects"][0]["id"]
    scene["objects"][0]["effects"] = {"knock_down": [0.0] * 66}
    ev = evidence_from_json(scene, "s.json")
    assert ev.effects is not None and ev.effects.shape == (len(scene["objects"]), 13, 66)
    kd = 9  # knock_down, vocabulary order
    assert not ev.effects[0, kd].any() and np.isnan(np.delete(ev.effects, kd, axis=1)).all()  # NaN: not applied
    assert np.isnan(ev.effects[1:]).all()
    scene["objects"][0]["effects"] = {"roll": [0.0] * 66}
    with pytest.raises(DataFormatError, match="unknown verb 'roll'") as err:
        evidence_from_json(scene, "s.json")
    assert err.value.field == "objects[].effects"
    scene["objects"][0]["effects"] = {"knock_down": [0.0] * 5}
    with pytest.raises(DataFormatError, match=f"knock_down' on object {oid} must be 66 finite numbers"):
        evidence_from_json(scene, "s.json")
