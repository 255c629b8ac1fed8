"""Bad input to `semantic-map replay` that used to get through: each ends in one `error:` line and exit 2
(or a counted, reported drop), never a traceback, a hang or a left-over temporary file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest
from ros_fixtures import T0_NS, det_array, simple_bag, tf_msg, write_bag

from semantic_map.ros import ReplayStats, replay
from semantic_map.ros.msgdefs import DETECTION3D_ARRAY, TF_MESSAGE
from semantic_map.ros.summary import DropReason, format_summary


def cli(*args, cwd, timeout=60):
    return subprocess.run([sys.executable, "-m", "semantic_map", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=timeout)  # fmt: skip


def one_error(run):
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr
    lines = [line for line in run.stderr.splitlines() if line.startswith("error: ")]
    assert len(lines) == 1, run.stderr
    return lines[0]


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    return simple_bag(tmp_path_factory.mktemp("bad_input") / "run.mcap", frames=10)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--tf-wait", "1e300"], "argument --tf-wait: invalid value '1e300': expected a number in (0, 1e+06] seconds"),
        (["--tf-wait", "nan"], "argument --tf-wait: invalid value 'nan'"),
        (["--min-score", "2"], "argument --min-score: invalid value '2': expected a number in [0, 1]"),
        (["--min-score=-inf"], "argument --min-score: invalid value '-inf'"),
    ],
)
def test_number_options_are_checked_where_parsed_and_name_the_flag(bag, tmp_path, args, needle):
    line = one_error(cli("replay", str(bag), "--out", "m.json", *args, cwd=tmp_path))
    assert needle in line
    assert "tf_wait_s" not in line and "min_score" not in line
    assert not (tmp_path / "m.json").exists()


def test_an_api_wait_too_long_for_nanoseconds_is_an_input_error(bag):
    from semantic_map.errors import InputError

    with pytest.raises(InputError, match=r"tf_wait_s must be a positive number of seconds up to 1e\+06, got 1e\+300"):
        replay(bag, tf_wait_s=1e300)


def test_a_label_map_that_is_not_utf8(bag, tmp_path):
    (tmp_path / "labels.yaml").write_bytes(b"desk: d\xe9sk\n")
    line = one_error(cli("replay", str(bag), "--label-map", "labels.yaml", "--out", "m.json", cwd=tmp_path))
    assert "labels.yaml" in line and "is not UTF-8 text (byte 7" in line


def test_a_label_map_with_a_string_passthrough_or_a_duplicate_key(bag, tmp_path):
    (tmp_path / "a.yaml").write_text('format: semantic_map.label_map/1\npassthrough: "false"\nmap: {7: desk}\n')
    line = one_error(cli("replay", str(bag), "--label-map", "a.yaml", "--out", "m.json", cwd=tmp_path))
    assert "field 'passthrough': expected true or false, got 'false'" in line
    (tmp_path / "b.yaml").write_text("desk: desk\nchair: chair\ndesk: monitor\n")
    line = one_error(cli("replay", str(bag), "--label-map", "b.yaml", "--out", "m.json", cwd=tmp_path))
    assert "b.yaml: field 'desk': appears twice in one mapping (line 3, first at line 1)" in line


def test_a_fifo_or_a_device_is_no_bag(tmp_path):
    os.mkfifo(tmp_path / "fifo.bag")
    (tmp_path / "zero.mcap").symlink_to("/dev/zero")
    line = one_error(cli("replay", "fifo.bag", "--out", "m.json", cwd=tmp_path, timeout=20))
    assert line == ("error: bag 'fifo.bag' is a named pipe (FIFO), not a regular file; give a bag file or a ROS 2 "
                    "bag folder")
    line = one_error(cli("replay", "zero.mcap", "--out", "m.json", cwd=tmp_path, timeout=20))
    assert "bag 'zero.mcap' is a device, not a regular file" in line


def test_a_fifo_inside_a_ros2_bag_folder(tmp_path, bag):
    folder = tmp_path / "run2"
    folder.mkdir()
    os.mkfifo(folder / "run2_0.mcap")
    line = one_error(cli("replay", "run2", "--out", "m.json", cwd=tmp_path, timeout=20))
    assert "run2_0.mcap' is a named pipe (FIFO), not a regular file" in line


def test_detections_in_an_unknown_frame_are_their_own_drop_reason(tmp_path):
    msgs = [("/tf_static", TF_MESSAGE, T0_NS, lambda s: tf_msg(s, "base_link", "camera", T0_NS, (0, 0, 1)))]
    for k in range(20):
        t = T0_NS + k * 100_000_000
        msgs.append(("/tf", TF_MESSAGE, t + 10, lambda s, t=t: tf_msg(s, "map", "base_link", t)))
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 20,
                     lambda s, t=t: det_array(s, t, "camera", [("desk", 0.9, (1, 0, 0))])))  # fmt: skip
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 30,
                     lambda s, t=t: det_array(s, t, "kinect_rgb", [("chair", 0.9, (1, 0, 0))])))  # fmt: skip
    bag = write_bag(tmp_path / "frames.mcap", msgs)
    stats = ReplayStats()
    replay(bag, stats=stats)
    assert stats.detections_used == 20
    assert stats.dropped == {DropReason.UNKNOWN_FRAME: 20}
    assert stats.unknown_frames == {"kinect_rgb": 20}
    assert "unknown_frame 20 [kinect_rgb: 20]" in format_summary(stats)
    assert stats.as_dict()["unknown_frames"] == {"kinect_rgb": 20}


_SLOW_WRITE = """
import sys, time
import semantic_map.ros.markers as markers
from semantic_map.atomic import atomic_path

