"""Outputs of ``train places`` and ``evaluate places`` are checked before the work: a folder, an unwritable
place or a file where a folder is wanted is one `error:` line naming the user's path and flag."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def run(*args):
    return subprocess.run([sys.executable, "-m", "semantic_map", *args], capture_output=True, text=True, timeout=120)


@pytest.fixture()
def data(tmp_path):
    d = tmp_path / "places"
    d.mkdir()
    for name in ("office_01", "kitchen_01"):
        shutil.copy(ROOT / "datasets" / "places" / f"{name}.json", d / f"{name}.json")
    return d


def _one_line(r) -> str:
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and r.stderr.startswith("error: ") and r.stderr.count("\n") == 1, r.stderr
    assert ".tmp" not in r.stderr  # never the hidden temporary file
    return r.stderr


def test_train_out_a_folder_names_the_folder(tmp_path, data):
    out = tmp_path / "models"
    out.mkdir()
    err = _one_line(run("train", "places", "--data", str(data), "--out", str(out)))
    assert f"--out {str(out)!r} is a folder" in err
    assert list(out.iterdir()) == []


def test_evaluate_json_in_proc_fails_before_printing_tables(data):
    r = run("evaluate", "places", "--data", str(data), "--json", "/proc/e.json", "--quiet")
    err = _one_line(r)
    assert "--json '/proc/e.json'" in err and "cannot be written" in err
    assert "TABLE" not in r.stdout


def test_evaluate_figures_a_file_says_it_is_a_file(tmp_path, data):
    figs = tmp_path / "figs.png"
    figs.write_text("keep me")
    r = run("evaluate", "places", "--data", str(data), "--figures", str(figs), "--quiet")
    err = _one_line(r)
    assert f"--figures {str(figs)!r} is a file" in err and "File exists" not in err
    assert "TABLE" not in r.stdout and figs.read_text() == "keep me"
