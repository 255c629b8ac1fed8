"""Streaming bag reader over rosbags' AnyReader: ROS 1 ``.bag``, ROS 2 folders (sqlite3 or mcap) and bare
``.db3`` / ``.mcap`` files.

Message types come from the bag's own definitions where it carries them; types it lacks are registered
from :func:`~semantic_map.ros.msgdefs.shipped_typestore`. When a bag's own definition does not decode its
messages (the rosbag2 test bags carry stub definitions such as ``uint8 level`` for ``rcl_interfaces/Log``),
the shipped definition of that type is tried and, if it decodes, used for the rest of the bag (one
warning). Messages that decode with neither are skipped and counted per topic in
:attr:`BagReader.undecodable`, never silently.

Every failure of the container itself (missing, truncated or corrupt files, damaged indexes) becomes a
:class:`~semantic_map.errors.BagError` naming the path, also when it happens in the middle of the stream.

Two rosbags quirks are handled here:
- a ROS 2 folder whose ``metadata.yaml`` QoS profiles differ from those stored in the database (older
  rosbag2 wrote different ``deadline``/``lifespan`` values into each) yields no messages through the folder
  reader; such folders are read through their storage files directly;
- a folder without ``metadata.yaml`` but with ``.db3``/``.mcap`` files is read through those files.
"""

from __future__ import annotations

import logging
import os
import stat
from collections import Counter
from collections.abc import Callable, Collection, Iterator
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any

from ..errors import BagError
from ..yaml_errors import yaml_error_source, yaml_problem
from .msgdefs import RosVersion, dependencies, shipped_typestore

__all__ = ["BagMessage", "BagReader", "TopicSummary", "bag_kind", "require_bag_file"]

log = logging.getLogger("semantic_map.ros")

_STORAGE_SUFFIXES = (".db3", ".mcap")
_REPAIR_HINT = {
    "ros1": "a ROS 1 recording that was cut off may be repaired with `rosbag reindex`",
    "ros2-dir": "a cut-off ROS 2 recording may be repaired with `ros2 bag reindex`",
    "ros2-db3": "a cut-off ROS 2 recording may be repaired with `ros2 bag reindex`",
    "ros2-mcap": "a cut-off mcap file may be repaired with `mcap recover`",
}


@dataclass(frozen=True, slots=True)
class TopicSummary:
    """One topic of a bag: name, normalised type (``pkg/msg/Name``), message count, decodable or not."""

    name: str
    msgtype: str
    count: int
    decodable: bool


@dataclass(frozen=True, slots=True)
class BagMessage:
    """One deserialised message: topic, type, receive (log) time in ns, the rosbags message object."""

    topic: str
    msgtype: str
    log_time_ns: int
    msg: Any


