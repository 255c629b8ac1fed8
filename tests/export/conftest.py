"""The example bag replayed once through the CLI, with every export output the replay can write."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
BAG = ROOT / "datasets" / "bags" / "office_kitchen.mcap"
HAS_RERUN = importlib.util.find_spec("rerun") is not None


def run_cli(*args: str, prelude: str = "") -> subprocess.CompletedProcess[str]:
    """``semantic-map ARGS`` in a fresh interpreter; ``prelude`` runs first (e.g. to hide a module)."""
    code = f"{prelude}\nimport sys\nfrom semantic_map.cli import main\nsys.exit(main({list(args)!r}))"
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=600)


@pytest.fixture(scope="session")
def example_replay(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    if not BAG.is_file():
        pytest.skip("no example bag")
    d = tmp_path_factory.mktemp("example_replay")
    args = ["replay", str(BAG), "--label-map", "vocabulary", "--out", str(d / "map.json"),
            "--graph", str(d / "map.graphml"), "--quiet"]  # fmt: skip
    if HAS_RERUN:
        args += ["--rerun", str(d / "map.rrd")]
    res = run_cli(*args)
    assert res.returncode == 0, res.stderr
    return {"dir": d, "doc": json.loads((d / "map.json").read_text()), "stdout": res.stdout}
