"""2D detections with a depth camera: every depth encoding, the back-projection, and every bad input a
counted drop or one error line."""

from __future__ import annotations

import io
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from ros_fixtures import T0_NS, tf_msg, toy_bundle, write_bag

from semantic_map.errors import BagError, InputError
from semantic_map.ros import DropReason, ReplayStats, iter_detections, replay
from semantic_map.ros.depth import CameraIntrinsics, box_points, decode_png16, decode_png16_numpy, encode_png16
from semantic_map.ros.msgdefs import CAMERA_INFO, DETECTION2D_ARRAY, TF_MESSAGE
from semantic_map.ros.msgs2d import DepthEncoding, camera_info_msg, depth_msg, depth_msgtype, detection2d_array_msg

W, H = 64, 48
CAM = CameraIntrinsics(W, H, 50.0, 50.0, 31.5, 23.5)
OPTICAL_IN_MAP = (1.0, 2.0, 0.5)  # map -> cam: a pure translation
BOX = (29.5, 19.5, 20.0, 20.0)  # centre u, v, width, height (px): columns 20..39, rows 10..29
FRAMES = 5


def scene_depth(object_m: float = 2.0) -> np.ndarray:
    z = np.full((H, W), 4.0)
    z[10:30, 20:40] = object_m
    return z


def expected_optical(z: float = 2.0, extent: float = 0.05) -> tuple[float, float, float]:
    """By hand: the surface at z (the box's 20th depth percentile), the centre extent / 2 behind it."""
    zc = z + extent / 2
    return ((BOX[0] - CAM.cx) * zc / CAM.fx, (BOX[1] - CAM.cy) * zc / CAM.fy, zc)


def depth2d_bag(path: Path, encoding: DepthEncoding = DepthEncoding.MM16, *, depth: np.ndarray | None = None,
                info: CameraIntrinsics | None = CAM, depth_delay_s: float = 0.0, raw_encoding: str | None = None,
                class_id: object = "desk") -> Path:  # fmt: skip
    """TF map -> cam (static), then FRAMES frames at 10 Hz: depth image, CameraInfo, one 2D box (a desk)."""
    img = scene_depth() if depth is None else depth
    msgs: list[tuple[str, str, int, Any]] = [
        ("/tf_static", TF_MESSAGE, T0_NS - 10_000, lambda s: tf_msg(s, "map", "cam", T0_NS, OPTICAL_IN_MAP))
    ]
    dtype = depth_msgtype(encoding)
    for k in range(FRAMES):
        t = T0_NS + k * 100_000_000
        td = t + round(depth_delay_s * 1e9)

        def dmsg(s: Any, td: int = td) -> Any:
            m = depth_msg(s, td, "cam", img, encoding)
            if raw_encoding is not None:
                m.encoding = raw_encoding
            return m

        msgs.append(("/camera/depth/image_raw", dtype, td + 1_000_000, dmsg))
        if info is not None:
            msgs.append(("/camera/depth/camera_info", CAMERA_INFO, t + 1_000_001,
                         lambda s, t=t: camera_info_msg(s, t, "cam", info)))  # fmt: skip
        msgs.append(("/yolo/detections", DETECTION2D_ARRAY, t + 30_000_000,
                     lambda s, t=t: detection2d_array_msg(s, t, "cam", [(class_id, 0.9, *BOX)])))  # fmt: skip
    msgs.sort(key=lambda m: m[2])
    return write_bag(path, msgs)


def detections(path: Path, **kw: Any) -> tuple[list[Any], ReplayStats]:
    st = ReplayStats()
    return list(iter_detections(path, stats=st, label_map="vocabulary", **kw)), st


@pytest.mark.parametrize("encoding", list(DepthEncoding))
@pytest.mark.parametrize("suffix", [".mcap", ".bag"])
def test_every_encoding_places_the_box_where_the_hand_computation_does(tmp_path, encoding, suffix):
    from semantic_map.ros.label_map import vocabulary_ids

    cid: object = vocabulary_ids()["desk"] if suffix == ".bag" else "desk"  # ROS 1: int64 ids
    path = depth2d_bag(tmp_path / f"d{suffix}", encoding, class_id=cid)
    dets, st = detections(path)
    assert len(dets) == FRAMES and st.dropped_total == 0, st.as_dict()
    want = np.add(expected_optical(), OPTICAL_IN_MAP)
    for d in dets:
        assert d.label == "desk"
        assert np.allclose(d.position, want, atol=1e-6), (d.position, want)
        assert d.box is not None and np.allclose(d.box.size_xyz_m, (0.8, 0.8, 0.05), atol=1e-6)


