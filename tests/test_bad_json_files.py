"""Bad files that used to get through the readers: one DataFormatError line naming the file, never a
traceback or a hang (place files here; model, map and scene files beside their own tests)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

import pytest

from semantic_map.errors import DataFormatError, InputError
from semantic_map.places_dataset import PLACE_FORMAT, load_place, load_places, place_from_dict

REPO = Path(__file__).resolve().parents[1]


def _doc(position: Any = (1.0, 0.5, 0.375)) -> dict[str, Any]:
    return {
        "format": PLACE_FORMAT, "place_id": "office_x", "place_type": "office", "split": "train",
        "objects": [{"id": 0, "label": "desk", "position": list(position), "group": None, "concept": None}],
    }


def _load_text(tmp_path: Path, text: str) -> DataFormatError:
    path = tmp_path / "office_x.json"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DataFormatError) as info:
        load_place(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and "\n" not in message
    return info.value


@pytest.mark.parametrize("x", [1e308, -1e308, 1.7e308, 2e6])
def test_place_positions_beyond_the_coordinate_bound_are_refused(tmp_path: Path, x: float) -> None:
    err = _load_text(tmp_path, json.dumps(_doc((x, 0.0, 0.0))))
    assert err.field == "objects[0].position"
    assert "beyond ±1e+06 m" in str(err) and "check the units" in str(err)


def test_a_400_digit_integer_position_is_refused(tmp_path: Path) -> None:
    text = json.dumps(_doc((0.0, 0.0, 0.0))).replace("[0.0, 0.0, 0.0]", "[" + "9" * 400 + ", 0.0, 0.0]")
    err = _load_text(tmp_path, text)
    assert "an integer of 400 digits" in str(err) and "line 1 column" in str(err)
    # the same number through the API (no JSON parser in between)
    with pytest.raises(DataFormatError, match=r"objects\[0\].position.*about 400 digits"):
        place_from_dict(_doc((10**399, 0, 0)))


def test_json_nested_100000_deep_is_refused_before_parsing(tmp_path: Path) -> None:
    err = _load_text(tmp_path, "[" * 100_000 + "]" * 100_000)
    assert "nests 100000 levels deep" in str(err)


def test_nan_and_infinity_are_not_json(tmp_path: Path) -> None:
    text = json.dumps(_doc((0.0, 0.0, 0.0))).replace("[0.0, 0.0, 0.0]", "[0.0, NaN, 0.0]")
    assert "NaN is not a JSON number" in str(_load_text(tmp_path, text))
    text = json.dumps(_doc((0.0, 0.0, 0.0))).replace("[0.0, 0.0, 0.0]", "[0.0, 0.0, -Infinity]")
    assert "Infinity is not a JSON number" in str(_load_text(tmp_path, text))
    text = json.dumps(_doc((0.0, 0.0, 0.0))).replace("[0.0, 0.0, 0.0]", "[0.0, 0.0, 1e999]")
    assert "too large for a float" in str(_load_text(tmp_path, text))


def test_strings_that_look_like_bad_tokens_are_fine(tmp_path: Path) -> None:
    doc = _doc()
    doc["place_id"] = "office_x"
    text = json.dumps(doc).replace('"office"', '"office" ').replace('"train"', '"train"')
    path = tmp_path / "office_x.json"
    path.write_text(text.replace('"objects"', '"polygon": [[0, 0], [1, 0], [1, 1]], "objects"'))
    assert load_place(path).place_id == "office_x"


def test_a_fifo_in_the_data_folder_is_refused_not_read(tmp_path: Path) -> None:
    (tmp_path / "office_01.json").unlink(missing_ok=True)
    os.mkfifo(tmp_path / "office_01.json")
    result: list[BaseException] = []

    def load() -> None:
        try:
            load_places(tmp_path)
        except BaseException as exc:
            result.append(exc)

    worker = threading.Thread(target=load, daemon=True)
    worker.start()
    worker.join(10)
    if worker.is_alive():  # unblock the reader so the test process can end
        fd = os.open(tmp_path / "office_01.json", os.O_WRONLY | os.O_NONBLOCK)
        os.close(fd)
        pytest.fail("load_places blocked on a FIFO")
    assert len(result) == 1 and isinstance(result[0], DataFormatError)
    assert "named pipe (FIFO), not a regular file" in str(result[0])


def test_a_fifo_in_data_is_one_error_line_from_the_cli(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "office_01.json")
    run = subprocess.run([sys.executable, "-m", "semantic_map", "evaluate", "places", "--data", str(tmp_path)],
                         capture_output=True, text=True, timeout=20)
    assert run.returncode == 2
    assert run.stderr.startswith("error: ") and run.stderr.count("\n") == 1
    assert "office_01.json" in run.stderr and "named pipe" in run.stderr


def test_api_positions_beyond_the_bound_name_the_field() -> None:
    with pytest.raises(DataFormatError, match=r"objects\[0\].position.*beyond"):
        place_from_dict(_doc((0.0, -1e308, 0.0)))
    assert issubclass(DataFormatError, Exception) and not issubclass(DataFormatError, InputError)


@pytest.mark.parametrize(("path", "value", "field"), [
    (("objects", 0, "position"), [1.0, float("nan"), 3.0], "objects[0].position"),
    (("objects", 0, "position"), [float("inf"), 0.0, 3.0], "objects[0].position"),
    (("polygon",), [[0.0, 0.0], [1.0, float("nan")], [1.0, 1.0]], "polygon[1]"),
])
def test_non_finite_numbers_in_a_decoded_document_name_the_field(path: tuple[Any, ...], value: Any,
                                                                 field: str) -> None:
    doc: Any = _doc()
    target = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    with pytest.raises(DataFormatError, match="must be finite") as info:
        place_from_dict(doc, "p.json")
    assert info.value.field == field