def _not_regular(mode: int) -> str | None:
    """What a path is when it is neither a regular file nor a folder (None when it is one of them)."""
    if stat.S_ISREG(mode) or stat.S_ISDIR(mode):
        return None
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def require_bag_file(path: Path) -> os.stat_result:
    """The stat of ``path`` (links followed) when it is a folder or a non-empty regular file; else BagError.

    Only regular files are opened: a FIFO would block the reader for ever and a device such as /dev/zero
    would be read without end."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise BagError(
            f"bag {str(path)!r} does not exist; give a .bag file, a ROS 2 bag folder or a .db3/.mcap file"
        ) from None
    except OSError as exc:
        raise BagError(f"cannot read bag {str(path)!r}: {exc.strerror}") from None
    what = _not_regular(st.st_mode)
    if what is not None:
        raise BagError(f"bag {str(path)!r} is {what}, not a regular file; give a bag file or a ROS 2 bag folder")
    if stat.S_ISREG(st.st_mode) and st.st_size == 0:
        raise BagError(
            f"bag {str(path)!r} is empty (0 bytes): the file is truncated or corrupt, or the recording was never "
            "written"
        )
    return st


def bag_kind(path: Path) -> str:
    """``"ros1"``, ``"ros2-dir"``, ``"ros2-db3"`` or ``"ros2-mcap"``; BagError for anything else."""
    st = require_bag_file(path)
    if stat.S_ISDIR(st.st_mode):
        return "ros2-dir"
    suffix = path.suffix.lower()
    if suffix == ".bag":
        return "ros1"
    if suffix == ".db3":
        return "ros2-db3"
    if suffix == ".mcap":
        return "ros2-mcap"
    raise BagError(
        f"{str(path)!r} is no bag this reader knows (suffix {path.suffix!r}); expected a ROS 1 .bag file, "
        "a ROS 2 bag folder with metadata.yaml, or a bare .db3 or .mcap file"
    )


def _dir_storage_files(path: Path) -> list[Path]:
    meta = path / "metadata.yaml"
    if meta.exists():
        import yaml

        require_bag_file(meta)
        try:
            doc = yaml.safe_load(meta.read_text(encoding="utf-8"))
            info = doc["rosbag2_bagfile_information"]
            names = [Path(x).name for x in info["relative_file_paths"]]
            compressed = str(info.get("compression_mode", "") or "").lower() == "file"
        except Exception as exc:
            raise BagError(
                f"{yaml_error_source(str(meta), exc)}: cannot read the ROS 2 metadata ({yaml_problem(exc)}); "
                "the bag folder looks damaged"
            ) from None
        if compressed:
            return []
        return [path / n for n in names if (path / n).suffix in _STORAGE_SUFFIXES]
    return sorted(p for p in path.iterdir() if p.suffix in _STORAGE_SUFFIXES)


def _conn_key(conn: Any) -> tuple[str, str, Any]:
    return (conn.topic, conn.msgtype, conn.ext)


class BagReader:
    """``with BagReader(path) as bag: for m in bag.messages(topics): ...`` — one pass, bounded memory.

    Attributes after opening: :attr:`ros_version` (1 or 2), :attr:`kind`, :attr:`topics`,
    :attr:`undecodable` (Counter of skipped messages per topic), :attr:`fallback_types` (types read with
    the shipped definition instead of the bag's own), :attr:`unknown_types` (topic -> type with no
    definition anywhere).
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.kind = bag_kind(self.path)
        self.ros_version: RosVersion = 1 if self.kind == "ros1" else 2
        self.undecodable: Counter[str] = Counter()
        self.fallback_types: set[str] = set()
        self.unknown_types: dict[str, str] = {}
        self._reader: Any = None
        self._use_shipped: set[str] = set()
        self._failed_bag_def: set[str] = set()
        self._fast: dict[str, Any] = {}

    # -- opening -------------------------------------------------------------------------------------
    def _open_any(self, paths: list[Path]) -> Any:
        from rosbags.highlevel import AnyReader

        reader = AnyReader(paths, default_typestore=shipped_typestore(self.ros_version))
        try:
            reader.open()
        except FileNotFoundError as exc:
            raise BagError(f"bag {str(self.path)!r}: {exc}") from None
        except Exception as exc:
            raise BagError(
                f"cannot open bag {str(self.path)!r}: {exc}; the file is truncated, corrupt or not a bag "
                f"({_REPAIR_HINT[self.kind]})"
            ) from None
        return reader

    def open(self) -> BagReader:
        paths = [self.path]
        if self.kind == "ros2-dir":
            files = _dir_storage_files(self.path)
            for f in files:
                require_bag_file(f)
            if not (self.path / "metadata.yaml").exists():
                if not files:
                    raise BagError(
                        f"{str(self.path)!r} is a folder without metadata.yaml and without .db3/.mcap files; "
                        "give a ROS 2 bag folder or a bag file"
                    )
                log.warning("%s has no metadata.yaml; reading its storage files %s", self.path, [f.name for f in files])
                paths = files
        reader = self._open_any(paths)
        if self.kind == "ros2-dir" and paths == [self.path] and self._dir_qos_mismatch(reader):
            files = _dir_storage_files(self.path)
            if files:
                log.info("%s: metadata.yaml and storage disagree on QoS; reading the storage files", self.path)
                reader.close()
                reader = self._open_any(files)
        self._reader = reader
        self._complete_types()
        return self

    @staticmethod
    def _dir_qos_mismatch(reader: Any) -> bool:
        """True when a metadata connection has no storage connection the folder reader would match."""
        for sub in reader.readers:
            storage = getattr(sub, "storage", None)
            storages = getattr(storage, "storages", None)
            if not storages:
                continue
            stored = [_conn_key(c) for s in storages for c in s.connections]
            for conn in sub.connections:
                if conn.msgcount and _conn_key(conn) not in stored:
                    return True
        return False

    def _complete_types(self) -> None:
        store = self._reader.typestore
        shipped = shipped_typestore(self.ros_version)
        missing: dict[str, Any] = {}
        for conn in self._reader.connections:
            if conn.msgtype in store.fielddefs or conn.msgtype in missing:
                continue
            if conn.msgtype in shipped.fielddefs:
                for name in dependencies(shipped.fielddefs, conn.msgtype):
                    if name not in store.fielddefs:
                        missing[name] = shipped.fielddefs[name]
            else:
                self.unknown_types[conn.topic] = conn.msgtype
        if missing:
            try:
                store.register(missing)
            except Exception as exc:
                raise BagError(
                    f"bag {str(self.path)!r}: its type definitions conflict with the shipped ones ({exc})"
                ) from None
        for topic, msgtype in sorted(self.unknown_types.items()):
            log.warning(
                "topic %s has type %s, which neither the bag nor the shipped definitions describe; "
                "its messages are skipped",
                topic,
                msgtype,
            )

    def close(self) -> None:
        if self._reader is not None:
            reader, self._reader = self._reader, None
            try:
                reader.close()
            except Exception as exc:  # closing a damaged file must not mask the first error
                log.debug("closing %s: %s", self.path, exc)

    def __enter__(self) -> BagReader:
        return self.open()

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    # -- metadata ------------------------------------------------------------------------------------
    def _require_open(self) -> Any:
        if self._reader is None:
            raise BagError(f"bag {str(self.path)!r} is not open; use `with BagReader(path) as bag:`")
        return self._reader

    @property
    def topics(self) -> list[TopicSummary]:
        reader = self._require_open()
        out = []
        for name, info in sorted(reader.topics.items()):
            msgtype = info.msgtype or ",".join(sorted({c.msgtype for c in info.connections}))
            out.append(TopicSummary(name, msgtype, int(info.msgcount), name not in self.unknown_types))
        return out

    @property
    def start_ns(self) -> int:
        return int(self._require_open().start_time)

    @property
    def end_ns(self) -> int:
        return int(self._require_open().end_time)

    @property
    def message_count(self) -> int:
        return int(self._require_open().message_count)

    def count(self, topics: Collection[str]) -> int:
        """Messages on ``topics``."""
        return sum(t.count for t in self.topics if t.name in topics)

    def describe_topics(self) -> str:
        """``"/a (pkg/msg/A, 10), /b (...)"`` for error messages; ``"no topics"`` for an empty bag."""
        parts = [f"{t.name} ({t.msgtype}, {t.count})" for t in self.topics]
        return ", ".join(parts) if parts else "no topics"

    # -- messages ------------------------------------------------------------------------------------
    def raw_messages(
        self, topics: Collection[str] | None = None, start_ns: int | None = None, stop_ns: int | None = None
    ) -> Iterator[tuple[Any, int, bytes]]:
        """(connection, log time ns, raw bytes) in log-time order; container failures become BagError."""
        reader = self._require_open()
        conns = [c for c in reader.connections if topics is None or c.topic in topics]
        if topics is not None and not conns:
            return
        gen = reader.messages(connections=conns, start=start_ns, stop=stop_ns)
        count = 0
        while True:
            try:
                item = next(gen)
            except StopIteration:
                return
            except Exception as exc:
                raise BagError(
                    f"bag {str(self.path)!r} is damaged after {count} messages: {exc}; "
                    f"the file is truncated or corrupt ({_REPAIR_HINT[self.kind]})"
                ) from None
            count += 1
            yield item

    def fast_decoder(self, msgtype: str) -> Callable[[bytes | memoryview], Any] | None:
        """A direct decoder of ``msgtype`` (see :mod:`semantic_map.ros.fastdecode`) when the bag's layout of
        it is the shipped one, else None."""
        if msgtype not in self._fast:
            from .fastdecode import decoder_for

            self._fast[msgtype] = decoder_for(self._require_open().typestore, msgtype, self.ros_version)
        decoder: Callable[[bytes | memoryview], Any] | None = self._fast[msgtype]
        return decoder

    def deserialize(self, conn: Any, raw: bytes) -> Any | None:
        """The message object, or None (counted in :attr:`undecodable`) when no definition decodes it."""
        msgtype = conn.msgtype
        if conn.topic in self.unknown_types:
            self.undecodable[conn.topic] += 1
            return None
        reader = self._reader
        if msgtype not in self._use_shipped:
            try:
                return reader.deserialize(raw, msgtype)
            except Exception as exc:
                first_error = exc
        else:
            first_error = None
        shipped = shipped_typestore(self.ros_version)
        if msgtype in shipped.fielddefs:
            try:
                if self.ros_version == 1:
                    msg = shipped.deserialize_ros1(raw, msgtype)
                else:
                    msg = shipped.deserialize_cdr(raw, msgtype)
            except Exception:
                pass
            else:
                if msgtype not in self._use_shipped:
                    self._use_shipped.add(msgtype)
                    self.fallback_types.add(msgtype)
                    log.warning(
                        "%s: the bag's definition of %s does not decode its messages (%s); "
                        "using the shipped definition",
                        self.path,
                        msgtype,
                        first_error,
                    )
                return msg
        if first_error is not None and msgtype not in self._failed_bag_def:
            self._failed_bag_def.add(msgtype)
            log.warning("%s: cannot decode a %s message on %s: %s", self.path, msgtype, conn.topic, first_error)
        self.undecodable[conn.topic] += 1
        return None

    def messages(
        self, topics: Collection[str] | None = None, start_ns: int | None = None, stop_ns: int | None = None
    ) -> Iterator[BagMessage]:
        """Deserialised messages on ``topics`` (all when None) in log-time order."""
        for conn, t_ns, raw in self.raw_messages(topics, start_ns, stop_ns):
            msg = self.deserialize(conn, raw)
            if msg is not None:
                yield BagMessage(conn.topic, conn.msgtype, int(t_ns), msg)