def slow(path, doc, stamp_ns):
    with atomic_path(path) as tmp:
        tmp.mkdir()
        (tmp / "part.mcap").write_bytes(b"x")
        print("writing", flush=True)
        time.sleep(60)

markers.write_marker_bag = slow
from semantic_map.cli import main
raise SystemExit(main(sys.argv[1:]))
"""


def test_sigterm_during_replay_leaves_no_temporary_files(bag, tmp_path):
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_WRITE, "replay", str(bag), "--markers", "m.mcap", "--quiet"],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "writing"
        assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")]  # the write is under way
        proc.send_signal(signal.SIGTERM)
        _out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143, err
    assert "Traceback" not in err and "error: terminated" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # the temporary folder is gone, nothing half-written


def test_mostly_unmapped_detections_warn_once_and_name_the_likely_map(tmp_path, caplog):
    # vocabulary ids (0 desk, 1 office_chair, ...) read with the COCO map: 0 is no COCO id, 1 is a person
    path = simple_bag(tmp_path / "ids.mcap", frames=10, labels=("0", "1", "2"))
    stats = ReplayStats()
    with caplog.at_level("WARNING", logger="semantic_map.ros"):
        replay(path, stats=stats, label_map="coco80")
    warnings = [r.getMessage() for r in caplog.records if "does not map" in r.getMessage()]
    assert warnings == ["33 of 33 detections (100 %) have class ids the label map 'coco80' does not map; the shipped "
                        "map 'vocabulary' maps 33: replay with --label-map vocabulary"]  # fmt: skip
    caplog.clear()
    with caplog.at_level("WARNING", logger="semantic_map.ros"):
        replay(path, stats=ReplayStats(), label_map="vocabulary")
    assert not [r for r in caplog.records if "does not map" in r.getMessage()]


def test_a_bag_without_vision_info_uses_coco80(tmp_path):
    path = simple_bag(tmp_path / "plain.mcap", frames=3, labels=("bottle",))
    stats = ReplayStats()
    replay(path, stats=stats)
    assert stats.label_map == "coco80" and stats.detections_used == 4
