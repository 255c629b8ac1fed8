"""``semantic-map simulate apartment`` and ``evaluate apartment``: registration, a subprocess run on a tiny
world, bad input (``error: ...``, exit 2)."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import pytest

from semantic_map.cli.apartment_sim import parse_seeds, register

MODULE = "semantic_map.cli.apartment_sim"


def _command() -> list[str]:
    """``python -m semantic_map`` once the lead registers the module; until then the same CLI with it added."""
    import semantic_map.cli as cli

    if MODULE in cli.COMMAND_MODULES:
        return [sys.executable, "-m", "semantic_map"]
    patch = (
        "import sys, semantic_map.cli as c; "
        f"c.COMMAND_MODULES = (*c.COMMAND_MODULES, {MODULE!r}); sys.exit(c.main(sys.argv[1:]))"
    )
    return [sys.executable, "-c", patch]


def _run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*_command(), *args], capture_output=True, text=True, cwd=cwd, timeout=300)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="semantic-map")
    top = parser.add_subparsers(dest="command")
    groups = {name: top.add_parser(name).add_subparsers(dest=f"{name}_what") for name in ("train", "evaluate",
                                                                                           "simulate")}  # fmt: skip
    register(top, groups)
    return parser


def test_register_adds_both_commands() -> None:
    p = _parser()
    a = p.parse_args(["simulate", "apartment", "--seed", "4", "--out", "r.mcap", "--frames", "9", "--small"])
    assert (a.seed, a.out, a.frames, a.small, a.truth) == (4, Path("r.mcap"), 9, True, None)
    e = p.parse_args(["evaluate", "apartment", "--seeds", "0-2,7"])
    assert e.seeds == [0, 1, 2, 7] and callable(e.func)


def test_parse_seeds() -> None:
    assert parse_seeds("3") == [3] and parse_seeds("0-3,2,9") == [0, 1, 2, 3, 9]
    for bad in ("x", "5-2", "-1", "1,,2"):
        with pytest.raises(argparse.ArgumentTypeError, match="invalid seeds"):
            parse_seeds(bad)


def test_simulate_apartment_subprocess(tmp_path: Path) -> None:
    r = _run("simulate", "apartment", "--seed", "2", "--small", "--out", "run.mcap", "--truth", "truth.json",
             "--frames", "8", "--pointcloud", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "recorded 8 frames" in r.stdout and "wrote run.mcap" in r.stdout
    assert (tmp_path / "run.mcap").stat().st_size > 0
    places = json.loads((tmp_path / "truth.json").read_text())
    assert sorted(p["place_type"] for p in places) == ["kitchen", "kitchen", "office", "office"]
    assert "simulate apartment 2" in r.stderr  # the progress bar
    from semantic_map.ros.reader import BagReader

    with BagReader(tmp_path / "run.mcap") as bag:
        counts = {t.name: t.count for t in bag.topics}
    assert counts["/detections"] == 8 and counts["/camera/depth/points"] == 8


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--seed", "-1", "--out", "r.mcap"], "invalid seed -1"),
        (["--seed", "abc", "--out", "r.mcap"], "invalid seed 'abc'"),
        (["--seed", "1", "--out", "r.mcap", "--frames", "0"], "--frames must be a positive number"),
        (["--seed", "1", "--out", "r.mcap", "--frames", "-4"], "--frames must be a positive number"),
        (["--seed", "1", "--out", "blocker/r.mcap"], "is a file, not a folder"),
        (["--seed", "1", "--out", "r.mcap", "--truth", "blocker/t.json"], "is a file, not a folder"),
    ],
)
def test_bad_input_exits_2(tmp_path: Path, args: list[str], message: str) -> None:
    (tmp_path / "blocker").write_text("a file where a folder should be")
    r = _run("simulate", "apartment", *args, cwd=tmp_path)
    assert r.returncode == 2
    assert "error: " in r.stderr and message in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "r.mcap").exists()


def test_evaluate_apartment_bad_input(tmp_path: Path) -> None:
    r = _run("evaluate", "apartment", "--seeds", "1", "--models", "missing.json", cwd=tmp_path)
    assert r.returncode == 2 and "error: --models 'missing.json' is no file" in r.stderr