def test_back_projection_against_a_hand_computed_point():
    z = scene_depth()
    z[15:25, 25:35][::2] = np.nan  # holes: the percentile of the rest is still the object
    z[12, 22:24] = 0.5  # a foreground speck (2 of the box's 350 valid pixels) is ignored
    res = box_points(z, CAM, np.array([BOX, (5.0, 5.0, 4.0, 4.0)]))
    assert res.ok.tolist() == [True, True]
    x, y, zc = res.centre_m[0]
    # u = 29.5, v = 19.5, z = 2 m, extent = the 0.05 m default (flat surface): x = (29.5 - 31.5) * 2.025 / 50
    assert (x, y, zc) == pytest.approx((-0.081, -0.162, 2.025), abs=1e-12)
    assert res.size_m[0] == pytest.approx((0.8, 0.8, 0.05), abs=1e-12)
    assert res.centre_m[1][2] == pytest.approx(4.0 + 0.025)  # the background box


def test_depth_extent_is_twice_the_interquartile_range_and_the_surface_a_low_percentile():
    z = np.tile(np.linspace(2.0, 2.4, W), (H, 1))  # a slanted surface
    res = box_points(z, CAM, np.array([(31.5, 23.5, 40.0, 40.0)]), max_samples=40 * 40)  # every pixel
    cols = z[0, 12:52]  # u in [11.5, 51.5] -> columns 12..51
    span = 2 * (np.percentile(cols, 75) - np.percentile(cols, 25))
    assert span == pytest.approx(cols[-1] - cols[0], rel=0.03)  # a uniform spread: twice its IQR spans it
    assert res.size_m[0][2] == pytest.approx(span, rel=1e-9)
    assert res.centre_m[0][2] == pytest.approx(np.percentile(cols, 20) + span / 2, rel=1e-9)


def test_a_big_box_is_read_on_a_regular_grid_of_its_pixels():
    rng = np.random.default_rng(5)
    z = 2.0 + rng.gamma(2.0, 0.1, (H, W))  # rough, skewed depths: every pixel different
    z[rng.random((H, W)) < 0.1] = np.nan
    box = np.array([(31.5, 23.5, 60.0, 44.0)])  # columns 2..61, rows 2..45: 2640 pixels
    full = box_points(z, CAM, box, max_samples=10_000)
    grid = box_points(z, CAM, box, max_samples=300)  # stride ceil(sqrt(2640 / 300)) = 3
    pix = z[2:46:3, 2:62:3]
    pix = pix[np.isfinite(pix)]
    q25, q20, q75 = np.percentile(pix, (25, 20, 75))
    assert grid.size_m[0][2] == pytest.approx(2 * (q75 - q25), rel=1e-9)
    assert grid.centre_m[0][2] == pytest.approx(q20 + (q75 - q25), rel=1e-9)
    assert not np.allclose(grid.centre_m, full.centre_m, rtol=0, atol=1e-9)  # it did sample
    assert np.allclose(grid.centre_m, full.centre_m, rtol=0, atol=0.01)  # and the statistic barely moves


def test_the_background_behind_an_object_does_not_pull_its_depth():
    z = np.full((H, W), 4.0)  # a desk: top rows and two legs at 2 m, the wall behind seen between them
    z[10:14, 20:40] = 2.0
    z[14:30, 20:23] = 2.0
    z[14:30, 37:40] = 2.0
    res = box_points(z, CAM, np.array([BOX]))
    assert res.centre_m[0][2] < 2.5  # the median (4 m: the wall) would put the desk on the wall


def test_png_decoders_undo_every_filter_pillow_uses():
    from PIL import Image

    rng = np.random.default_rng(3)
    img = (np.add.outer(np.arange(H) * 37, np.arange(W) * 11) + rng.integers(0, 50, (H, W))).astype(np.uint16)
    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG", optimize=True)
    for decode in (decode_png16, decode_png16_numpy):
        assert np.array_equal(decode(buf.getvalue()), img)
        assert np.array_equal(decode(encode_png16(img)), img)
    with pytest.raises(BagError, match="not a PNG"):
        decode_png16(b"nope")


