import os
import stat
from pathlib import Path

import pytest

from semantic_map.atomic import atomic_path, atomic_write_text


def test_atomic_write_replaces_and_leaves_no_temp(tmp_path):
    target = tmp_path / "m.json"
    target.write_text("old")
    atomic_write_text(target, "new")
    assert target.read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["m.json"]
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask


def test_failed_write_keeps_the_old_file(tmp_path):
    target = tmp_path / "m.json"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("writer died")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["m.json"]


@pytest.mark.parametrize("writer", ["text", "path"])
def test_errors_name_the_target_not_the_temp_file(tmp_path, writer):
    target = tmp_path / "d"
    target.mkdir()

    def write(t):
        if writer == "text":
            atomic_write_text(t, "x")
        else:
            with atomic_path(t) as tmp:
                tmp.write_text("x")

    with pytest.raises(IsADirectoryError) as e:
        write(target)
    assert e.value.filename == str(target) and ".tmp" not in str(e.value)
    assert [p.name for p in tmp_path.iterdir()] == ["d"]  # no temp file left
    with pytest.raises(OSError) as e:
        write(Path("/proc/x.json"))
    assert e.value.filename == "/proc/x.json"
