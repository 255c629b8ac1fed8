"""``vision_msgs/Detection3DArray`` -> detections in their sensor frame, whatever the vision_msgs layout.

Layouts seen in bags:
- ROS 2 Humble and later: ``results[i].hypothesis.class_id`` (string) and ``.hypothesis.score``;
- ROS 1 Noetic (int64) and ROS 2 Foxy/Galactic (string): ``results[i].id`` and ``results[i].score``.
The best hypothesis (highest score; the first on ties) gives the class and score. The position is
``bbox.center.position`` when the box has a size, else the best hypothesis's ``pose.pose.position``
(:class:`PositionSource` overrides). When the position is the box centre and all three box edges are
> 0, the detection also carries the box (size and ``bbox.center.orientation``, sensor frame). Frame and
stamp come from the detection's own header when set, else from the array's header.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

__all__ = ["PositionSource", "SensorBox", "SensorDetection", "best_hypothesis", "detections_from_array", "stamp_ns"]


class PositionSource(StrEnum):
    """Where a detection's position is read from."""

    AUTO = "auto"  # the box centre when the box has a size, else the hypothesis pose
    BBOX = "bbox"
    HYPOTHESIS = "hypothesis"


SensorBox = tuple[tuple[float, float, float], tuple[float, float, float, float]]  # size (m), quat_xyzw


@dataclass(frozen=True, slots=True)
class SensorDetection:
    """One detection in its sensor frame: raw class id (as text), score, position (m), frame, stamp (ns),
    and the box (size, orientation in the sensor frame) when it has one."""

    class_id: str
    score: float
    position_m: tuple[float, float, float]
    frame_id: str
    stamp_ns: int
    box: SensorBox | None = None

    @property
    def finite(self) -> bool:
        x, y, z = self.position_m
        return math.isfinite(x) and math.isfinite(y) and math.isfinite(z) and math.isfinite(self.score)


def stamp_ns(stamp: Any) -> int:
    """``builtin_interfaces/Time`` (ROS 1 times are normalised to it by rosbags) in nanoseconds."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def best_hypothesis(det: Any) -> tuple[str, float, Any] | None:
    """(class id text, score, hypothesis pose or None) of the highest-scoring result; None if no results."""
    best: tuple[str, float, Any] | None = None
    for res in det.results:
        hyp = getattr(res, "hypothesis", None)
        if hyp is not None:
            cid, score = hyp.class_id, hyp.score
        else:
            cid, score = res.id, res.score
        score = float(score)
        if best is None or score > best[1] or (math.isnan(best[1]) and not math.isnan(score)):
            best = (str(cid), score, getattr(res, "pose", None))
    return best


def sensor_box(sx: float, sy: float, sz: float, qx: float, qy: float, qz: float, qw: float) -> SensorBox | None:
    """The box of a detection whose position is its box centre: None unless every edge is finite and > 0."""
    if sx > 0.0 and sy > 0.0 and sz > 0.0 and math.isfinite(sx + sy + sz):
        return ((sx, sy, sz), (qx, qy, qz, qw))
    return None


def _position(det: Any, hyp_pose: Any, source: PositionSource) -> tuple[tuple[float, float, float], SensorBox | None]:
    if source is not PositionSource.HYPOTHESIS:
        bbox = getattr(det, "bbox", None)
        if bbox is not None:
            s = bbox.size
            if source is PositionSource.BBOX or s.x != 0.0 or s.y != 0.0 or s.z != 0.0:
                p = bbox.center.position
                q = bbox.center.orientation
                box = sensor_box(float(s.x), float(s.y), float(s.z), float(q.x), float(q.y), float(q.z), float(q.w))
                return (float(p.x), float(p.y), float(p.z)), box
    if hyp_pose is not None:
        p = hyp_pose.pose.position
        return (float(p.x), float(p.y), float(p.z)), None
    return (math.nan, math.nan, math.nan), None


def detections_from_array(
    msg: Any, source: PositionSource = PositionSource.AUTO
) -> tuple[list[SensorDetection], int]:
    """The detections of one array message, and how many of its entries had no hypothesis."""
    header = msg.header
    frame = header.frame_id
    t_ns = stamp_ns(header.stamp)
    out: list[SensorDetection] = []
    empty = 0
    for det in msg.detections:
        best = best_hypothesis(det)
        if best is None:
            empty += 1
            continue
        cid, score, pose = best
        dh = getattr(det, "header", None)
        d_frame = dh.frame_id if dh is not None and dh.frame_id else frame
        d_ns = stamp_ns(dh.stamp) if dh is not None and (dh.stamp.sec or dh.stamp.nanosec) else t_ns
        position, box = _position(det, pose, source)
        out.append(SensorDetection(cid, score, position, d_frame, d_ns, box))
    return out, empty
