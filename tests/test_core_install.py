"""The core install: `pip install semantic-map` without extras runs the mapping API, and a command that needs an
extra says which in one line (exit 2).

Builds a venv from requirements/core.txt (uv when the dev install has it, else pip; both cache the wheels), installs
the package itself without deps, and runs the API there in a subprocess, away from the source tree.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("rosbags", "mujoco", "open3d", "matplotlib", "dask", "distributed")

API_SCRIPT = textwrap.dedent(
    """
    import importlib.util, sys
    from pathlib import Path
    import semantic_map
    from semantic_map import (Detection, MissingExtraError, SemanticMap, evaluate_places, format_tables,
                              load_model_set, load_places, train_model_set)

    heavy = sys.argv[2].split(",")
    assert [m for m in heavy if importlib.util.find_spec(m) is not None] == [], "an extra is installed"
    places = load_places(Path(sys.argv[1]) / "datasets" / "places")
    office = next(p for p in places if p.place_id == "office_01")
    smap = SemanticMap()
    for k, o in enumerate(office.objects):
        smap.add(Detection(label=o.label, position=o.position, score=0.9, stamp=float(k)))
    assert {o.label for o in smap.objects} == {o.label for o in office.objects}  # fused, none lost
    assert len(smap.objects) <= len(office.objects)
    assert smap.groups and all(set(g.objects) <= {o.id for o in smap.objects} for g in smap.groups)
    assert [p.type for p in smap.places] == ["office"], smap.places
    text = smap.to_json()
    assert SemanticMap.from_json(text).to_json() == text
    assert train_model_set(places).bundle("constrained") is not None
    try:
        import semantic_map.sim.tabletop.world  # noqa: F401
    except MissingExtraError as exc:
        assert isinstance(exc, ImportError)
        print(exc)
    print(format_tables(evaluate_places(places, load_model_set())))
    loaded = sorted(m for m in sys.modules if m.split(".")[0] in heavy)
    assert loaded == [], loaded
    """
)


def _run(
    cmd: list[str | Path], cwd: Path | None = None, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    argv = [str(c) for c in cmd]
    return subprocess.run(argv, capture_output=True, text=True, timeout=300, check=False, cwd=cwd, env=env)


@pytest.fixture(scope="module")
def core_venv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    venv = tmp_path_factory.mktemp("core") / "venv"
    uv = Path(sys.executable).parent / "uv"
    lock = ROOT / "requirements" / "core.txt"
    if uv.exists():
        install = [uv, "pip", "install", "--quiet", "--python", venv / "bin" / "python"]
        steps = [[uv, "venv", "--quiet", "--python", sys.executable, venv], [*install, "-r", lock]]
    else:
        install = [venv / "bin" / "python", "-m", "pip", "install", "--quiet"]
        steps = [[sys.executable, "-m", "venv", venv], [*install, "-r", lock]]
    steps.append([*install, "--no-deps", ROOT])
    shutil.rmtree(ROOT / "build", ignore_errors=True)  # setuptools' staging folder: a stale one ships stale modules
    for step in steps:
        done = _run(step)
        assert done.returncode == 0, f"{step}: {done.stderr[-2000:]}"
    return venv


def _env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}


@pytest.mark.slow
def test_core_api_runs_without_extras(core_venv: Path, tmp_path: Path) -> None:
    done = _run([core_venv / "bin" / "python", "-c", API_SCRIPT, ROOT, ",".join(HEAVY)], cwd=tmp_path, env=_env())
    assert done.returncode == 0, done.stderr[-3000:]
    from semantic_map import evaluate_places, format_tables, load_model_set, load_places

    tables = format_tables(evaluate_places(load_places(ROOT / "datasets" / "places"), load_model_set()))
    assert done.stdout == (
        "'semantic_map.sim.tabletop' needs the sim extra: pip install 'semantic-map[sim]'\n" + tables + "\n"
    )  # the same Tables I-IV as the full install


@pytest.mark.slow
def test_core_has_no_heavy_module(core_venv: Path, tmp_path: Path) -> None:
    for module in HEAVY:
        done = _run([core_venv / "bin" / "python", "-c", f"import {module}"], cwd=tmp_path, env=_env())
        assert done.returncode != 0 and "ModuleNotFoundError" in done.stderr, module


@pytest.mark.slow
@pytest.mark.parametrize(
    ("argv", "extra"),
    [
        (["replay", "x.bag"], "ros"),
        (["replay-batch", "x.bag"], "ros"),
        (["simulate", "tabletop", "--seed", "0", "--out", "out"], "sim"),
        (["evaluate", "tabletop", "--seed", "0", "--data", str(ROOT / "datasets" / "tabletop")], "sim"),
    ],
)
def test_command_needing_an_extra_says_so(core_venv: Path, tmp_path: Path, argv: list[str], extra: str) -> None:
    (tmp_path / "x.bag").write_bytes(b"#ROSBAG V2.0\n")
    done = _run([core_venv / "bin" / "semantic-map", *argv], cwd=tmp_path, env=_env())
    what = " ".join(a for a in argv[:2] if not a.endswith(".bag"))
    assert done.returncode == 2, done.stderr
    assert done.stderr == f"error: '{what}' needs the {extra} extra: pip install 'semantic-map[{extra}]'\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.bag"]  # nothing written
