"""``semantic-map simulate tabletop``: a tiny run is reproducible, loads, and matches the committed dataset."""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from semantic_map.cli.tabletop_sim import register
from semantic_map.sim.tabletop.objects import build_catalogue
from semantic_map.tabletop_data import load_tabletop_dataset

RUN = (
    "import sys, semantic_map.cli as c; m = c.COMMAND_MODULES; "
    "c.COMMAND_MODULES = m if 'semantic_map.cli.tabletop_sim' in m else (*m, 'semantic_map.cli.tabletop_sim'); "
    "sys.exit(c.main(sys.argv[1:]))"
)
COMMITTED = Path(__file__).resolve().parents[2] / "datasets" / "tabletop"


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", RUN, *args], capture_output=True, text=True, timeout=300)


def _two_train_tools() -> list[int]:
    return [s.id for s in build_catalogue(0) if s.split == "train" and s.noun == "tool"][:2]


def test_tiny_run_is_reproducible_and_loads(tmp_path: Path) -> None:
    """Same seed, same files: a one-worker run of two objects reproduces the committed (two-worker, 60-object)
    measurements of those objects bit for bit; without the committed data, a second run must match the first."""
    ids = ",".join(str(i) for i in _two_train_tools())
    args = [
        "simulate",
        "tabletop",
        "--seed",
        "0",
        "--objects",
        ids,
        "--formations-per-relation",
        "1",
        "--generated-scenes",
        "0",
        "--no-canonical",
        "--workers",
        "1",
        "--no-progress",
    ]
    r = _cli(*args, "--out", str(tmp_path / "a"))
    assert r.returncode == 0, r.stderr
    ds = load_tabletop_dataset(tmp_path / "a")
    assert len(ds.objects) == 2 and len(ds.formations) == 6
    assert {f.relation for f in ds.formations} == {"on", "below", "left", "right", "in_front_of", "behind"}
    assert ds.manifest["counts"]["formations"]["kept"] == 6
    if (COMMITTED / "manifest.json").exists():
        committed = {o.id: o for o in load_tabletop_dataset(COMMITTED).objects}
        for o in ds.objects:
            assert np.array_equal(o.entity, committed[o.id].entity)
            assert all(np.array_equal(o.effects[v], committed[o.id].effects[v]) for v in o.effects)
    else:
        r = _cli(*args, "--out", str(tmp_path / "b"))
        assert r.returncode == 0, r.stderr
        for f in ("objects.json", "formations.json", "scenes.json", "queries.json", "manifest.json"):
            assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f


def test_objects_per_noun_makes_a_larger_catalogue(tmp_path: Path) -> None:
    """``--objects-per-noun 3``: 18 objects (ids 0..17); two of them measured; the manifest says the size."""
    big = build_catalogue(0, objects_per_noun=3)
    ids = [s.id for s in big if s.split == "train"][:2]
    r = _cli(
        "simulate", "tabletop", "--seed", "0", "--objects-per-noun", "3", "--objects", f"{ids[0]},{ids[1]}",
        "--formations-per-relation", "0", "--generated-scenes", "0", "--no-canonical", "--workers", "1",
        "--no-progress", "--out", str(tmp_path / "a"),
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    ds = load_tabletop_dataset(tmp_path / "a")
    assert ds.manifest["parameters"]["objects_per_noun"] == 3
    assert [o.id for o in ds.objects] == ids
    assert [o.noun for o in ds.objects] == [s.noun for s in big if s.id in ids]
    bad = _cli("simulate", "tabletop", "--out", str(tmp_path / "b"), "--objects-per-noun", "1", "--no-progress")
    assert bad.returncode == 2 and "expected an integer >= 2" in bad.stderr and "Traceback" not in bad.stderr
    wrong = _cli("simulate", "tabletop", "--out", str(tmp_path / "c"), "--objects-per-noun", "3", "--objects", "18")
    assert wrong.returncode == 2 and "object ids must lie in 0..17" in wrong.stderr


def test_bad_object_ids_exit_2_with_a_message(tmp_path: Path) -> None:
    r = _cli("simulate", "tabletop", "--out", str(tmp_path / "x"), "--objects", "3,99", "--no-progress")
    assert r.returncode == 2
    assert "object ids must lie in 0..59" in r.stderr and "Traceback" not in r.stderr


def test_register_adds_simulate_tabletop() -> None:
    top = argparse.ArgumentParser().add_subparsers()
    groups = {"simulate": argparse.ArgumentParser().add_subparsers()}
    register(top, groups)
    parser = groups["simulate"].choices["tabletop"]
    args = parser.parse_args(["--out", "d", "--seed", "4"])
    assert args.seed == 4 and args.formations_per_relation == 100 and callable(args.func)
    assert args.objects_per_noun == 10  # the paper's
    with pytest.raises(SystemExit):
        parser.parse_args(["--out", "d", "--seed", "-1"])
