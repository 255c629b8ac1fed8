"""2D detections + the depth image they belong to + CameraInfo -> sensor-frame 3D detections.

A ``vision_msgs/Detection2DArray`` (ROS 2 Humble+: ``bbox.center.position.x/y`` and ``.theta``; ROS 1 and
older ROS 2: ``bbox.center.x/y/theta``; hypotheses as in :mod:`semantic_map.ros.detections`) is matched
with the depth image (``sensor_msgs/Image`` or ``CompressedImage``, see :mod:`semantic_map.ros.depth`)
whose stamp is nearest its own, within ``depth_tolerance_s``, and with the latest ``CameraInfo``. Each
box becomes a 3D point and box in the depth image's frame (its header's ``frame_id``) by
:func:`~semantic_map.ros.depth.box_points`; from there it takes the TF path of a 3D detection.

An array whose depth image has not arrived waits (up to ``wait_s`` of log time, and for as long as newer
depth images may still match); then it is dropped as ``no_depth`` (``no_camera_info`` when the camera
info is what is missing). Boxes without a valid depth pixel are dropped as ``no_valid_depth``; a depth
image that does not decode (unknown encoding, corrupt PNG) drops its boxes as ``bad_depth_image``, one of
another size than CameraInfo as ``depth_size_mismatch`` (a warning names the first of each). Memory: the
depth images of the last ``depth_tolerance_s + wait_s`` of stamps (at most ``MAX_DEPTH_IMAGES``), the
waiting arrays, one CameraInfo.
"""

from __future__ import annotations

import logging
import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import BagError
from .depth import CameraIntrinsics, box_points, depth_units_of_compressed, depth_units_of_image
from .detections import SensorDetection, best_hypothesis, sensor_box, stamp_ns
from .msgdefs import COMPRESSED_IMAGE
from .summary import DropReason, ReplayStats

__all__ = ["MAX_DEPTH_IMAGES", "Box2D", "DepthMatcher", "boxes_from_array"]

log = logging.getLogger("semantic_map.ros")

MAX_DEPTH_IMAGES = 64  # the depth window never holds more images than this, whatever the rates


@dataclass(frozen=True, slots=True)
class Box2D:
    """One 2D detection: raw class id (text), score, box centre and size (pixels), in-image rotation (rad)."""

    class_id: str
    score: float
    u: float
    v: float
    width: float
    height: float
    theta: float


def _center(bbox: Any) -> tuple[float, float, float]:
    c = bbox.center
    pos = getattr(c, "position", None)
    if pos is not None:  # vision_msgs 4.x (ROS 2 Humble+): Pose2D{Point2D position, theta}
        return float(pos.x), float(pos.y), float(getattr(c, "theta", 0.0))
    return float(c.x), float(c.y), float(getattr(c, "theta", 0.0))  # geometry_msgs/Pose2D


def boxes_from_array(msg: Any) -> tuple[list[Box2D], int, int, str]:
    """(boxes, entries without hypotheses, stamp ns, frame id) of a Detection2DArray."""
    out: list[Box2D] = []
    empty = 0
    for det in msg.detections:
        best = best_hypothesis(det)
        if best is None:
            empty += 1
            continue
        cid, score, _pose = best
        u, v, theta = _center(det.bbox)
        out.append(Box2D(cid, score, u, v, float(det.bbox.size_x), float(det.bbox.size_y), theta))
    return out, empty, stamp_ns(msg.header.stamp), str(msg.header.frame_id)


@dataclass
class _Depth:
    stamp_ns: int
    frame: str
    msg: Any
    compressed: bool
    depth: tuple[np.ndarray, float] | None = None  # pixels, metres per unit
    error: str | None = None

    def decoded(self) -> tuple[np.ndarray, float] | None:
        if self.depth is None and self.error is None:
            try:
                self.depth = depth_units_of_compressed(self.msg) if self.compressed else depth_units_of_image(self.msg)
            except BagError as exc:
                self.error = str(exc)
            self.msg = None  # the decoded image replaces the message
        return self.depth


@dataclass
class _Waiting:
    boxes: list[Box2D]
    no_hyp: int
    stamp_ns: int
    frame: str
    deadline_ns: int


