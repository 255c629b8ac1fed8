"""Batches on a real LocalCluster of two worker processes (one cluster for the module, closed at the end):
the same maps as sequential ``replay``, byte for byte; a corrupt bag reported while the rest succeed; a
worker killed mid-task and its task retried; unexpected errors retried then reported; apartments."""

from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import json
import os
import signal
import subprocess
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fleet_fixtures import (
    LABEL_MAP,
    folder_files,
    live_children,
    sequential_outputs,
    truncate_copy,
    write_small_bag,
)

import semantic_map.cli as cli
from semantic_map.fleet import CSV_COLUMNS, batch_client, replay_many
from semantic_map.fleet.progress import BatchProgress
from semantic_map.fleet.runner import new_batch_id, run_tasks

FLEET_MODULE = "semantic_map.cli.fleet"


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    with batch_client(workers=2, retries=2) as c:
        assert len(c.nthreads()) == 2 and set(c.nthreads().values()) == {1}
        assert all(addr.startswith("tcp://127.0.0.1:") for addr in c.nthreads())
        yield c
    assert not live_children(), "the cluster left processes behind"


@pytest.fixture(scope="module")
def bags(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("fleet_bags")
    (d / "other").mkdir()
    b = {
        "mcap": write_small_bag(d / "walk.mcap", 1),
        "ros1": write_small_bag(d / "walk.bag", 2),
        "sqlite3": write_small_bag(d / "walk_sqlite3", 3),
        "same_name": write_small_bag(d / "other" / "walk.mcap", 4),  # same file name, other folder
    }
    b["corrupt"] = truncate_copy(b["mcap"], d / "cut.mcap")
    return b


@pytest.fixture(scope="module")
def oracle(bags: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> dict[Path, dict[str, bytes]]:
    """Each good bag replayed by the ``replay`` command, one after the other."""
    d = tmp_path_factory.mktemp("sequential")
    return {bag: sequential_outputs(bag, d / key) for key, bag in bags.items() if key != "corrupt"}


def _check_identical(report: Any, out: Path, oracle: dict[Path, dict[str, bytes]]) -> None:
    for r in report.succeeded:
        expected = oracle[Path(r.bag)]
        assert folder_files(out / r.folder) == expected, r.bag
        (map_name,) = (n for n in expected if n.endswith("_map.json"))
        assert r.map_sha256 == hashlib.sha256(expected[map_name]).hexdigest()


def test_batch_equals_sequential_replay_and_reports_the_corrupt_bag(client: Any, bags: dict[str, Path],
                                                                    oracle: dict[Path, dict[str, bytes]],
                                                                    tmp_path: Path) -> None:  # fmt: skip
    out = tmp_path / "out"
    report = replay_many([bags["corrupt"].parent], client, out_dir=out, label_map=LABEL_MAP)
    assert len(report.results) == 5 and report.workers == 2
    assert {Path(r.bag) for r in report.succeeded} == set(oracle)
    (bad,) = report.failed
    assert Path(bad.bag) == bags["corrupt"]
    assert bad.error is not None and bad.error.startswith("BagError: ") and "truncated" in bad.error
    assert not (out / bad.folder).exists() and bad.objects is None and bad.files == ()
    _check_identical(report, out, oracle)
    assert len({r.folder for r in report.results}) == 5  # walk.mcap twice: two folders
    assert {r.worker for r in report.results} <= set(client.nthreads())
    for r in report.succeeded:  # the report's counts are the map's
        doc = json.loads(oracle[Path(r.bag)][next(n for n in oracle[Path(r.bag)] if n.endswith(".json"))])
        assert r.objects == len(doc["objects"]) and r.groups == len(doc["groups"])
        assert [(p.id, p.type) for p in r.places] == [(p["id"], p["type"]) for p in doc["places"]]
        assert r.detections_used is not None and r.detections_seen is not None and r.detections_dropped is not None
        assert r.detections_used + r.detections_dropped == r.detections_seen
        assert r.messages is not None and r.messages > 0 and r.wall_s is not None and r.wall_s > 0
        assert r.files == tuple(f"{r.folder}/{n}" for n in sorted(oracle[Path(r.bag)]))
    doc = json.loads((out / "report.json").read_text())
    assert (doc["bags"], doc["succeeded"], doc["failed"]) == (5, 4, 1)
    assert [row["bag"] for row in doc["results"]] == [r.bag for r in report.results]
    rows = list(csv.DictReader(io.StringIO((out / "report.csv").read_text())))
    assert tuple(rows[0]) == CSV_COLUMNS and len(rows) == 5
    row = next(x for x in rows if x["bag"] == str(bags["corrupt"]))
    assert row["status"] == "failed" and row["error"] == bad.error and row["objects"] == ""


def test_without_out_dir_the_maps_come_back_and_nothing_is_written(client: Any, bags: dict[str, Path],
                                                                  oracle: dict[Path, dict[str, bytes]],
                                                                  tmp_path: Path,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    report = replay_many([bags["ros1"], bags["sqlite3"]], client, label_map=LABEL_MAP)
    for r in report.results:
        expected = oracle[Path(r.bag)]
        (map_name,) = (n for n in expected if n.endswith("_map.json"))
        assert r.ok and r.map_json is not None and r.map_json.encode() == expected[map_name]
    assert list(tmp_path.iterdir()) == []


def _kill_first_attempt(marker: str, delay_s: float) -> Any:
    """A worker plugin: the first task of this batch to start executing anywhere kills its worker process
    (SIGKILL, ``delay_s`` later: mid-replay); ``marker`` records the killed pid, so it happens once."""
    from distributed.diagnostics.plugin import WorkerPlugin

    class KillFirstAttempt(WorkerPlugin):
        name = "semantic-map-test-kill-first-attempt"

        def transition(self, key: Any, start: str, finish: str, *args: Any, **kwargs: Any) -> None:
            if finish != "executing" or not str(key).startswith("semantic_map-"):
                return
            try:
                fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                return
            os.write(fd, str(os.getpid()).encode())
            os.close(fd)
            threading.Timer(delay_s, os.kill, (os.getpid(), signal.SIGKILL)).start()

    return KillFirstAttempt()


def test_a_worker_killed_mid_task_is_replaced_and_its_bag_retried(client: Any, bags: dict[str, Path],
                                                                 oracle: dict[Path, dict[str, bytes]],
                                                                 tmp_path: Path) -> None:  # fmt: skip
    marker = tmp_path / "killed.pid"
    plugin = _kill_first_attempt(str(marker), delay_s=0.25)
    client.register_plugin(plugin)
    try:
        out = tmp_path / "out"
        report = replay_many([bags["mcap"], bags["same_name"]], client, out_dir=out, label_map=LABEL_MAP)
    finally:
        client.unregister_worker_plugin(plugin.name)
    killed = int(marker.read_text())
    with pytest.raises(ProcessLookupError):
        os.kill(killed, 0)  # that worker process is gone
    assert [r.ok for r in report.results] == [True, True], [r.error for r in report.results]
    retried = [r for r in report.results if r.attempts > 1]
    assert len(retried) == 1 and retried[0].attempts == 2 and retried[0].pid != killed
    _check_identical(report, out, oracle)
    client.wait_for_workers(2, timeout=60)  # the nanny restarted the killed worker


def test_an_unexpected_error_is_retried_by_dask_then_reported(client: Any, tmp_path: Path) -> None:
    attempts_dir = str(tmp_path)

    def flaky(item: tuple[str, int]) -> None:  # a local function: pickled by value for the workers
        import os as _os
        import uuid as _uuid

        from semantic_map.fleet.tasks import announce_start

        announce_start(*item)
        open(_os.path.join(attempts_dir, _uuid.uuid4().hex), "w").close()
        raise RuntimeError(f"boom in task {item[1]}")

    errors: dict[int, BaseException] = {}
    batch = new_batch_id()
    with BatchProgress(1, "test", enabled=False) as bar:
        run_tasks(client, flaky, [(batch, 0)], batch=batch, names=["t0"], bar=bar, on_result=lambda i, v: True,
                  on_error=errors.__setitem__, retries=1)  # fmt: skip
        assert (bar.done, bar.failed, bar.running) == (0, 1, 0)
    assert isinstance(errors[0], RuntimeError) and "boom in task 0" in str(errors[0])
    assert len(list(tmp_path.iterdir())) == 2  # the first attempt and one retry


def _small_settings() -> Any:
    from dataclasses import replace

    from semantic_map.sim.apartment.params import small_apartment
    from semantic_map.sim.apartment.simulate import SimulationSettings

    return replace(SimulationSettings(), apartment=small_apartment())


def _cli_argv(*args: str) -> list[str]:
    """``python -m semantic_map ...`` once the lead registers the fleet commands; until then the same
    parser with them added."""
    if FLEET_MODULE in cli.COMMAND_MODULES:
        return [sys.executable, "-m", "semantic_map", *args]
    shim = ("import sys, semantic_map.cli as c; "
            f"c.COMMAND_MODULES = (*c.COMMAND_MODULES, {FLEET_MODULE!r}); sys.exit(c.main(sys.argv[1:]))")  # fmt: skip
    return [sys.executable, "-c", shim, *args]


def test_cli_on_an_existing_cluster_via_scheduler(client: Any, bags: dict[str, Path],
                                                 oracle: dict[Path, dict[str, bytes]],
                                                 tmp_path: Path) -> None:  # fmt: skip
    address = client.scheduler.address
    out = tmp_path / "out"
    r = subprocess.run(_cli_argv("replay-batch", str(bags["mcap"]), str(bags["corrupt"]), "--scheduler", address,
                                 "--out", str(out), "--label-map", LABEL_MAP, "--quiet"),
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 1, r.stderr  # one of two failed
    assert "FAILED  cut_mcap: BagError: " in r.stdout and "1 of 2 bags replayed, 1 failed" in r.stdout
    assert "Traceback" not in r.stderr
    assert folder_files(out / "walk_mcap") == oracle[bags["mcap"]]
    assert json.loads((out / "report.json").read_text())["scheduler"] == address


def test_cli_exit_code_when_every_bag_fails(client: Any, bags: dict[str, Path], tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    if FLEET_MODULE not in cli.COMMAND_MODULES:
        monkeypatch.setattr(cli, "COMMAND_MODULES", (*cli.COMMAND_MODULES, FLEET_MODULE))
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = cli.main(["replay-batch", str(bags["corrupt"]), "--scheduler", client.scheduler.address,
                         "--out", str(tmp_path), "--quiet"])  # fmt: skip
    assert code == 3 and "0 of 1 bags replayed, 1 failed" in buf.getvalue()


def test_cli_evaluate_apartments_on_the_cluster_scores_as_sequential(client: Any, tmp_path: Path) -> None:
    from semantic_map.fleet.apartments import ApartmentBatch, SeedRun
    from semantic_map.sim.apartment.evaluate import evaluate_apartment

    out = tmp_path / "scores.json"
    r = subprocess.run(_cli_argv("evaluate", "apartments", "--seeds", "1,0", "--small", "--frames", "3",
                                 "--scheduler", client.scheduler.address, "--json", str(out), "--quiet"),
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    rows = [line.split()[0] for line in r.stdout.splitlines() if line.strip()[:1].isdigit()]
    assert rows == ["1", "0"]  # the seeds' order, whatever order they finished in
    assert "rooms typed right" in r.stdout and "2 of 2 seeds evaluated, 0 failed" in r.stdout
    doc = json.loads(out.read_text())
    assert doc["seeds"] == [1, 0] and [a["seed"] for a in doc["apartments"]] == [1, 0] and doc["failed"] == []
    assert doc["totals"]["apartments"] == 2
    sequential = evaluate_apartment(1, settings=_small_settings(), frames=3)  # the same seed, in this process
    expected = ApartmentBatch((SeedRun(1, sequential, None, 0.0, None),), 0.0, 1).as_dict()["apartments"][0]
    assert doc["apartments"][0] == json.loads(json.dumps(expected, default=str))
