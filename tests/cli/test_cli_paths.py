"""A path the user gives that cannot be made ends in one `error:` line and exit 2, never a traceback."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

BAG = Path(__file__).resolve().parents[2] / "datasets" / "bags" / "office_kitchen.mcap"


@pytest.mark.parametrize(
    "args",
    [
        ["replay", str(BAG), "--out", "blocker/m.json"],
        ["replay-batch", str(BAG), "--out", "blocker/sub", "--workers", "1"],
    ],
)
def test_output_below_a_file_is_a_clear_error(tmp_path, args):
    (tmp_path / "blocker").write_text("not a folder")
    run = subprocess.run([sys.executable, "-m", "semantic_map", *args], cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    lines = [line for line in run.stderr.splitlines() if line.startswith("error: ")]
    assert len(lines) == 1 and "blocker" in lines[0]
    assert (tmp_path / "blocker").read_text() == "not a folder"  # nothing lost


# ---------------------------------------------------------------- an output never replaces an input or another output
ROOT = Path(__file__).resolve().parents[2]


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "semantic_map", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=120)  # fmt: skip


def _one_error(run):
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr
    lines = [line for line in run.stderr.splitlines() if line.startswith("error: ")]
    assert len(lines) == 1, run.stderr
    return lines[0]


@pytest.fixture()
def bag_copy(tmp_path):
    p = tmp_path / "run.mcap"
    p.write_bytes(BAG.read_bytes())
    return p


@pytest.mark.parametrize("flag", ["--markers", "--out", "--png"])
def test_replay_refuses_to_write_over_its_bag(tmp_path, bag_copy, flag):
    before = bag_copy.read_bytes()
    line = _one_error(_cli("replay", "run.mcap", flag, "run.mcap", "--quiet", cwd=tmp_path))
    assert f"{flag} 'run.mcap'" in line and "the input bag" in line
    assert bag_copy.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.mcap"]  # nothing written


def test_replay_refuses_an_output_that_links_to_the_bag(tmp_path, bag_copy):
    (tmp_path / "soft.mcap").symlink_to(bag_copy)
    os.link(bag_copy, tmp_path / "hard.mcap")
    before = bag_copy.read_bytes()
    for name in ("soft.mcap", "hard.mcap"):
        line = _one_error(_cli("replay", "run.mcap", "--markers", name, "--quiet", cwd=tmp_path))
        assert f"--markers {name!r}" in line and "'run.mcap'" in line
    via_folder = tmp_path / "alias"
    via_folder.symlink_to(tmp_path)
    line = _one_error(_cli("replay", "run.mcap", "--out", "alias/run.mcap", "--quiet", cwd=tmp_path))
    assert "--out 'alias/run.mcap'" in line
    assert bag_copy.read_bytes() == before


def test_replay_refuses_two_outputs_on_one_path(tmp_path, bag_copy):
    line = _one_error(_cli("replay", "run.mcap", "--out", "m.x", "--png", "m.x", "--quiet", cwd=tmp_path))
    assert "--out 'm.x' and --png 'm.x'" in line and "own path" in line
    assert not (tmp_path / "m.x").exists()


def test_replay_refuses_an_output_inside_a_ros2_bag_folder(tmp_path):
    import shutil

    bag = tmp_path / "run2"
    shutil.copytree(ROOT / "datasets" / "bags" / "office_kitchen_sqlite3", bag)
    db3 = next(bag.glob("*.db3"))
    before = db3.read_bytes()
    line = _one_error(_cli("replay", "run2", "--markers", f"run2/{db3.name}", "--quiet", cwd=tmp_path))
    assert f"run2/{db3.name}" in line
    assert db3.read_bytes() == before


def test_replay_batch_refuses_an_output_over_another_bag(tmp_path, bag_copy):
    # the first bag's marker bag would land on out/run_mcap/run_markers.mcap, which is the second bag
    second = tmp_path / "out" / "run_mcap" / "run_markers.mcap"
    second.parent.mkdir(parents=True)
    second.write_bytes(bag_copy.read_bytes())
    line = _one_error(_cli("replay-batch", "run.mcap", str(second), "--out", "out", "--markers", "--workers", "1",
                           "--quiet", cwd=tmp_path))  # fmt: skip
    assert "run_markers.mcap" in line and "input bag" in line
    assert second.read_bytes() == bag_copy.read_bytes()
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["run_mcap"]  # no report written


def test_evaluate_and_train_refuse_to_write_over_their_data(tmp_path):
    data = tmp_path / "places"
    data.mkdir()
    place = data / "office_01.json"
    place.write_bytes((ROOT / "datasets" / "places" / "office_01.json").read_bytes())
    before = place.read_bytes()
    line = _one_error(_cli("evaluate", "places", "--data", "places", "--json", "places/office_01.json", "--quiet",
                           cwd=tmp_path))  # fmt: skip
    assert "--json 'places/office_01.json'" in line and "--data" in line
    line = _one_error(_cli("train", "places", "--data", "places", "--out", "places/office_01.json", cwd=tmp_path))
    assert "--out 'places/office_01.json'" in line
    assert place.read_bytes() == before


def test_query_and_simulate_refuse_colliding_paths(tmp_path):
    scene = tmp_path / "scene.json"
    scene.write_text('{"id": "s", "objects": []}')
    line = _one_error(_cli("query", "Cup that is on another object?", "--scene", "scene.json", "--png", "scene.json",
                           cwd=tmp_path))  # fmt: skip
    assert "--png 'scene.json'" in line and "--scene" in line
    assert scene.read_text() == '{"id": "s", "objects": []}'
    line = _one_error(_cli("simulate", "apartment", "--seed", "0", "--out", "r.mcap", "--truth", "r.mcap",
                           cwd=tmp_path))  # fmt: skip
    assert "--out 'r.mcap' and --truth 'r.mcap'" in line
