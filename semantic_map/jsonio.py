"""The one rule for reading the JSON files users hand to the library (place, model, map and scene files).

A file is read only when it is a regular file (a FIFO, device or folder is refused, never opened, so a
named pipe cannot block the program) of at most :data:`MAX_FILE_BYTES`, and decoded as UTF-8. The text is
parsed by :func:`loads`, which refuses before it builds anything:

- nesting deeper than :data:`MAX_DEPTH` (checked by counting brackets outside strings, before the
  recursive parser could fail with a RecursionError),
- a key that appears twice in one object,
- ``NaN``, ``Infinity`` and ``-Infinity`` (not JSON; Python's reader accepts them),
- an integer of more than :data:`MAX_INT_DIGITS` digits and a number too large for a float.

Every refusal is a :class:`~semantic_map.errors.DataFormatError` naming the file (and the line and
column where a token is at fault).
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
from pathlib import Path
from typing import Any

import numpy as np

from .errors import DataFormatError

__all__ = ["MAX_DEPTH", "MAX_FILE_BYTES", "MAX_INT_DIGITS", "load_json_file", "loads", "read_text_file"]

MAX_FILE_BYTES = 1 << 30  # 1 GiB: far above any map, model, place or scene file the project writes
MAX_DEPTH = 100  # the project's files nest at most ~6 deep
MAX_INT_DIGITS = 20  # ids, counts and nanosecond stamps fit in 64 bits (19 digits)

_DOCUMENT = "<document>"
_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"', re.DOTALL)
_OPEN = (ord("["), ord("{"))
_CLOSE = (ord("]"), ord("}"))


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def read_text_file(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES, what: str = "file") -> str:
    """The UTF-8 text of a regular file of at most ``max_bytes`` bytes; anything else is a DataFormatError."""
    source = str(path)
    try:
        st = os.stat(path)
    except FileNotFoundError as exc:
        raise DataFormatError(source, _DOCUMENT, f"no such {what}; check the path") from exc
    except OSError as exc:
        raise DataFormatError(source, _DOCUMENT, f"cannot read the {what}: {exc.strerror}") from exc
    if not stat.S_ISREG(st.st_mode):
        raise DataFormatError(source, _DOCUMENT, f"is {_kind(st.st_mode)}, not a regular file; pass a {what}")
    if st.st_size > max_bytes:
        raise DataFormatError(
            source, _DOCUMENT,
            f"is {st.st_size} bytes, more than the {max_bytes} a {what} may have; is it the right file?",
        )
    try:
        with open(path, "rb") as f:
            if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):  # replaced between stat and open
                raise DataFormatError(source, _DOCUMENT, f"is not a regular file; pass a {what}")
            data = f.read(max_bytes + 1)
    except OSError as exc:
        raise DataFormatError(source, _DOCUMENT, f"cannot read the {what}: {exc.strerror}") from exc
    if len(data) > max_bytes:
        raise DataFormatError(source, _DOCUMENT, f"holds more than the {max_bytes} bytes a {what} may have")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DataFormatError(
            source, _DOCUMENT, f"is not UTF-8 text (byte {exc.start}: {data[exc.start:exc.start + 1]!r}); "
            f"save the {what} as UTF-8"
        ) from exc


def _blank_strings(text: str) -> str:
    """``text`` with every JSON string's content replaced by spaces (same length, so offsets hold)."""
    return _STRING.sub(lambda m: '"' + " " * (len(m.group()) - 2) + '"', text)


def _where(text: str, offset: int) -> str:
    line = text.count("\n", 0, offset) + 1
    column = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return f"line {line} column {column}"


def _locate(text: str, pattern: str) -> str:
    """'line L column C: ' of the first match of ``pattern`` outside strings ('' if none)."""
    match = re.search(pattern, _blank_strings(text))
    return f"{_where(text, match.start())}: " if match else ""


def _check_depth(text: str, source: str, max_depth: int) -> None:
    """Count brackets outside strings (iteratively: numpy over the bracket bytes) and refuse deep nesting."""
    if text.count("[") + text.count("{") <= max_depth:
        return
    data = np.frombuffer(_STRING.sub('""', text).encode("utf-8", "surrogatepass"), dtype=np.uint8)
    opens = (data == _OPEN[0]) | (data == _OPEN[1])
    closes = (data == _CLOSE[0]) | (data == _CLOSE[1])
    index = np.flatnonzero(opens | closes)
    if index.size == 0:
        return
    depth = np.cumsum(np.where(opens[index], 1, -1), dtype=np.int64)
    deepest = int(depth.max())
    if deepest > max_depth:
        raise DataFormatError(
            source, _DOCUMENT, f"nests {deepest} levels deep, more than the {max_depth} any file of the project "
            "needs; is it the right file?"
        )


def loads(text: str, source: str = "<json>", *, max_depth: int = MAX_DEPTH) -> Any:
    """Parse JSON text under the rules of the module docstring; ``source`` names it in messages."""
    if not isinstance(text, str):
        raise DataFormatError(source, _DOCUMENT, f"expected JSON text (a str), got {type(text).__name__}")
    _check_depth(text, source, max_depth)

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in items:
            if key in out:
                raise DataFormatError(source, key, "appears twice in one JSON object; keep one")
            out[key] = value
        return out

    def constant(name: str) -> Any:
        where = _locate(text, rf"(?<![\w.]){re.escape(name)}")
        raise DataFormatError(source, _DOCUMENT, f"{where}{name} is not a JSON number; write a finite number")

    def integer(digits: str) -> int:
        if len(digits.lstrip("-")) > MAX_INT_DIGITS:
            where = _locate(text, rf"-?\d{{{MAX_INT_DIGITS + 1},}}")
            raise DataFormatError(
                source, _DOCUMENT, f"{where}an integer of {len(digits.lstrip('-'))} digits ({digits[:12]}…); "
                f"numbers here have at most {MAX_INT_DIGITS}"
            )
        return int(digits)

    def real(token: str) -> float:
        value = float(token)
        if not math.isfinite(value):
            where = _locate(text, re.escape(token))
            raise DataFormatError(source, _DOCUMENT, f"{where}the number {token[:24]} is too large for a float")
        return value

    try:
        return json.loads(text, object_pairs_hook=pairs, parse_constant=constant, parse_int=integer,
                          parse_float=real)  # fmt: skip
    except json.JSONDecodeError as exc:
        raise DataFormatError(source, _DOCUMENT, f"not valid JSON: {exc}") from exc
    except RecursionError as exc:  # cannot happen below max_depth; a last guard
        raise DataFormatError(source, _DOCUMENT, "nests too deep to parse") from exc


def load_json_file(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES, what: str = "JSON file") -> Any:
    """:func:`read_text_file` then :func:`loads`."""
    return loads(read_text_file(path, max_bytes=max_bytes, what=what), str(Path(path)))
