"""A YAML syntax error in a label map (or a bag's metadata.yaml) is one line: file:line:column and the
problem, not PyYAML's seven-line report."""

import subprocess
import sys
from pathlib import Path

import pytest

from semantic_map.errors import BagError, DataFormatError
from semantic_map.ros.label_map import load_label_map
from semantic_map.ros.reader import BagReader

BAG = Path(__file__).resolve().parents[2] / "datasets" / "bags" / "office_kitchen.mcap"
BAD_YAML = "classes:\n  1: chair\n  2: [desk\n  3: mug\n"


def test_a_yaml_error_is_one_line_with_line_and_column(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(BAD_YAML)
    with pytest.raises(DataFormatError) as err:
        load_label_map(path)
    message = str(err.value)
    assert "\n" not in message
    assert message.startswith(f"{path}:4:4: ") and "not valid YAML: expected ',' or ']', but got ':'" in message


def test_a_yaml_error_from_replay_is_one_error_line(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(BAD_YAML)
    run = subprocess.run([sys.executable, "-m", "semantic_map", "replay", str(BAG), "--label-map", str(path),
                          "--out", str(tmp_path / "o.json"), "--quiet"], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert run.stderr.startswith(f"error: {path}:4:4: ") and run.stderr.count("\n") == 1, run.stderr


def test_a_damaged_metadata_yaml_is_one_line(tmp_path):
    bag = tmp_path / "run"
    bag.mkdir()
    (bag / "metadata.yaml").write_text("rosbag2_bagfile_information:\n  version: [5\n  storage: x\n")
    (bag / "run_0.db3").write_bytes(b"")
    with pytest.raises(BagError) as err:
        BagReader(bag).open()
    message = str(err.value)
    assert "\n" not in message and f"{bag / 'metadata.yaml'}:3:" in message
