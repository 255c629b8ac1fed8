"""The one check of a command's output paths, run before anything is read or written.

No output may be an input (or a file of an input folder, such as a ROS 2 bag's ``.db3``) and no two outputs
may be one file. Paths are compared as the files they name: an existing path by device and inode (so a
symbolic or hard link to the input is caught), a path not there yet by its resolved form (links in its
folders followed). Every command with outputs calls :func:`check_outputs` with its flags and paths.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from ..errors import InputError

__all__ = ["NamedPath", "check_outputs"]

NamedPath = tuple[str, "str | os.PathLike[str] | None"]  # (the flag or argument name, the path or None)


def _identity(path: Path) -> tuple[object, ...]:
    try:
        st = os.stat(path)  # follows links
    except OSError:
        return ("path", os.path.realpath(path))
    return ("inode", st.st_dev, st.st_ino)


def _input_identities(path: Path) -> list[tuple[tuple[object, ...], bool]]:
    """(identity, is a file of the folder) of the input itself and, for a folder, of the files directly in
    it (a bag folder's storage files, a dataset's place files)."""
    ids = [(_identity(path), False)]
    if path.is_dir():
        with contextlib.suppress(OSError):
            ids += [(_identity(child), True) for child in path.iterdir()]
    return ids


def _shown(name: str, path: str | os.PathLike[str]) -> str:
    return f"{name} {os.fspath(path)!r}"


def check_outputs(inputs: Iterable[NamedPath], outputs: Sequence[NamedPath]) -> None:
    """InputError when an output would replace an input or another output; ``None`` paths are skipped."""
    owner: dict[tuple[object, ...], str] = {}
    for name, raw in inputs:
        if raw is None:
            continue
        for ident, inside in _input_identities(Path(raw)):
            owner.setdefault(ident, ("a file of " if inside else "") + _shown(name, raw))
    written: dict[tuple[object, ...], str] = {}
    for name, raw in outputs:
        if raw is None:
            continue
        ident = _identity(Path(raw))
        if ident in owner:
            raise InputError(
                f"{_shown(name, raw)} is {owner[ident]}: writing it would replace the input; "
                "give the output another path"
            )
        if ident in written:
            raise InputError(
                f"{written[ident]} and {_shown(name, raw)} are the same file; give each output its own path"
            )
        written[ident] = _shown(name, raw)
