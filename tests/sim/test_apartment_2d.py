"""The apartment recorded as 2D boxes + depth image + CameraInfo replays to where its 3D twin's detections lie."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.sim.apartment.params import RecordParams
from semantic_map.sim.apartment.record2d import target_boxes

FRAMES = 8


def _run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    return subprocess.run([sys.executable, "-m", "semantic_map", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=300, env=env)  # fmt: skip


def test_target_boxes_are_the_pixel_bounds_of_each_target():
    t = np.full((6, 8), -1)
    t[1:3, 2:5] = 0
    t[4, 7] = 2
    b = target_boxes(t, 3)
    assert b.tolist() == [[2, 4, 1, 2], [-1, -1, -1, -1], [7, 7, 4, 4]]


def test_record_params_check_the_2d_options():
    with pytest.raises(InputError, match="detections must be '3d' or '2d'"):
        RecordParams(detections="4d")
    with pytest.raises(InputError, match="depth_scale"):
        RecordParams(depth_scale=0)


def test_2d_recording_replays_onto_its_3d_twin(tmp_path):
    from semantic_map.ros import ReplayStats, iter_detections
    from semantic_map.ros.msgdefs import CAMERA_INFO, DETECTION2D_ARRAY, DETECTION3D_ARRAY, IMAGE
    from semantic_map.ros.reader import BagReader

    r = _run("simulate", "apartment", "--seed", "2", "--small", "--out", "r2.mcap", "--frames", str(FRAMES),
             "--detections", "2d", "--depth-scale", "4", "--quiet", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    r = _run("simulate", "apartment", "--seed", "2", "--small", "--out", "r3.mcap", "--frames", str(FRAMES),
             "--quiet", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    with BagReader(tmp_path / "r2.mcap") as bag:
        types = {t.name: (t.msgtype, t.count) for t in bag.topics}
    assert types["/detections"] == (DETECTION2D_ARRAY, FRAMES)
    assert types["/camera/depth/image_raw"] == (IMAGE, FRAMES)
    assert types["/camera/depth/camera_info"] == (CAMERA_INFO, FRAMES)
    assert DETECTION3D_ARRAY not in {m for m, _ in types.values()}

    def by_stamp(path: Path) -> tuple[dict[float, list], ReplayStats]:
        st = ReplayStats()
        out = defaultdict(list)
        for d in iter_detections(path, stats=st, label_map="vocabulary"):
            out[round(d.stamp, 6)].append(d)
        return out, st

    d2, st2 = by_stamp(tmp_path / "r2.mcap")
    d3, st3 = by_stamp(tmp_path / "r3.mcap")
    n3 = sum(len(v) for v in d3.values())
    assert n3 >= 10  # enough detections for the frame-by-frame comparison to mean something
    gaps = []
    for stamp, dets in d3.items():  # the same detector draws: the same detections, frame by frame
        for d in dets:
            twins = [e for e in d2.get(stamp, []) if e.label == d.label]
            if twins:
                gaps.append(min(math.dist(d.position, e.position) for e in twins))
    assert len(gaps) >= 0.9 * n3, (len(gaps), n3, st2.as_dict())
    assert float(np.median(gaps)) < 0.25, sorted(gaps)
    assert st2.detections_seen == st3.detections_seen


def test_bad_depth_scale_exits_2(tmp_path):
    r = _run("simulate", "apartment", "--seed", "2", "--small", "--out", "r.mcap", "--frames", "2", "--detections",
             "2d", "--depth-scale", "0", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 2 and "error: " in r.stderr and "depth_scale" in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "r.mcap").exists()
