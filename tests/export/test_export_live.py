"""``replay --rerun out.rrd``: the recording holds the map's entities on the bag's timeline, and the last
logged map has every object of the map file the same replay wrote."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any

import pytest
from conftest import BAG, HAS_RERUN, run_cli

needs_rerun = pytest.mark.skipif(not HAS_RERUN, reason="rerun-sdk (the live extra) is not installed")

ENTITIES = ("/world/objects", "/world/groups", "/world/places", "/world/doors", "/world/robot/path",
            "/world/robot/pose", "/world/detections")  # fmt: skip


@needs_rerun
def test_recording_has_the_map_on_the_bag_timeline(example_replay: dict[str, Any]) -> None:
    from rerun.chunk import RrdReader

    doc = example_replay["doc"]
    rrd = example_replay["dir"] / "map.rrd"
    assert str(rrd) in example_replay["stdout"]
    rows: dict[str, list[Any]] = defaultdict(list)
    for chunk in RrdReader(rrd).stream():
        if chunk.entity_path in ENTITIES:
            assert "bag_time" in chunk.timeline_names
            batch = chunk.to_record_batch().to_pydict()
            for k in range(chunk.num_rows):
                rows[chunk.entity_path].append({name: col[k] for name, col in batch.items()})
    assert set(rows) == set(ENTITIES)
    last = max(rows["/world/objects"], key=lambda r: r["bag_time"])
    assert len(last["Boxes3D:centers"]) == len(doc["objects"])
    assert sorted(last["Boxes3D:labels"]) == sorted(o["label"] for o in doc["objects"])
    stamps = [r["bag_time"] for r in rows["/world/robot/pose"]]
    traj = doc["trajectory"]
    assert len(stamps) == len(traj)
    first, end = min(stamps), max(stamps)
    assert abs(first.timestamp() - traj[0][0]) < 1e-3 and abs(end.timestamp() - traj[-1][0]) < 1e-3
    places = max(rows["/world/places"], key=lambda r: r["bag_time"])["LineStrips3D:labels"]
    assert sorted(places) == sorted(
        f"place {p['id']}: {p['type']} {p['posterior'][p['type']]:.2f}" for p in doc["places"]
    )
    classified = [g for g in doc["groups"] if g["concept"] and len(g["objects"]) >= 2]
    hulls = max(rows["/world/groups"], key=lambda r: r["bag_time"])["LineStrips3D:labels"]
    assert sorted(hulls) == sorted(g["concept"] for g in classified)


def test_missing_live_extra_is_one_line(tmp_path: Path) -> None:
    res = run_cli("replay", str(BAG), "--label-map", "vocabulary", "--out", str(tmp_path / "m.json"),
                  "--rerun", str(tmp_path / "m.rrd"), "--quiet", prelude="import sys; sys.modules['rerun'] = None")
    assert res.returncode == 2
    assert res.stderr.splitlines() == ["error: 'replay --rerun' needs the live extra: pip install 'semantic-map[live]'"]
    assert not (tmp_path / "m.json").exists()


def test_simulate_apartment_without_the_live_extra_fails_before_simulating(tmp_path: Path) -> None:
    res = run_cli("simulate", "apartment", "--seed", "1", "--small", "--frames", "2", "--out", str(tmp_path / "a.mcap"),
                  "--rerun", str(tmp_path / "a.rrd"), "--quiet", prelude="import sys; sys.modules['rerun'] = None")
    assert res.returncode == 2
    assert res.stderr.splitlines() == [
        "error: 'simulate apartment --rerun' needs the live extra: pip install 'semantic-map[live]'"
    ]
    assert not (tmp_path / "a.mcap").exists()
