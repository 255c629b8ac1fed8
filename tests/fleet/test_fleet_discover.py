"""Finding the bags of a batch and naming their output folders."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.fleet import find_bags, folder_names
from semantic_map.fleet.discover import RESERVED_NAMES


def _touch(path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"x")
    return path


def _ros2_dir(path: Path) -> Path:
    _touch(path / "metadata.yaml")
    _touch(path / f"{path.name}_0.db3")
    return path


def test_folders_are_searched_recursively_and_ros2_folders_count_once(tmp_path: Path) -> None:
    a = _touch(tmp_path / "runs" / "b.mcap")
    b = _touch(tmp_path / "runs" / "a.bag")
    c = _ros2_dir(tmp_path / "runs" / "day2" / "run_sqlite3")
    d = _touch(tmp_path / "runs" / "day2" / "loose.db3")
    _touch(tmp_path / "runs" / "notes.txt")
    _touch(tmp_path / "runs" / ".hidden" / "x.mcap")
    found = find_bags([tmp_path / "runs"])
    assert found == sorted([a, b, c, d])
    assert c / "run_sqlite3_0.db3" not in found  # the folder is the bag, not its storage file


def test_arguments_keep_their_order_and_repeats_are_dropped(tmp_path: Path) -> None:
    x = _touch(tmp_path / "x.mcap")
    y = _touch(tmp_path / "d" / "y.bag")
    ros2 = _ros2_dir(tmp_path / "r2")
    assert find_bags([x, tmp_path / "d", ros2, x, y]) == [x, y, ros2]


def test_a_named_file_is_taken_as_a_bag_whatever_its_suffix(tmp_path: Path) -> None:
    odd = _touch(tmp_path / "run.bin")  # replay decides (and reports) whether it can read it
    assert find_bags([odd]) == [odd]
    assert find_bags(str(odd)) == [odd] == find_bags(odd)  # one path alone, not its characters


def test_missing_path_and_no_bags_are_input_errors(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"does not exist"):
        find_bags([tmp_path / "nope.mcap"])
    (tmp_path / "empty").mkdir()
    _touch(tmp_path / "empty" / "readme.txt")
    with pytest.raises(InputError, match=r"no bags found in .*empty"):
        find_bags([tmp_path / "empty"])


def test_folder_names_follow_the_bag_names_and_never_collide() -> None:
    bags = [Path(p) for p in ("a/run.mcap", "b/run.mcap", "a/run.bag", "c/run_mcap", "d/Run.MCAP",
                              "e/we ird#name.db3", "f/report.json", "x/day/walk.mcap", "y/day/walk.mcap")]  # fmt: skip
    names = folder_names(bags)
    # run.mcap, run_mcap and Run.MCAP are one name on a case-insensitive file system: parents tell them apart
    assert names[:5] == ["a_run_mcap", "b_run_mcap", "run_bag", "c_run_mcap", "d_Run_MCAP"]
    assert names[5] == "we_ird_name_db3"
    assert names[6] == "report_json"
    assert names[7:] == ["x_day_walk_mcap", "y_day_walk_mcap"]  # as far up as it takes
    assert len({n.lower() for n in names}) == len(names)


def test_folder_names_of_paths_alike_but_for_case_fall_back_to_numbers() -> None:
    assert folder_names([Path("/A/x.mcap"), Path("/a/x.mcap")]) == ["A_x_mcap", "a_x_mcap-2"]


_part = st.text(alphabet="abcAB._- #é", min_size=1, max_size=6).filter(lambda s: s not in (".", ".."))


@given(st.lists(st.tuples(_part, _part), min_size=1, max_size=12))
def test_folder_names_are_distinct_safe_and_deterministic(parts: list[tuple[str, str]]) -> None:
    bags = [Path(d) / name for d, name in parts]
    names = folder_names(bags)
    assert names == folder_names(bags)
    assert len({n.lower() for n in names}) == len(names)
    assert not {n.lower() for n in names} & RESERVED_NAMES
    for n in names:
        assert n and "/" not in n and n not in (".", "..")
        assert all(ch.isascii() and (ch.isalnum() or ch in "._-") for ch in n)
