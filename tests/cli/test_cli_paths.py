"""A path the user gives that cannot be made ends in one `error:` line and exit 2, never a traceback."""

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
