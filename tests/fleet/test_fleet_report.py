"""The batch report (JSON and CSV), the exit codes and the scheduler address check — no cluster needed."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from semantic_map.cli.fleet import EXIT_ALL_FAILED, EXIT_OK, EXIT_SOME_FAILED, exit_code
from semantic_map.errors import InputError
from semantic_map.fleet import (
    CSV_COLUMNS,
    BagResult,
    BagStatus,
    BatchReport,
    PlaceSummary,
    batch_client,
    parse_scheduler_address,
    write_report,
)
from semantic_map.fleet.tasks import error_text


def _report() -> BatchReport:
    ok = BagResult(0, "runs/a.mcap", "a_mcap", BagStatus.OK,
                   places=(PlaceSummary(0, "office", "classified"), PlaceSummary(1, None, "not_classified")),
                   objects=12, groups=4, messages=900, detections_seen=310, detections_used=300,
                   detections_dropped=10, dropped=(("tf_timeout", 3), ("unmapped_class", 7)), wall_s=1.23456,
                   worker="tcp://127.0.0.1:4000", pid=11, attempts=2, map_sha256="ab" * 32,
                   files=("a_mcap/a_map.json",), summary="replay: ...")  # fmt: skip
    bad = BagResult(1, "runs/b.bag", "b_bag", BagStatus.FAILED, error="BagError: cannot open bag 'runs/b.bag'",
                    wall_s=0.01, worker="tcp://127.0.0.1:4001")  # fmt: skip
    return BatchReport((ok, bad), wall_s=3.0, workers=2, scheduler="tcp://127.0.0.1:8786", retries=2, startup_s=1.5)


def test_json_report_has_every_field_per_bag(tmp_path: Path) -> None:
    json_path, _ = write_report(_report(), tmp_path)
    doc = json.loads(json_path.read_text())
    assert doc["format"] == "semantic_map.fleet_report/1"
    assert (doc["bags"], doc["succeeded"], doc["failed"], doc["workers"]) == (2, 1, 1, 2)
    ok, bad = doc["results"]
    assert ok["places"] == [{"id": 0, "type": "office", "outcome": "classified"},
                            {"id": 1, "type": None, "outcome": "not_classified"}]  # fmt: skip
    assert ok["dropped"] == {"tf_timeout": 3, "unmapped_class": 7}
    assert (ok["status"], ok["error"], ok["attempts"], ok["wall_s"]) == ("ok", None, 2, 1.2346)
    assert bad["status"] == "failed" and bad["error"].startswith("BagError: ")
    assert bad["objects"] is None and bad["places"] == [] and bad["map_sha256"] is None
    assert set(ok) == set(bad)


def test_csv_report_columns_and_empty_counts_of_a_failed_bag(tmp_path: Path) -> None:
    _, csv_path = write_report(_report(), tmp_path)
    rows = list(csv.DictReader(io.StringIO(csv_path.read_text())))
    assert tuple(rows[0]) == CSV_COLUMNS
    for needed in ("places", "place_types", "objects", "groups", "messages", "detections_used",
                   "detections_dropped", "wall_s", "worker", "error"):  # fmt: skip
        assert needed in CSV_COLUMNS
    ok, bad = rows
    assert ok["place_types"] == "0:office;1:-" and ok["places"] == "2"
    assert ok["dropped"] == "tf_timeout=3;unmapped_class=7" and ok["wall_s"] == "1.235"
    assert (bad["status"], bad["objects"], bad["places"], bad["detections_used"]) == ("failed", "", "", "")
    assert bad["error"] == "BagError: cannot open bag 'runs/b.bag'"


def test_summary_line_counts_and_rate() -> None:
    text = _report().summary()
    assert "1 of 2 bags replayed, 1 failed" in text and "2 workers" in text and "40.0 bags/min" in text


@pytest.mark.parametrize(("total", "failed", "code"), [(5, 0, EXIT_OK), (5, 1, EXIT_SOME_FAILED),
                                                      (5, 4, EXIT_SOME_FAILED), (5, 5, EXIT_ALL_FAILED)])  # fmt: skip
def test_exit_code_says_how_many_failed_and_never_means_bad_input(total: int, failed: int, code: int) -> None:
    assert exit_code(total, failed) == code
    assert code != 2  # 2 is bad input (semantic_map.cli.main)


def test_error_text_is_type_and_one_line_message() -> None:
    assert error_text(ValueError("bad\n  thing")) == "ValueError: bad thing"
    assert error_text(KeyboardInterrupt()) == "KeyboardInterrupt"


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tcp://scheduler-1.lab:8786", "tls://10.0.0.5:8786",
                                     "tcp://[::1]:8786", " tcp://127.0.0.1:1 "])  # fmt: skip
def test_scheduler_addresses_accepted(address: str) -> None:
    assert parse_scheduler_address(address) == address.strip()


@pytest.mark.parametrize(("address", "why"), [
    ("127.0.0.1:8786", "scheme is missing"), ("http://127.0.0.1:8786", "expected tcp://HOST:PORT"),
    ("tcp://127.0.0.1", "expected tcp://HOST:PORT"), ("tcp://127.0.0.1:99999", "out of range"),
    ("tcp://:8786", "expected"), ("tcp://host:port", "expected"), ("", "expected"),
])  # fmt: skip
def test_bad_scheduler_addresses_name_the_value_and_the_form(address: str, why: str) -> None:
    with pytest.raises(InputError, match=why) as info:
        parse_scheduler_address(address)
    assert repr(address) in str(info.value) and "tcp://127.0.0.1:8786" in str(info.value)


def test_batch_client_rejects_conflicting_choices_before_starting_anything() -> None:
    with pytest.raises(InputError, match="--workers sizes a local cluster"), \
            batch_client(workers=2, scheduler="tcp://127.0.0.1:8786"):  # fmt: skip
        pass
    with pytest.raises(InputError, match="retries"), batch_client(retries=-1):
        pass
    with pytest.raises(InputError, match="positive number of worker processes"), batch_client(workers=0):
        pass
