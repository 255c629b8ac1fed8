"""Direct decoders for the message types a replay reads in bulk: ``Detection3DArray``, ``Detection2DArray``,
``TFMessage`` and the depth camera's ``sensor_msgs/Image``.

rosbags' generic deserialiser builds a Python object for every field (a covariance array per hypothesis, a
header per detection ...). A replay needs a few fields, so for the layouts it knows — ROS 2 (Humble+, CDR
little endian) and ROS 1 (Noetic) — it reads them straight from the bytes and skips the rest. A decoder
is used for a connection only when the bag's definition of the type (with every type it refers to) is
field for field the shipped one (:func:`layout_matches`); anything else goes through rosbags. A test
checks the decoders against rosbags on random messages.

Outputs: ``decode_detections`` -> (list of :class:`~semantic_map.ros.detections.SensorDetection`,
entries without hypotheses), the same as ``detections_from_array`` with ``PositionSource.AUTO``;
``decode_detections2d`` -> (list of :class:`~semantic_map.ros.depth_match.Box2D`, entries without hypotheses,
stamp ns, frame id), the same as ``boxes_from_array``; ``decode_tf`` -> list of (parent, child, stamp ns,
translation, quat_xyzw); ``decode_image`` -> (stamp ns, frame id, :class:`ImageFields`), the fields
:func:`~semantic_map.ros.depth.depth_units_of_image` reads, ``data`` a view of the raw bytes (rosbags copies
the pixels, about 0.6 MB a 640x480 depth image).
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .depth_match import Box2D
from .detections import SensorDetection, sensor_box
from .msgdefs import (
    DETECTION2D_ARRAY,
    DETECTION3D_ARRAY,
    IMAGE,
    TF_MESSAGE,
    TF_MESSAGE_ROS1_OLD,
    RosVersion,
    dependencies,
    shipped_typestore,
)

__all__ = ["ImageFields", "decode_detections", "decode_detections2d", "decode_image", "decode_tf", "decoder_for",
           "layout_matches"]

_U32 = struct.Struct("<I")
_I32U32 = struct.Struct("<iI")
_U32U32 = struct.Struct("<II")
_U32U32U32 = struct.Struct("<III")
_F64 = struct.Struct("<d")
_F64x3 = struct.Struct("<3d")
_F64x7 = struct.Struct("<7d")
_I64F64 = struct.Struct("<qd")
_F64x10 = struct.Struct("<10d")
_F64x5 = struct.Struct("<5d")

Boxes2D = tuple[list[Box2D], int, int, str]  # boxes, entries without hypotheses, stamp ns, frame id

Transform = tuple[str, str, int, tuple[float, float, float], tuple[float, float, float, float]]


@dataclass(frozen=True, slots=True)
class ImageFields:
    """The pixel fields of a ``sensor_msgs/Image``; ``data`` is a view of the message's bytes."""

    height: int
    width: int
    encoding: str
    is_bigendian: int
    step: int
    data: memoryview


Image = tuple[int, str, ImageFields]  # stamp ns, frame id, pixels


def _canon(fielddefs: dict[str, Any], name: str) -> list[tuple[str, Any]]:
    return [(n, tuple(fields)) for n in sorted(dependencies(fielddefs, name)) for fields in [fielddefs[n][1]]]


def layout_matches(store: Any, msgtype: str, ros_version: RosVersion) -> bool:
    """True when ``store`` defines ``msgtype`` (and its dependencies) exactly as the shipped store does."""
    shipped = shipped_typestore(ros_version)
    if msgtype not in store.fielddefs or msgtype not in shipped.fielddefs:
        return False
    try:
        return _canon(store.fielddefs, msgtype) == _canon(shipped.fielddefs, msgtype)
    except (KeyError, TypeError, ValueError):
        return False


# ------------------------------------------------------------------------------------------- ROS 2 CDR
def _cdr_string(buf: memoryview, pos: int) -> tuple[str, int]:
    pos = (pos + 3) & ~3
    (n,) = _U32.unpack_from(buf, pos)
    pos += 4
    text = bytes(buf[pos : pos + n - 1]).decode() if n else ""
    return text, pos + n


def _cdr_header(buf: memoryview, pos: int) -> tuple[int, str, int]:
    pos = (pos + 3) & ~3
    sec, nsec = _I32U32.unpack_from(buf, pos)
    frame, pos = _cdr_string(buf, pos + 8)
    return sec * 1_000_000_000 + nsec, frame, pos