@dataclass
class DepthMatcher:
    """Feed it the 2D detection, depth and camera-info messages in log order; it returns decoded arrays
    (``(sensor detections, entries without hypotheses)``) ready for the replay's queue."""

    stats: ReplayStats
    depth_msgtype: str
    tolerance_s: float
    wait_s: float
    window: deque[_Depth] = field(default_factory=deque)
    waiting: list[_Waiting] = field(default_factory=list)
    camera: CameraIntrinsics | None = None
    _warned: set[DropReason] = field(default_factory=set)

    def __post_init__(self) -> None:
        self.tol_ns = round(self.tolerance_s * 1e9)
        self.wait_ns = round(self.wait_s * 1e9)
        self.compressed = self.depth_msgtype == COMPRESSED_IMAGE

    # ---------------------------------------------------------------------------------------- inputs
    def on_camera_info(self, msg: Any, log_ns: int) -> list[tuple[list[SensorDetection], int]]:
        cam = CameraIntrinsics.from_msg(msg)
        if cam.valid:
            self.camera = cam
        elif self.camera is None:
            self._warn_once(DropReason.NO_CAMERA_INFO, f"a CameraInfo with no usable K or size ({cam}); ignored")
        return self._retry(log_ns)

    def on_depth(self, msg: Any, log_ns: int) -> list[tuple[list[SensorDetection], int]]:
        h = msg.header
        return self.on_image(stamp_ns(h.stamp), str(h.frame_id), msg, log_ns)

    def on_image(self, t_ns: int, frame: str, msg: Any, log_ns: int) -> list[tuple[list[SensorDetection], int]]:
        """A depth image of stamp ``t_ns`` in ``frame``: ``msg`` has the message's pixel fields (the message
        itself, or :class:`~semantic_map.ros.fastdecode.ImageFields`)."""
        self.window.append(_Depth(t_ns, frame, msg, self.compressed))
        newest = max(d.stamp_ns for d in self.window)
        horizon = newest - self.tol_ns - self.wait_ns
        while self.window and (len(self.window) > MAX_DEPTH_IMAGES or self.window[0].stamp_ns < horizon):
            self.window.popleft()
        return self._retry(log_ns)

    def on_detections(self, msg: Any, log_ns: int) -> list[tuple[list[SensorDetection], int]]:
        return self.on_boxes(boxes_from_array(msg), log_ns)

    def on_boxes(
        self, decoded: tuple[list[Box2D], int, int, str], log_ns: int
    ) -> list[tuple[list[SensorDetection], int]]:
        """A Detection2DArray already decoded (what :func:`boxes_from_array` returns)."""
        boxes, no_hyp, t_ns, frame = decoded
        if not boxes:
            return [([], no_hyp)]  # nothing to place: counted as the replay counts any array
        self.waiting.append(_Waiting(boxes, no_hyp, t_ns, frame, log_ns + self.wait_ns))
        return self._retry(log_ns)

    def expire(self, log_ns: int) -> None:
        """Drop the waiting arrays past their deadline."""
        if self.waiting and any(log_ns > w.deadline_ns for w in self.waiting):
            keep = []
            for w in self.waiting:
                if log_ns > w.deadline_ns:
                    self._drop(w, self._missing_reason())
                else:
                    keep.append(w)
            self.waiting = keep

    def finish(self) -> None:
        """The bag has ended: every waiting array is dropped."""
        for w in self.waiting:
            self._drop(w, self._missing_reason())
        self.waiting = []

    # ---------------------------------------------------------------------------------------- matching
    def _missing_reason(self) -> DropReason:
        return DropReason.NO_CAMERA_INFO if self.camera is None else DropReason.NO_DEPTH

    def _drop(self, w: _Waiting, reason: DropReason, n: int | None = None) -> None:
        st = self.stats
        st.detection_messages += 1
        st.detections_seen += len(w.boxes) + w.no_hyp
        if w.no_hyp:
            st.dropped[DropReason.NO_HYPOTHESIS] += w.no_hyp
        st.dropped[reason] += len(w.boxes) if n is None else n

    def _warn_once(self, reason: DropReason, text: str) -> None:
        if reason not in self._warned:
            self._warned.add(reason)
            log.warning("%s (dropped as %s)", text, reason.value)

    def _nearest(self, t_ns: int) -> _Depth | None:
        best: _Depth | None = None
        for d in self.window:
            gap = abs(d.stamp_ns - t_ns)
            if gap <= self.tol_ns and (best is None or gap < abs(best.stamp_ns - t_ns)):
                best = d
        return best

    def _retry(self, log_ns: int) -> list[tuple[list[SensorDetection], int]]:
        self.expire(log_ns)
        if not self.waiting or self.camera is None:
            return []
        ready: list[tuple[list[SensorDetection], int]] = []
        keep: list[_Waiting] = []
        for w in self.waiting:
            d = self._nearest(w.stamp_ns)
            if d is None:
                keep.append(w)
                continue
            result = self._place(w, d)
            if result is not None:
                ready.append(result)
        self.waiting = keep
        return ready

    def _place(self, w: _Waiting, d: _Depth) -> tuple[list[SensorDetection], int] | None:
        cam = self.camera
        assert cam is not None
        decoded = d.decoded()
        if decoded is None:
            self._warn_once(DropReason.BAD_DEPTH_IMAGE, f"depth image at {d.stamp_ns / 1e9:.3f} s: {d.error}")
            self._drop(w, DropReason.BAD_DEPTH_IMAGE)
            return None
        depth, unit_m = decoded
        if depth.shape != (cam.height, cam.width):
            self._warn_once(
                DropReason.DEPTH_SIZE_MISMATCH,
                f"depth image of {depth.shape[1]}x{depth.shape[0]} pixels, but CameraInfo says "
                f"{cam.width}x{cam.height}; record the depth image registered to its own camera's CameraInfo",
            )
            self._drop(w, DropReason.DEPTH_SIZE_MISMATCH)
            return None
        b = np.array([(x.u, x.v, x.width, x.height) for x in w.boxes], dtype=float)
        placed = box_points(depth, cam, b, unit_m=unit_m)
        frame = d.frame or w.frame
        out: list[SensorDetection] = []
        for x, ok, c, s in zip(w.boxes, placed.ok.tolist(), placed.centre_m.tolist(), placed.size_m.tolist(),
                               strict=True):  # fmt: skip
            if not ok:
                continue
            half = 0.5 * x.theta if math.isfinite(x.theta) else 0.0
            box = sensor_box(s[0], s[1], s[2], 0.0, 0.0, math.sin(half), math.cos(half))
            out.append(SensorDetection(x.class_id, x.score, (c[0], c[1], c[2]), frame, w.stamp_ns, box))
        lost = len(w.boxes) - len(out)
        if lost:
            self.stats.dropped[DropReason.NO_VALID_DEPTH] += lost
            self.stats.detections_seen += lost
        return out, w.no_hyp
