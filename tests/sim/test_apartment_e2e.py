"""End to end: a small apartment simulated into a bag, replayed through semantic_map.ros.replay, every room
typed; the bag's topics and frames; reproducibility; the demo function."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from apartment_fixtures import models, small_run, tiny_settings

from semantic_map.ros import ReplayStats, iter_detections
from semantic_map.ros.reader import BagReader
from semantic_map.sim.apartment import read_truth, replay_run, score_map
from semantic_map.sim.apartment.simulate import SimulationRun


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("apartment_e2e")


def test_small_apartment_end_to_end(run_dir: Path) -> None:
    run = small_run(str(run_dir))
    rec = run.record
    assert rec.frames == 160 and rec.robot_contacts == 0 and rec.warnings == {}
    assert rec.door_detections > 0 and rec.detections > 200
    assert len(rec.detected_objects) > 0.8 * len(run.apartment.objects)
    stats = ReplayStats()
    smap = replay_run(run.bag, models=models(), stats=stats)
    assert stats.detection_messages == 160
    truth = read_truth(run.truth[0])
    assert {p.place_id for p in truth} == {r.name for r in run.apartment.rooms}
    sizes = {(o.room, o.id): o.size_m for o in run.apartment.objects}
    scores = score_map(smap, truth, sizes=sizes)
    wrong = [(r.room, r.true_type, r.classified_type) for r in scores.rooms if not r.correct]
    assert wrong == [], f"rooms typed wrong: {wrong}"
    assert not scores.fused
    assert scores.concept_rate >= 0.85
    # one place per room plus the corridor; each door crossed twice (in and out)
    assert len(smap.places) == len(run.apartment.rooms) + 1
    assert len(smap.crossings) == 2 * len(run.apartment.rooms)


def test_bag_topics_and_frames(run_dir: Path) -> None:
    run = small_run(str(run_dir))
    with BagReader(run.bag) as bag:
        topics = {t.name: t for t in bag.topics}
    assert {"/tf", "/tf_static", "/detections"} <= set(topics)
    assert "Detection3DArray" in topics["/detections"].msgtype
    assert topics["/detections"].count == 160
    dets = list(iter_detections(run.bag, label_map="vocabulary"))
    assert len(dets) >= run.record.detections - 5  # every detection reaches the map frame
    doors = [d for d in dets if d.label == "door"]
    for d in doors:  # door detections land on a true door (map frame, through TF)
        near = min(math.hypot(d.position[0] - x.position[0], d.position[1] - x.position[1])
                   for x in run.apartment.doors)
        assert near < 0.3


def test_runs_are_reproducible(tmp_path: Path) -> None:
    from semantic_map.sim.apartment.simulate import simulate_apartment

    a = simulate_apartment(9, tmp_path / "a.mcap", frames=12, settings=tiny_settings())
    b = simulate_apartment(9, tmp_path / "b.mcap", frames=12, settings=tiny_settings())
    da = list(iter_detections(a.bag, label_map="vocabulary"))
    db = list(iter_detections(b.bag, label_map="vocabulary"))
    assert da == db and len(da) > 0
    assert a.record.detected_objects == b.record.detected_objects


def test_demo_writes_every_output(tmp_path: Path) -> None:
    from semantic_map.sim.apartment.demo import run_apartment_demo

    text = run_apartment_demo(tmp_path, seed=9, frames=25, models=models(), progress=False)
    for name in ("apartment.mcap", "apartment_truth.json", "apartment_map.json", "apartment_map.png",
                 "apartment_markers.mcap"):  # fmt: skip
        assert (tmp_path / name).stat().st_size > 0, name
    assert "rooms typed right" in text and "office_0" in text and "kitchen_1" in text


def test_odometry_drift_is_corrected_up_to_the_residual(tmp_path: Path) -> None:
    """With drift, odom -> base_link wanders off but map -> base_link stays within the localiser's residual."""
    from dataclasses import replace

    from semantic_map.ros import replay
    from semantic_map.sim.apartment.simulate import simulate_apartment

    base = tiny_settings()
    rp = replace(base.record, odometry_drift=True, drift_per_m=0.05, residual_m=0.03)
    run = simulate_apartment(9, tmp_path / "drift.mcap", frames=12, settings=replace(base, record=rp))
    smap = replay(run.bag, label_map="vocabulary", map_frame="odom")
    odom_err = _max_pose_error(smap.trajectory, run)
    smap = replay(run.bag, label_map="vocabulary")
    map_err = _max_pose_error(smap.trajectory, run)
    assert odom_err > 0.5  # 0.05 m per metre over the whole path
    assert map_err <= math.sqrt(2) * rp.residual_m + 1e-3


def _max_pose_error(trajectory: tuple[tuple[float, float, float, float], ...], run: SimulationRun) -> float:
    """Largest xy distance between the replayed poses and the true path at the same times."""
    start_s = tiny_settings().record.start_s
    traj = run.route.trajectory
    return max(math.hypot(x - traj.at(t - start_s)[0], y - traj.at(t - start_s)[1]) for t, x, y, _z in trajectory)