def _cdr_best_result(buf: memoryview, pos: int) -> tuple[tuple[str, float, tuple[float, float, float]] | None, int]:
    """The highest-scoring ObjectHypothesisWithPose of the ``results`` sequence at ``pos`` (a NaN score loses to
    any number; None for no results) and the position after the sequence."""
    pos = (pos + 3) & ~3
    (n_res,) = _U32.unpack_from(buf, pos)
    pos += 4
    best: tuple[str, float, tuple[float, float, float]] | None = None
    for _r in range(n_res):
        cid, pos = _cdr_string(buf, pos)
        pos = (pos + 7) & ~7
        (score,) = _F64.unpack_from(buf, pos)
        px, py, pz = _F64x3.unpack_from(buf, pos + 8)
        pos += 8 + 56 + 288  # score, pose (7 doubles), covariance (36 doubles)
        if best is None or score > best[1] or (best[1] != best[1] and score == score):
            best = (cid, score, (px, py, pz))
    return best, pos


def _decode_detections_cdr(raw: bytes | memoryview) -> tuple[list[SensorDetection], int]:
    buf = memoryview(raw)[4:]  # offsets are relative to the end of the encapsulation header
    stamp, frame, pos = _cdr_header(buf, 0)
    pos = (pos + 3) & ~3
    (n_det,) = _U32.unpack_from(buf, pos)
    pos += 4
    out: list[SensorDetection] = []
    empty = 0
    u32, f64, f64x3 = _U32.unpack_from, _F64.unpack_from, _F64x3.unpack_from
    for _ in range(n_det):
        # _cdr_header and _cdr_best_result inlined (the loop runs once per detection)
        pos = (pos + 3) & ~3
        sec, nsec = _I32U32.unpack_from(buf, pos)
        (n,) = u32(buf, pos + 8)  # pos + 8 is 4-aligned: the frame id string
        pos += 12
        d_frame = bytes(buf[pos : pos + n - 1]).decode() if n else ""
        pos += n
        d_stamp = sec * 1_000_000_000 + nsec
        pos = (pos + 3) & ~3
        (n_res,) = u32(buf, pos)
        pos += 4
        best: tuple[str, float, tuple[float, float, float]] | None = None
        for _r in range(n_res):
            pos = (pos + 3) & ~3
            (n,) = u32(buf, pos)
            pos += 4
            cid = bytes(buf[pos : pos + n - 1]).decode() if n else ""
            pos = (pos + n + 7) & ~7
            (score,) = f64(buf, pos)
            px, py, pz = f64x3(buf, pos + 8)
            pos += 8 + 56 + 288  # score, pose (7 doubles), covariance (36 doubles)
            if best is None or score > best[1] or (best[1] != best[1] and score == score):
                best = (cid, score, (px, py, pz))
        pos = (pos + 7) & ~7
        bx, by, bz, qx, qy, qz, qw, sx, sy, sz = _F64x10.unpack_from(buf, pos)
        pos = (pos + 83) & ~3  # the detection's id string (unused): skipped, not decoded
        (n_id,) = u32(buf, pos)
        pos += 4 + n_id
        if best is None:
            empty += 1
            continue
        if sx != 0.0 or sy != 0.0 or sz != 0.0:
            position, box = (bx, by, bz), sensor_box(sx, sy, sz, qx, qy, qz, qw)
        else:
            position, box = best[2], None
        out.append(SensorDetection(best[0], best[1], position, d_frame or frame, d_stamp if d_stamp else stamp, box))
    return out, empty


def _decode_detections2d_cdr(raw: bytes | memoryview) -> Boxes2D:
    buf = memoryview(raw)[4:]
    stamp, frame, pos = _cdr_header(buf, 0)
    pos = (pos + 3) & ~3
    (n_det,) = _U32.unpack_from(buf, pos)
    pos += 4
    out: list[Box2D] = []
    empty = 0
    for _ in range(n_det):
        _s, _f, pos = _cdr_header(buf, pos)
        best, pos = _cdr_best_result(buf, pos)
        pos = (pos + 7) & ~7
        u, v, theta, sx, sy = _F64x5.unpack_from(buf, pos)  # center.position.x/y, center.theta, size_x/y
        _id, pos = _cdr_string(buf, pos + 40)
        if best is None:
            empty += 1
            continue
        out.append(Box2D(best[0], best[1], u, v, sx, sy, theta))
    return out, empty, stamp, frame


