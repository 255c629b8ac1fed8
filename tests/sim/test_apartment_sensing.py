"""The detector on synthetic depth + segmentation frames (no rendering): positions, visibility, misses,
confusions, false positives, doors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.sim.apartment import CameraParams, SensorParams
from semantic_map.sim.apartment.camera import Frame
from semantic_map.sim.apartment.confusion import CONFUSED_SCORE_FACTOR, confuse, confusion_assignment, similar_types
from semantic_map.sim.apartment.floorplan import SimDoor
from semantic_map.sim.apartment.sensing import Detector
from semantic_map.sim.apartment.world import Target
from semantic_map.vocabulary import load_places_vocabulary

H, W = 120, 160
CAM = CameraParams(width=W, height=H, depth_noise_at_1m_m=0.0)
EXACT = SensorParams(position_sigma_m=0.0, trim_percent=0.0, miss_probability=0.0, miss_probability_large=0.0,
                     confusable_probability=0.0, false_positives_per_frame=0.0, score_sigma=0.0,
                     min_pixels=20)  # fmt: skip


def _frame(blocks: list[tuple[int, int, int, int, int, float]], T: np.ndarray | None = None) -> Frame:

    depth = np.zeros((H, W), dtype=np.float32)
    target = np.full((H, W), -1, dtype=np.int32)
    for t, v0, v1, u0, u1, z in blocks:
        depth[v0:v1, u0:u1] = z
        target[v0:v1, u0:u1] = t
    fx = CAM.fx_px
    return Frame(depth, target, np.eye(4) if T is None else T, fx, fx, W / 2, H / 2)


def _targets(labels: list[str], doors: int = 0) -> tuple[Target, ...]:
    out = [Target(i, f"room/{i}", lab, "room", False) for i, lab in enumerate(labels)]
    out += [Target(len(labels) + k, f"door:{k}", "door", "room", True) for k in range(doors)]
    return tuple(out)


def test_position_is_the_centre_of_the_back_projected_segment() -> None:
    det = Detector(_targets(["mug", "desk"]), EXACT, CAM, seed=1)
    f = _frame([(0, 40, 60, 30, 50, 2.0), (1, 70, 110, 80, 150, 3.5)])
    out = {d.target: d for d in det.detect(f)}
    assert set(out) == {0, 1}
    for t, v0, v1, u0, u1, z in ((0, 40, 60, 30, 50, 2.0), (1, 70, 110, 80, 150, 3.5)):
        us, vs = np.meshgrid(np.arange(u0, u1), np.arange(v0, v1))  # brute force over every pixel
        X = (us + 0.5 - W / 2) * z / f.fx
        Y = (vs + 0.5 - H / 2) * z / f.fy
        want = ((X.min() + X.max()) / 2, (Y.min() + Y.max()) / 2, z)
        np.testing.assert_allclose(out[t].position_m, want, atol=1e-6)
        assert out[t].size_m[0] == pytest.approx(X.max() - X.min(), abs=1e-6)
    assert out[0].label == "mug" and out[1].label == "desk"


def test_small_far_and_suppressed_objects() -> None:
    det = Detector(_targets(["mug", "desk", "bottle"], doors=1), EXACT, CAM, seed=1)
    f = _frame([(0, 10, 14, 10, 14, 2.0),  # 16 pixels < min_pixels
                (1, 40, 80, 40, 80, 6.0),  # beyond max_range_m
                (2, 40, 80, 100, 120, 2.0), (3, 0, 120, 130, 160, 2.0)])  # fmt: skip
    out = det.detect(f)
    assert [d.target for d in out] == [3, 2]  # by decreasing score: the door has more pixels
    suppressed = det.detect(f, suppress_objects=True)
    assert [(d.target, d.label) for d in suppressed] == [(3, "door")]


def test_misses_and_confusions() -> None:
    f = _frame([(0, 40, 60, 30, 50, 2.0)])
    never = Detector(_targets(["mug"]), SensorParams(miss_probability=1.0, miss_probability_large=1.0), CAM)
    assert never.detect(f) == []
    quiet = {"score_sigma": 0.0, "miss_probability": 0.0, "miss_probability_large": 0.0,
             "false_positives_per_frame": 0.0}  # fmt: skip
    plain = Detector(_targets(["mug"]), SensorParams(**quiet), CAM).detect(f)[0]  # type: ignore[arg-type]
    always = SensorParams(confusable_probability=1.0, confusion_rate=1.0, **quiet)  # type: ignore[arg-type]
    for seed in range(5):
        det = Detector(_targets(["mug"]), always, CAM, seed=seed)
        labels = {d.label for _ in range(10) for d in det.detect(f)}
        assert len(labels) == 1 and labels <= set(similar_types()["mug"])  # one look-alike, every frame
        d = det.detect(f)[0]
        assert d.confused and d.score == pytest.approx(plain.score * CONFUSED_SCORE_FACTOR, abs=1e-3)
    half = SensorParams(confusable_probability=1.0, confusion_rate=0.5, **quiet)  # type: ignore[arg-type]
    det = Detector(_targets(["mug"]), half, CAM, seed=1)
    confused = sum(d.confused for _ in range(400) for d in det.detect(f))
    assert 150 < confused < 250


def test_confusable_objects_are_drawn_once_per_object() -> None:
    labels = ["mug", "radiator", "desk", "chair"] * 250
    targets = _targets(labels, doors=3)
    got = confusion_assignment(targets, 0.2, seed=7)
    assert got == confusion_assignment(targets, 0.2, seed=7)
    assert all(labels[t] != "radiator" and lab in similar_types()[labels[t]] for t, lab in got.items())
    assert 120 < len(got) < 180  # 750 confusable types x 0.2
    assert not any(t >= len(labels) for t in got)  # doors are never confused


def test_small_segments_are_missed_more_often() -> None:
    S = SensorParams(miss_probability=1.0, miss_probability_large=0.0, confusable_probability=0.0,
                     false_positives_per_frame=0.0, score_pixels=800.0)  # fmt: skip
    f = _frame([(0, 0, 10, 0, 10, 2.0), (1, 20, 120, 0, 160, 2.0)])  # 100 and 16000 pixels
    det = Detector(_targets(["mug", "desk"]), S, CAM, seed=2)
    seen = [d.target for _ in range(300) for d in det.detect(f)]
    small, big = seen.count(0) / 300, seen.count(1) / 300
    assert abs(small - (1 - math.exp(-100 / 800))) < 0.08  # p_miss = exp(-pixels / score_pixels)
    assert big > 0.99


def test_score_grows_with_the_visible_pixels() -> None:
    det = Detector(_targets(["desk"] * 4), EXACT, CAM)
    f = _frame([(0, 0, 5, 0, 8, 2.0), (1, 10, 30, 0, 20, 2.0), (2, 40, 80, 0, 40, 2.0), (3, 0, 120, 60, 160, 2.0)])
    out = det.detect(f)
    assert [d.score for d in out] == sorted((d.score for d in out), reverse=True)  # emitted best first
    scores = [d.score for d in sorted(out, key=lambda d: d.target)]
    assert scores == sorted(scores) and len(set(scores)) == 4
    assert all(EXACT.score_min <= s <= EXACT.score_max for s in scores)


def test_false_positives() -> None:
    S = SensorParams(false_positives_per_frame=20.0, miss_probability=1.0, miss_probability_large=1.0)
    det = Detector(_targets(["mug"]), S, CAM, seed=3)
    f = _frame([(0, 0, 120, 0, 160, 2.5)])
    fps = [d for _ in range(10) for d in det.detect(f)]
    assert 120 < len(fps) < 280  # Poisson(20) per frame, 10 frames
    vocab = load_places_vocabulary()
    assert all(d.target == -1 and d.label in vocab.type_index for d in fps)
    assert all(S.false_positive_score[0] <= d.score <= S.false_positive_score[1] for d in fps)
    assert all(d.position_m[2] == pytest.approx(2.5) for d in fps)
    assert len({d.label for d in fps}) > 20


def test_doors_need_a_full_view() -> None:
    # optical frame -> map: x right -> x, z forward -> y, y down -> -z, camera 1.05 m up
    T = np.array([[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 1.05], [0, 0, 0, 1]], dtype=float)
    door = SimDoor(0, "room", (0.0, 2.0, 1.05), (0.0, 1.0), 0.9, 2.1)
    det = Detector(_targets([], doors=1), EXACT, CAM, doors={0: door})
    z = 3.0
    half_u = round(0.45 * CAM.fx_px / z)
    half_v = round(1.05 * CAM.fx_px / z)
    assert half_v < H // 2
    full = _frame([(0, H // 2 - half_v, H // 2 + half_v, W // 2 - half_u, W // 2 + half_u, z)], T)
    [d] = det.detect(full)
    assert d.label == "door" and abs(d.position_m[0]) < 0.02
    half = _frame([(0, H // 2 - half_v, H // 2 + half_v, W // 2, W // 2 + half_u, z)], T)  # one half only
    assert det.detect(half) == []


def test_detections_are_reproducible() -> None:
    S = SensorParams(false_positives_per_frame=2.0, confusable_probability=0.5)
    f = _frame([(0, 40, 60, 30, 50, 2.0), (1, 70, 110, 80, 150, 3.5)])
    runs = [[Detector(_targets(["mug", "desk"]), S, CAM, seed=s).detect(f) for _ in range(1)] for s in (4, 4, 5)]
    assert runs[0] == runs[1] and runs[0] != runs[2]


def test_confusion_table() -> None:
    table = similar_types()
    vocab = load_places_vocabulary()
    for t, others in table.items():
        assert t in vocab.type_index and t not in others
        assert all(o in vocab.type_index and t in table[o] for o in others)  # symmetric
    rng = np.random.default_rng(0)
    assert confuse("radiator", rng) == "radiator"  # no look-alike
    assert {confuse("mug", rng) for _ in range(20)} == set(table["mug"])


@settings(max_examples=30, deadline=None)
@given(z=st.floats(0.5, 3.0), v0=st.integers(0, 90), u0=st.integers(0, 120), dv=st.integers(6, 29),
       du=st.integers(6, 39))  # fmt: skip
def test_position_lies_within_the_segment(z: float, v0: int, u0: int, dv: int, du: int) -> None:
    """Property: with trimming and noise, the estimate stays inside the segment's back-projected box."""
    S = SensorParams(min_pixels=20, miss_probability=0.0, miss_probability_large=0.0, confusable_probability=0.0,
                     false_positives_per_frame=0.0, position_sigma_m=0.0)  # fmt: skip
    cam = CameraParams(width=W, height=H, depth_noise_at_1m_m=0.0)
    f = _frame([(0, v0, v0 + dv, u0, u0 + du, z)])
    [d] = Detector(_targets(["box"]), S, cam).detect(f)
    x0 = (u0 + 0.5 - W / 2) * z / f.fx
    x1 = (u0 + du - 0.5 - W / 2) * z / f.fx
    assert x0 - 1e-9 <= d.position_m[0] <= x1 + 1e-9
    assert d.position_m[2] == pytest.approx(z)
    assert math.isfinite(d.score) and 0.0 < d.score < 1.0


def test_bad_sensor_params() -> None:
    with pytest.raises(InputError, match="miss_probability"):
        SensorParams(miss_probability=1.5)
    with pytest.raises(InputError, match="trim_percent"):
        SensorParams(trim_percent=60.0)
    with pytest.raises(InputError, match="hfov_deg"):
        CameraParams(hfov_deg=200.0)
