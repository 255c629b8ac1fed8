"""The optional extras: the one error for a missing one, and what is not a missing extra."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from semantic_map import extras
from semantic_map.cli import main
from semantic_map.errors import MissingExtraError, SemanticMapError
from semantic_map.extras import Extra, extra_for_import_error, import_extra, require

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def without_rosbags(monkeypatch: pytest.MonkeyPatch) -> None:
    real = importlib.util.find_spec

    def find_spec(name: str, package: str | None = None):  # type: ignore[no-untyped-def]
        return None if name.split(".")[0] == "rosbags" else real(name, package)

    monkeypatch.setattr(extras.importlib.util, "find_spec", find_spec)


def test_missing_extra_error_is_both_families() -> None:
    exc = MissingExtraError("ros", "replay")
    assert isinstance(exc, SemanticMapError) and isinstance(exc, ImportError)
    assert str(exc) == "'replay' needs the ros extra: pip install 'semantic-map[ros]'"


def test_require_names_the_first_missing_extra(without_rosbags: None) -> None:
    require("x", Extra.SIM)  # installed here: nothing raised
    with pytest.raises(MissingExtraError, match=r"^'x' needs the ros extra: pip install 'semantic-map\[ros\]'$"):
        require("x", Extra.SIM, Extra.ROS)


def test_an_installed_module_failing_inside_is_not_a_missing_extra() -> None:
    assert extra_for_import_error(ImportError("broken", name="mujoco")) is None  # mujoco is installed here
    assert extra_for_import_error(ImportError("no", name="not_an_extra_module")) is None


def test_import_extra_raises_missing_extra_for_an_absent_module(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(extras._EXTRA_OF_MODULE, "semantic_map_absent_module", Extra.ROS)
    with pytest.raises(MissingExtraError, match=r"^'semantic_map.ros' needs the ros extra") as info:
        import_extra("semantic_map_absent_module", Extra.ROS, "semantic_map.ros")
    assert isinstance(info.value.__cause__, ModuleNotFoundError)
    assert import_extra("json", Extra.ROS, "x").__name__ == "json"


def test_cli_command_missing_its_extra_prints_one_line_and_writes_nothing(
    without_rosbags: None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = tmp_path / "x.bag"
    bag.write_bytes(b"#ROSBAG V2.0\n")
    assert main(["replay", str(bag), "--out", str(tmp_path / "out" / "map.json")]) == 2
    assert capsys.readouterr().err == "error: 'replay' needs the ros extra: pip install 'semantic-map[ros]'\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.bag"]


def test_unbounded_requirements_drop_the_bounds_and_expand_all() -> None:
    spec = importlib.util.spec_from_file_location("unbounded", ROOT / "tools" / "unbounded_requirements.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    names = mod.unbounded(["all", "dev"])
    assert {"numpy", "rosbags", "mujoco", "open3d", "dask", "distributed", "matplotlib", "pytest"} <= set(names)
    assert not any(c in n for n in names for c in "<>=,") and "semantic-map" not in names
    assert "mujoco" not in mod.unbounded([])
    with pytest.raises(SystemExit, match="no extra 'nope'"):
        mod.unbounded(["nope"])
