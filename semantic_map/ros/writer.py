"""Writing bags in the three forms — ROS 1 ``.bag``, ROS 2 sqlite3, ROS 2 mcap — and building messages.

The form follows the target path: ``*.bag`` is ROS 1; ``*.mcap`` and ``*.db3`` are single ROS 2 storage
files (what Foxglove opens directly); any other path is a ROS 2 bag folder (``metadata.yaml`` + storage,
mcap unless ``storage="sqlite3"``). Writes are atomic: the bag is built beside the target and moved into
place when complete, so a failed run never leaves half a bag. Message definitions are embedded, so every
reader (rosbags, ROS tools, Foxglove) can decode them.

:func:`make_message` builds a message object of any registered type from keyword fields, filling every
field not given with its zero value (recursively) — handy where ROS 1 and ROS 2 layouts differ.
:func:`make_transform` and :func:`make_tf_message` are the one builder of TF messages every writer uses.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterable
from enum import StrEnum
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import BagError
from .msgdefs import TF_MESSAGE, RosVersion, shipped_typestore

if TYPE_CHECKING:
    from .tf_buffer import RigidTransform

__all__ = ["BagForm", "BagWriter", "form_for_path", "make_header", "make_message", "make_tf_message", "make_time",
           "make_transform"]

_NP_DTYPES = {
    "bool": np.bool_, "byte": np.uint8, "char": np.uint8, "int8": np.int8, "uint8": np.uint8,
    "int16": np.int16, "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32, "int64": np.int64,
    "uint64": np.uint64, "float32": np.float32, "float64": np.float64,
}  # fmt: skip


class BagForm(StrEnum):
    """The storage form of a bag."""

    ROS1 = "ros1"  # ROS 1 .bag file
    SQLITE3 = "sqlite3"  # ROS 2 sqlite3 (folder, or a bare .db3 file)
    MCAP = "mcap"  # ROS 2 mcap (folder, or a bare .mcap file)


def form_for_path(path: str | Path, storage: str = "mcap") -> tuple[BagForm, bool]:
    """(form, bare file?) for a target path; ``storage`` chooses the ROS 2 storage of a folder."""
    suffix = Path(path).suffix.lower()
    if suffix == ".bag":
        return BagForm.ROS1, True
    if suffix == ".mcap":
        return BagForm.MCAP, True
    if suffix == ".db3":
        return BagForm.SQLITE3, True
    try:
        form = BagForm(storage)
    except ValueError:
        raise BagError(f"storage must be 'mcap' or 'sqlite3', got {storage!r}") from None
    if form is BagForm.ROS1:
        raise BagError(f"a ROS 1 bag needs a path ending in .bag, got {str(path)!r}")
    return form, False


def _zero(store: Any, desc: tuple[Any, Any]) -> Any:
    from rosbags.interfaces import Nodetype

    node, arg = desc
    if node == Nodetype.BASE:
        name = arg[0]
        if name == "string":
            return ""
        if name == "bool":
            return False
        if name.startswith("float"):
            return 0.0
        return 0
    if node == Nodetype.NAME:
        return make_message(store, arg)
    (sub_node, sub_arg), count = arg
    if node == Nodetype.ARRAY:
        if sub_node == Nodetype.BASE and sub_arg[0] in _NP_DTYPES:
            return np.zeros(count, dtype=_NP_DTYPES[sub_arg[0]])
        return [_zero(store, (sub_node, sub_arg)) for _ in range(count)]
    # sequence
    if sub_node == Nodetype.BASE and sub_arg[0] in _NP_DTYPES:
        return np.zeros(0, dtype=_NP_DTYPES[sub_arg[0]])
    return []


def make_message(store: Any, msgtype: str, **values: Any) -> Any:
    """A ``msgtype`` object of ``store`` with ``values`` set and every other field at its zero value."""
    try:
        _consts, fields = store.fielddefs[msgtype]
    except KeyError:
        raise BagError(f"message type {msgtype!r} is not registered in the type store") from None
    names = {f for f, _ in fields}
    if bad := sorted(set(values) - names):
        raise BagError(f"{msgtype} has no field(s) {bad}; its fields are {[f for f, _ in fields]}")
    kwargs = {f: values[f] if f in values else _zero(store, desc) for f, desc in fields}
    return store.types[msgtype](**kwargs)


def make_time(store: Any, stamp_ns: int) -> Any:
    sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
    return store.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)


def make_header(store: Any, stamp_ns: int, frame_id: str, seq: int = 0) -> Any:
    """``std_msgs/Header`` of the store's layout (ROS 1 has ``seq``)."""
    fields = {f for f, _ in store.fielddefs["std_msgs/msg/Header"][1]}
    extra = {"seq": seq} if "seq" in fields else {}
    return make_message(store, "std_msgs/msg/Header", stamp=make_time(store, stamp_ns), frame_id=frame_id, **extra)