def _decode_tf_cdr(raw: bytes | memoryview) -> list[Transform]:
    buf = memoryview(raw)[4:]
    (n,) = _U32.unpack_from(buf, 0)
    pos = 4
    out: list[Transform] = []
    for _ in range(n):
        stamp, parent, pos = _cdr_header(buf, pos)
        child, pos = _cdr_string(buf, pos)
        pos = (pos + 7) & ~7
        v = _F64x7.unpack_from(buf, pos)
        pos += 56
        out.append((parent, child, stamp, (v[0], v[1], v[2]), (v[3], v[4], v[5], v[6])))
    return out


def _decode_image_cdr(raw: bytes | memoryview) -> Image:
    buf = memoryview(raw)[4:]
    stamp, frame, pos = _cdr_header(buf, 0)
    pos = (pos + 3) & ~3
    height, width = _U32U32.unpack_from(buf, pos)
    encoding, pos = _cdr_string(buf, pos + 8)
    big = buf[pos]
    pos = (pos + 1 + 3) & ~3
    step, n = _U32U32.unpack_from(buf, pos)
    pos += 8
    if pos + n > len(buf):
        raise ValueError(f"image data of {n} bytes runs past the message's {len(buf)}")
    return stamp, frame, ImageFields(height, width, encoding, big, step, buf[pos : pos + n])


# ------------------------------------------------------------------------------------------- ROS 1
def _r1_string(buf: memoryview, pos: int) -> tuple[str, int]:
    (n,) = _U32.unpack_from(buf, pos)
    pos += 4
    return bytes(buf[pos : pos + n]).decode(), pos + n


def _r1_header(buf: memoryview, pos: int) -> tuple[int, str, int]:
    _seq, sec, nsec = _U32U32U32.unpack_from(buf, pos)
    frame, pos = _r1_string(buf, pos + 12)
    return sec * 1_000_000_000 + nsec, frame, pos


def _r1_skip_pointcloud2(buf: memoryview, pos: int) -> int:
    _s, _f, pos = _r1_header(buf, pos)
    pos += 8  # height, width
    (n_fields,) = _U32.unpack_from(buf, pos)
    pos += 4
    for _ in range(n_fields):
        (n,) = _U32.unpack_from(buf, pos)
        pos += 4 + n + 4 + 1 + 4  # name, offset, datatype, count
    pos += 1 + 8  # is_bigendian, point_step, row_step
    (n_data,) = _U32.unpack_from(buf, pos)
    return pos + 4 + n_data + 1  # data, is_dense


def _r1_best_result(buf: memoryview, pos: int) -> tuple[tuple[str, float, tuple[float, float, float]] | None, int]:
    """ROS 1's :func:`_cdr_best_result`: ids are int64 there."""
    (n_res,) = _U32.unpack_from(buf, pos)
    pos += 4
    best: tuple[str, float, tuple[float, float, float]] | None = None
    for _r in range(n_res):
        cid, score = _I64F64.unpack_from(buf, pos)
        px, py, pz = _F64x3.unpack_from(buf, pos + 16)
        pos += 16 + 56 + 288  # id, score, pose (7 doubles), covariance (36 doubles)
        if best is None or score > best[1] or (best[1] != best[1] and score == score):
            best = (str(cid), score, (px, py, pz))
    return best, pos


def _decode_detections_ros1(raw: bytes | memoryview) -> tuple[list[SensorDetection], int]:
    buf = memoryview(raw)
    stamp, frame, pos = _r1_header(buf, 0)
    (n_det,) = _U32.unpack_from(buf, pos)
    pos += 4
    out: list[SensorDetection] = []
    empty = 0
    for _ in range(n_det):
        d_stamp, d_frame, pos = _r1_header(buf, pos)
        best, pos = _r1_best_result(buf, pos)
        bx, by, bz, qx, qy, qz, qw, sx, sy, sz = _F64x10.unpack_from(buf, pos)
        pos = _r1_skip_pointcloud2(buf, pos + 80)
        if best is None:
            empty += 1
            continue
        if sx != 0.0 or sy != 0.0 or sz != 0.0:
            position, box = (bx, by, bz), sensor_box(sx, sy, sz, qx, qy, qz, qw)
        else:
            position, box = best[2], None
        out.append(SensorDetection(best[0], best[1], position, d_frame or frame, d_stamp if d_stamp else stamp, box))
    return out, empty


def _r1_skip_image(buf: memoryview, pos: int) -> int:
    _s, _f, pos = _r1_header(buf, pos)
    pos += 8  # height, width
    (n,) = _U32.unpack_from(buf, pos)
    pos += 4 + n + 1 + 4  # encoding, is_bigendian, step
    (n_data,) = _U32.unpack_from(buf, pos)
    return pos + 4 + n_data


