"""Atomic file writes: write a temporary file beside the target, then rename it over the target.

An OS error about the hidden temporary file (it cannot be made, or cannot replace the target) is raised
naming the target, the path the caller gave, so a message never shows ``.name.xxxx.tmp``.
"""

from __future__ import annotations

import contextlib
import errno
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

__all__ = ["atomic_path", "atomic_write_bytes", "atomic_write_text", "check_output"]


def _umask_mode() -> int:
    """The mode a plain ``open(..., "w")`` would give a new file (0o666 less the umask)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def _naming(target: Path) -> Iterator[None]:
    """Re-raise an OSError about a temporary file beside ``target`` as the same error about ``target``."""
    try:
        yield
    except OSError as exc:
        names = [str(n) for n in (exc.filename, exc.filename2) if n is not None]
        if exc.errno is not None and any(os.path.basename(n).startswith(f".{target.name}.") for n in names):
            raise type(exc)(exc.errno, exc.strerror, str(target)) from None
        raise


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike[str], suffix: str = "") -> Iterator[Path]:
    """Yield a temporary path beside ``target``; on success rename it to ``target``, else remove it.

    For writers (rosbags, matplotlib) that want a path rather than a file object. ``suffix`` keeps the
    extension a writer may look at (e.g. ``.png``).
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    with _naming(target):
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix + ".tmp", dir=target.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    tmp.unlink()  # writers such as rosbags refuse an existing path
    try:
        yield tmp
        if tmp.is_file():
            os.chmod(tmp, _umask_mode())
        with _naming(target):
            os.replace(tmp, target)
    finally:
        if tmp.exists():
            if tmp.is_dir():
                import shutil

                shutil.rmtree(tmp)
            else:
                tmp.unlink()


def _write(target: str | os.PathLike[str], data: bytes) -> None:
    target = Path(target)
    if target.is_dir():  # else os.replace would fail naming the temporary file
        raise IsADirectoryError(errno.EISDIR, "Is a directory, not a file path", str(target))
    target.parent.mkdir(parents=True, exist_ok=True)
    with _naming(target):
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        os.fchmod(fd, _umask_mode())  # mkstemp makes 0600 files; give the file the usual permissions
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        with _naming(target):
            os.replace(tmp_name, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_name)
        raise


def atomic_write_text(target: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) to ``target`` atomically."""
    _write(target, text.encode("utf-8"))


def atomic_write_bytes(target: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``target`` atomically."""
    _write(target, data)


def check_output(target: str | os.PathLike[str], flag: str, *, folder: bool = False) -> None:
    """Fail now, before any work, if ``target`` cannot be written: InputError naming ``flag`` and the path.

    A file target must not be a folder and its folder must take a new file (tried with a temporary
    file, removed at once); a ``folder`` target must not be a file. Missing folders are made.
    """
    from .errors import InputError

    path = Path(target)
    if folder:
        if path.exists() and not path.is_dir():
            raise InputError(f"{flag} {str(path)!r} is a file; pass a folder (it is made if missing)")
        where = path
    else:
        if path.is_dir():
            raise InputError(f"{flag} {str(path)!r} is a folder; pass a file path, e.g. {str(path / 'out.json')!r}")
        where = path.parent
    try:
        where.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=where)
    except OSError as exc:
        raise InputError(f"{flag} {str(path)!r} cannot be written ({exc.strerror}); pick another path") from exc
    os.close(fd)
    os.unlink(probe)