def make_transform(store: Any, parent: str, child: str, stamp_ns: int, T_parent_from_child: RigidTransform) -> Any:
    """``geometry_msgs/TransformStamped`` of ``T_parent_from_child`` (translation, ``quat_xyzw``) at ``stamp_ns``."""
    tr = make_message(store, "geometry_msgs/msg/TransformStamped", header=make_header(store, stamp_ns, parent),
                      child_frame_id=child)  # fmt: skip
    t, r = tr.transform.translation, tr.transform.rotation
    t.x, t.y, t.z = (float(v) for v in T_parent_from_child.translation_m)
    r.x, r.y, r.z, r.w = (float(v) for v in T_parent_from_child.quat_xyzw)
    return tr


def make_tf_message(store: Any, transforms: Iterable[Any]) -> Any:
    """``tf2_msgs/TFMessage`` of ``TransformStamped`` messages (:func:`make_transform`)."""
    return make_message(store, TF_MESSAGE, transforms=list(transforms))


class BagWriter:
    """``with BagWriter(path) as w: c = w.add_topic("/tf", TF_MESSAGE); w.write(c, t_ns, msg)``.

    ``store`` defaults to the shipped store of the form's ROS version (:func:`shipped_typestore`).
    ``overwrite`` replaces an existing target; otherwise an existing target is a BagError.
    ``compress``: lz4 chunks (ROS 1), zstd chunks (mcap), zstd messages (sqlite3 folders; a bare .db3 is
    never compressed, since only a folder's metadata can say so).
    """

    def __init__(
        self, path: str | Path, *, storage: str = "mcap", store: Any = None, overwrite: bool = True,
        compress: bool = False,
    ) -> None:
        self.path = Path(path)
        self.form, self.bare = form_for_path(self.path, storage)
        self.ros_version: RosVersion = 1 if self.form is BagForm.ROS1 else 2
        self.store = store if store is not None else shipped_typestore(self.ros_version)
        self.overwrite = overwrite
        self.compress = compress
        self._staging: Path | None = None
        self._tmp: Path | None = None
        self._writer: Any = None
        self.count = 0

    def __enter__(self) -> BagWriter:
        if self.path.exists() and not self.overwrite:
            raise BagError(f"{str(self.path)!r} exists; remove it or allow overwriting")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._staging = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".tmp", dir=self.path.parent))
        # rosbag2 names its storage file after the bag folder: stage under the target's own name
        self._tmp = self._staging / (self.path.stem if self.bare and self.form is not BagForm.ROS1 else self.path.name)
        try:
            if self.form is BagForm.ROS1:
                from rosbags.rosbag1 import Writer as Writer1

                self._writer = Writer1(self._tmp)
                if self.compress:
                    self._writer.set_compression(Writer1.CompressionFormat.LZ4)
            else:
                from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin
                from rosbags.rosbag2 import Writer as Writer2

                plugin = StoragePlugin.MCAP if self.form is BagForm.MCAP else StoragePlugin.SQLITE3
                self._writer = Writer2(self._tmp, version=9, storage_plugin=plugin)
                if self.compress and self.form is BagForm.MCAP:
                    self._writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
                elif self.compress and not self.bare:
                    self._writer.set_compression(CompressionMode.MESSAGE, CompressionFormat.ZSTD)
            self._writer.open()
        except Exception as exc:
            shutil.rmtree(self._staging, ignore_errors=True)
            raise BagError(f"cannot create bag {str(self.path)!r}: {exc}") from None
        return self

    def add_topic(self, topic: str, msgtype: str, *, latched: bool = False) -> Any:
        """Register a topic; returns the connection handle for :meth:`write`."""
        if self.form is BagForm.ROS1:
            return self._writer.add_connection(topic, msgtype, typestore=self.store, latching=1 if latched else None)
        qos: list[Any] = []
        if latched:
            from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

            zero = QosTime(0, 0)
            qos = [Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL,
                       zero, zero, QosLiveliness.AUTOMATIC, zero, False)]  # fmt: skip
        return self._writer.add_connection(topic, msgtype, typestore=self.store, offered_qos_profiles=qos)

    def write(self, conn: Any, log_time_ns: int, msg: Any) -> None:
        if self.form is BagForm.ROS1:
            raw = self.store.serialize_ros1(msg, conn.msgtype)
        else:
            raw = self.store.serialize_cdr(msg, conn.msgtype)
        self._writer.write(conn, int(log_time_ns), raw)
        self.count += 1

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        assert self._tmp is not None and self._staging is not None
        try:
            if exc_type is not None:
                if self.form is not BagForm.ROS1 and self._writer is not None:
                    self._writer.abort()
                return
            try:
                self._writer.close()
                built = self._tmp
                if self.form is not BagForm.ROS1 and self.bare:
                    built = next(p for p in self._tmp.iterdir() if p.suffix in (".mcap", ".db3"))
                if self.path.is_dir():
                    old = self._staging / ".old"
                    os.replace(self.path, old)
                elif self.path.exists() and built.is_dir():
                    self.path.unlink()
                os.replace(built, self.path)
            except Exception as err:
                raise BagError(f"cannot finish bag {str(self.path)!r}: {err}") from None
        finally:
            shutil.rmtree(self._staging, ignore_errors=True)