def _decode_detections2d_ros1(raw: bytes | memoryview) -> Boxes2D:
    buf = memoryview(raw)
    stamp, frame, pos = _r1_header(buf, 0)
    (n_det,) = _U32.unpack_from(buf, pos)
    pos += 4
    out: list[Box2D] = []
    empty = 0
    for _ in range(n_det):
        _s, _f, pos = _r1_header(buf, pos)
        best, pos = _r1_best_result(buf, pos)
        u, v, theta, sx, sy = _F64x5.unpack_from(buf, pos)  # geometry_msgs/Pose2D x, y, theta; size_x/y
        pos = _r1_skip_image(buf, pos + 40)
        if best is None:
            empty += 1
            continue
        out.append(Box2D(best[0], best[1], u, v, sx, sy, theta))
    return out, empty, stamp, frame


def _decode_image_ros1(raw: bytes | memoryview) -> Image:
    buf = memoryview(raw)
    stamp, frame, pos = _r1_header(buf, 0)
    height, width = _U32U32.unpack_from(buf, pos)
    encoding, pos = _r1_string(buf, pos + 8)
    big = buf[pos]
    step, n = _U32U32.unpack_from(buf, pos + 1)
    pos += 9
    if pos + n > len(buf):
        raise ValueError(f"image data of {n} bytes runs past the message's {len(buf)}")
    return stamp, frame, ImageFields(height, width, encoding, big, step, buf[pos : pos + n])


def _decode_tf_ros1(raw: bytes | memoryview) -> list[Transform]:
    buf = memoryview(raw)
    (n,) = _U32.unpack_from(buf, 0)
    pos = 4
    out: list[Transform] = []
    for _ in range(n):
        stamp, parent, pos = _r1_header(buf, pos)
        child, pos = _r1_string(buf, pos)
        v = _F64x7.unpack_from(buf, pos)
        pos += 56
        out.append((parent, child, stamp, (v[0], v[1], v[2]), (v[3], v[4], v[5], v[6])))
    return out


def decode_detections(raw: bytes | memoryview, ros_version: RosVersion) -> tuple[list[SensorDetection], int]:
    """Detections of a raw Detection3DArray of the shipped layout (ValueError/struct.error if malformed)."""
    if ros_version == 2:
        if bytes(raw[:2]) != b"\x00\x01":
            raise ValueError("not little-endian CDR")
        return _decode_detections_cdr(raw)
    return _decode_detections_ros1(raw)


def decode_detections2d(raw: bytes | memoryview, ros_version: RosVersion) -> Boxes2D:
    """Boxes of a raw Detection2DArray of the shipped layout (ValueError/struct.error if malformed)."""
    if ros_version == 2:
        if bytes(raw[:2]) != b"\x00\x01":
            raise ValueError("not little-endian CDR")
        return _decode_detections2d_cdr(raw)
    return _decode_detections2d_ros1(raw)


def decode_tf(raw: bytes | memoryview, ros_version: RosVersion) -> list[Transform]:
    """Transforms of a raw TFMessage (tf2_msgs or ROS 1 tf) of the shipped layout."""
    if ros_version == 2:
        if bytes(raw[:2]) != b"\x00\x01":
            raise ValueError("not little-endian CDR")
        return _decode_tf_cdr(raw)
    return _decode_tf_ros1(raw)


def decode_image(raw: bytes | memoryview, ros_version: RosVersion) -> Image:
    """Stamp, frame and pixel fields of a raw ``sensor_msgs/Image`` of the shipped layout."""
    if ros_version == 2:
        if bytes(raw[:2]) != b"\x00\x01":
            raise ValueError("not little-endian CDR")
        return _decode_image_cdr(raw)
    return _decode_image_ros1(raw)


def decoder_for(store: Any, msgtype: str, ros_version: RosVersion) -> Callable[[bytes | memoryview], Any] | None:
    """The direct decoder of ``msgtype`` when the bag's layout of it is the shipped one, else None."""
    if msgtype == DETECTION3D_ARRAY and layout_matches(store, msgtype, ros_version):
        return lambda raw: decode_detections(raw, ros_version)
    if msgtype == DETECTION2D_ARRAY and layout_matches(store, msgtype, ros_version):
        return lambda raw: decode_detections2d(raw, ros_version)
    if msgtype in (TF_MESSAGE, TF_MESSAGE_ROS1_OLD) and layout_matches(store, msgtype, ros_version):
        return lambda raw: decode_tf(raw, ros_version)
    if msgtype == IMAGE and layout_matches(store, msgtype, ros_version):
        return lambda raw: decode_image(raw, ros_version)
    return None
