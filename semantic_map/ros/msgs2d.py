"""Building 2D detection, depth image and CameraInfo messages (for simulated recordings and tests).

Layouts follow the store: ROS 2 (vision_msgs 4.x: ``class_id`` strings, ``center.position``) or ROS 1
(``id`` int64, ``geometry_msgs/Pose2D`` centre). Depth encodings: ``16UC1`` (mm, 0 = no return),
``32FC1`` (m, NaN = no return) and ``compressedDepth`` (a ``CompressedImage``: 12-byte header + PNG of
the 16UC1 millimetres).
"""

from __future__ import annotations

from enum import StrEnum
from typing import Any

import numpy as np

from .depth import COMPRESSED_DEPTH_HEADER, CameraIntrinsics, encode_png16
from .msgdefs import CAMERA_INFO, COMPRESSED_IMAGE, DETECTION2D_ARRAY, IMAGE
from .msgs3d import hypothesis_msg
from .writer import make_header, make_message

__all__ = ["DepthEncoding", "camera_info_msg", "depth_msg", "depth_msgtype", "detection2d_array_msg"]


class DepthEncoding(StrEnum):
    """How a depth image is written."""

    MM16 = "16UC1"
    M32 = "32FC1"
    COMPRESSED = "compressedDepth"


def depth_msgtype(encoding: DepthEncoding) -> str:
    return COMPRESSED_IMAGE if encoding is DepthEncoding.COMPRESSED else IMAGE


def depth_msg(store: Any, stamp_ns: int, frame: str, depth_m: np.ndarray, encoding: DepthEncoding) -> Any:
    """A depth image message of (H, W) metres (0 or NaN = no return)."""
    header = make_header(store, stamp_ns, frame)
    z = np.asarray(depth_m, dtype=np.float64)
    h, w = z.shape
    if encoding is DepthEncoding.M32:
        f = np.where(np.isfinite(z) & (z > 0), z, np.nan).astype("<f4")
        return make_message(store, IMAGE, header=header, height=h, width=w, encoding="32FC1", is_bigendian=0,
                            step=4 * w, data=f.view(np.uint8).reshape(-1))  # fmt: skip
    mm = np.where(np.isfinite(z) & (z > 0), np.clip(np.rint(z * 1000.0), 0, 65535), 0).astype("<u2")
    if encoding is DepthEncoding.MM16:
        return make_message(store, IMAGE, header=header, height=h, width=w, encoding="16UC1", is_bigendian=0,
                            step=2 * w, data=mm.view(np.uint8).reshape(-1))  # fmt: skip
    payload = COMPRESSED_DEPTH_HEADER.pack(0, 0.0, 0.0) + encode_png16(mm)
    return make_message(store, COMPRESSED_IMAGE, header=header, format="16UC1; compressedDepth png",
                        data=np.frombuffer(payload, dtype=np.uint8).copy())  # fmt: skip


def camera_info_msg(store: Any, stamp_ns: int, frame: str, cam: CameraIntrinsics) -> Any:
    """CameraInfo of a pinhole camera without distortion (K, R = I, P = [K | 0])."""
    k = np.array([cam.fx, 0.0, cam.cx, 0.0, cam.fy, cam.cy, 0.0, 0.0, 1.0])
    p = np.array([cam.fx, 0.0, cam.cx, 0.0, 0.0, cam.fy, cam.cy, 0.0, 0.0, 0.0, 1.0, 0.0])
    fields = {f for f, _ in store.fielddefs[CAMERA_INFO][1]}
    names = ("k", "r", "p", "d") if "k" in fields else ("K", "R", "P", "D")
    values = {names[0]: k, names[1]: np.eye(3).reshape(-1), names[2]: p, names[3]: np.zeros(5)}
    return make_message(store, CAMERA_INFO, header=make_header(store, stamp_ns, frame), height=cam.height,
                        width=cam.width, distortion_model="plumb_bob", **values)  # fmt: skip


def detection2d_array_msg(
    store: Any, stamp_ns: int, frame: str, boxes: list[tuple[str | int, float, float, float, float, float]]
) -> Any:
    """A Detection2DArray of boxes ``(class id, score, centre u, centre v, width, height)`` in pixels; the
    class id is a string in ROS 2 layouts and an int in ROS 1's."""
    dets = []
    for cid, score, u, v, w, h in boxes:
        hyp = hypothesis_msg(store, cid, score)
        det = make_message(store, "vision_msgs/msg/Detection2D", header=make_header(store, stamp_ns, frame),
                           results=[hyp])  # fmt: skip
        c = det.bbox.center
        if hasattr(c, "position"):
            c.position.x, c.position.y = float(u), float(v)
        else:
            c.x, c.y = float(u), float(v)
        det.bbox.size_x, det.bbox.size_y = float(w), float(h)
        dets.append(det)
    return make_message(store, DETECTION2D_ARRAY, header=make_header(store, stamp_ns, frame), detections=dets)