def test_nan_depths_are_counted_drops(tmp_path):
    z = scene_depth()
    z[:, :] = np.nan
    dets, st = detections(depth2d_bag(tmp_path / "nan.mcap", DepthEncoding.M32, depth=z))
    assert dets == [] and st.dropped[DropReason.NO_VALID_DEPTH] == FRAMES
    assert st.detections_seen == FRAMES


def test_depth_of_another_size_than_camera_info_is_a_counted_drop(tmp_path, caplog):
    small = CameraIntrinsics(32, 24, 25.0, 25.0, 15.5, 11.5)
    dets, st = detections(depth2d_bag(tmp_path / "size.mcap", info=small))
    assert dets == [] and st.dropped[DropReason.DEPTH_SIZE_MISMATCH] == FRAMES
    assert "64x48 pixels, but CameraInfo says 32x24" in caplog.text


def test_unknown_encoding_is_a_counted_drop(tmp_path, caplog):
    dets, st = detections(depth2d_bag(tmp_path / "enc.mcap", raw_encoding="rgb8"))
    assert dets == [] and st.dropped[DropReason.BAD_DEPTH_IMAGE] == FRAMES
    assert "encoding 'rgb8' is not supported" in caplog.text


def test_depth_outside_the_tolerance_is_no_depth_unless_the_tolerance_allows_it(tmp_path):
    path = depth2d_bag(tmp_path / "late.mcap", depth_delay_s=0.03)
    dets, st = detections(path, depth_tolerance_s=0.01)
    assert dets == [] and st.dropped[DropReason.NO_DEPTH] == FRAMES
    dets, st = detections(path, depth_tolerance_s=0.04)
    assert len(dets) == FRAMES and st.dropped_total == 0
    with pytest.raises(InputError, match="depth_tolerance_s"):
        detections(path, depth_tolerance_s=-1)


def test_missing_camera_info_is_an_error_naming_the_option(tmp_path):
    with pytest.raises(BagError, match=r"CameraInfo.*--camera-info"):
        detections(depth2d_bag(tmp_path / "noinfo.mcap", info=None))


def test_named_topics_are_checked(tmp_path):
    path = depth2d_bag(tmp_path / "n.mcap")
    with pytest.raises(BagError, match=r"--depth.*carries vision_msgs/msg/Detection2DArray"):
        detections(path, depth_topic="/yolo/detections")
    dets, _ = detections(path, detections2d_topic="/yolo/detections", depth_topic="/camera/depth/image_raw",
                         camera_info_topic="/camera/depth/camera_info")  # fmt: skip
    assert len(dets) == FRAMES


def test_replay_builds_a_map_of_the_object(tmp_path):
    st = ReplayStats()
    smap = replay(depth2d_bag(tmp_path / "m.mcap", DepthEncoding.COMPRESSED), models=toy_bundle(), stats=st,
                  label_map="vocabulary")  # fmt: skip
    assert [o.label for o in smap.objects] == ["desk"]
    assert math.dist(smap.objects[0].position, np.add(expected_optical(), OPTICAL_IN_MAP)) < 1e-6


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "semantic_map", "replay", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120)  # fmt: skip


def test_cli_replays_2d_detections_and_rejects_a_bag_without_camera_info(tmp_path):
    good = depth2d_bag(tmp_path / "good.mcap", DepthEncoding.COMPRESSED)
    r = _cli(str(good), "--label-map", "vocabulary", "--detections2d", "/yolo/detections", "--depth",
             "/camera/depth/image_raw", "--camera-info", "/camera/depth/camera_info", "--depth-tolerance", "0.02",
             "--out", str(tmp_path / "m.json"), cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert f"{FRAMES} of {FRAMES} detections used" in r.stdout + r.stderr
    bad = depth2d_bag(tmp_path / "bad.mcap", info=None)
    r = _cli(str(bad), "--out", str(tmp_path / "b.json"), cwd=tmp_path)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "--camera-info" in lines[0], r.stderr
    r = _cli(str(good), "--depth-tolerance", "-1", cwd=tmp_path)
    assert r.returncode == 2 and "error" in r.stderr and "Traceback" not in r.stderr
