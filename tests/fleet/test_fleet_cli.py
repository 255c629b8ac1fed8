"""``semantic-map replay-batch`` end to end (its own local cluster, in a subprocess), bad input, and the
single-bag commands staying free of dask at import time."""

from __future__ import annotations

import contextlib
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest
from fleet_fixtures import LABEL_MAP, folder_files, sequential_outputs, truncate_copy, write_small_bag

import semantic_map.cli as cli

FLEET_MODULE = "semantic_map.cli.fleet"


def _cli_argv(*args: str) -> list[str]:
    """``python -m semantic_map ...`` once the lead registers the fleet commands; until then the same
    parser with them added."""
    if FLEET_MODULE in cli.COMMAND_MODULES:
        return [sys.executable, "-m", "semantic_map", *args]
    shim = ("import sys, semantic_map.cli as c; "
            f"c.COMMAND_MODULES = (*c.COMMAND_MODULES, {FLEET_MODULE!r}); sys.exit(c.main(sys.argv[1:]))")  # fmt: skip
    return [sys.executable, "-c", shim, *args]


@pytest.fixture()
def fleet_cli(monkeypatch: pytest.MonkeyPatch) -> None:
    """``semantic_map.cli.main`` with the fleet commands registered (in process)."""
    if FLEET_MODULE not in cli.COMMAND_MODULES:
        monkeypatch.setattr(cli, "COMMAND_MODULES", (*cli.COMMAND_MODULES, FLEET_MODULE))


def _main(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            code = cli.main(argv)
    except SystemExit as exc:  # argparse usage errors
        code = int(exc.code or 0)
    return code, capsys.readouterr().err


def test_replay_batch_command_on_a_local_cluster_of_two_workers(tmp_path: Path) -> None:
    runs = tmp_path / "runs"
    runs.mkdir()
    good = write_small_bag(runs / "a.bag", 5)
    truncate_copy(write_small_bag(tmp_path / "b.mcap", 6), runs / "b_cut.mcap", keep=0.7)
    out = tmp_path / "out"
    r = subprocess.run(_cli_argv("replay-batch", str(runs), "--workers", "2", "--out", str(out),
                                 "--label-map", LABEL_MAP, "--markers"),
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 1, r.stderr  # some (one) failed
    assert "Traceback" not in r.stderr
    assert "replay-batch [" in r.stderr and "done, 1 failed, 0 running" in r.stderr  # the progress bar
    assert "1 of 2 bags replayed, 1 failed" in r.stdout and "on 2 workers" in r.stdout
    assert "FAILED  b_cut_mcap: BagError: " in r.stdout
    expected = sequential_outputs(good, tmp_path / "seq", markers=True)
    assert set(expected) == {"a_map.json", "a_map.png", "a_markers.mcap"}
    assert folder_files(out / "a_bag") == expected
    doc = json.loads((out / "report.json").read_text())
    assert [x["status"] for x in doc["results"]] == ["ok", "failed"] and doc["workers"] == 2
    assert (out / "report.csv").read_text().count("\n") == 3  # header + two bags


def test_no_bags_found_is_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str], fleet_cli: None) -> None:
    (tmp_path / "empty").mkdir()
    code, err = _main(["replay-batch", str(tmp_path / "empty")], capsys)
    assert code == 2 and err.startswith("error: no bags found in ") and "metadata.yaml" in err


def test_missing_path_is_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str], fleet_cli: None) -> None:
    code, err = _main(["replay-batch", str(tmp_path / "nope.mcap")], capsys)
    assert code == 2 and "error: " in err and "nope.mcap" in err and "does not exist" in err


@pytest.mark.parametrize(("address", "why"), [("127.0.0.1:8786", "the scheme is missing"),
                                              ("tcp://10.0.0.5", "expected tcp://HOST:PORT"),
                                              ("tcp://127.0.0.1:70000", "out of range")])  # fmt: skip
def test_bad_scheduler_address_is_bad_input(address: str, why: str, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str], fleet_cli: None) -> None:  # fmt: skip
    (tmp_path / "x.mcap").write_bytes(b"not read: the address is checked first")
    code, err = _main(["replay-batch", str(tmp_path / "x.mcap"), "--scheduler", address], capsys)
    assert code == 2 and err.startswith(f"error: --scheduler {address!r}") and why in err


@pytest.mark.parametrize(("args", "why"), [
    (["--workers", "0"], "argument --workers: invalid value 0: expected a positive integer"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"], "not allowed with argument"),
    (["--retries", "-1"], "argument --retries: invalid value -1"),
    (["--min-score", "1.5"], "argument --min-score: invalid value '1.5': expected a number in [0, 1]"),
    (["--models", "no_such_models.json"], "no_such_models.json"),
    (["--label-map", "no_such_map.yaml"], "no_such_map.yaml"),
])  # fmt: skip
def test_bad_options_are_bad_input(args: list[str], why: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                   fleet_cli: None) -> None:  # fmt: skip
    (tmp_path / "x.mcap").write_bytes(b"never replayed")
    code, err = _main(["replay-batch", str(tmp_path / "x.mcap"), *args], capsys)
    assert code == 2 and "error: " in err and why in err


def test_out_must_be_a_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str], fleet_cli: None) -> None:
    (tmp_path / "x.mcap").write_bytes(b"never replayed")
    (tmp_path / "taken").write_text("a file")
    code, err = _main(["replay-batch", str(tmp_path / "x.mcap"), "--out", str(tmp_path / "taken")], capsys)
    assert code == 2 and "is a file; give a folder" in err


def test_bad_seeds_are_bad_input(capsys: pytest.CaptureFixture[str], fleet_cli: None) -> None:
    code, err = _main(["evaluate", "apartments", "--seeds", "5-2"], capsys)
    assert code == 2 and "invalid seeds '5-2'" in err


def test_single_bag_commands_and_the_parser_do_not_import_dask() -> None:
    code = (
        "import sys, semantic_map, semantic_map.cli.replay, semantic_map.fleet, semantic_map.cli.fleet\n"
        "import semantic_map.cli as c\n"
        f"if {FLEET_MODULE!r} not in c.COMMAND_MODULES: c.COMMAND_MODULES = (*c.COMMAND_MODULES, {FLEET_MODULE!r})\n"
        "c.build_parser().parse_args(['replay-batch', 'x.mcap', '--workers', '2'])\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('dask', 'distributed')))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"
