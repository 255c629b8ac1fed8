"""The options of a replay (:class:`ReplayOptions`, every choice with its default) and the records it yields
besides detections (:class:`Pose`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

from ..errors import InputError
from .detections import PositionSource
from .label_map import LabelMap

__all__ = ["MAX_DURATION_S", "Pose", "ReplayOptions", "resolve_options"]

MAX_DURATION_S = 1e6  # no duration option may exceed this (about 11.6 days; nanoseconds stay far inside int64)


@dataclass(frozen=True)
class ReplayOptions:
    """Every choice of a replay, with its default.

    detections_topic: the Detection3DArray topic; None finds it by type (the one with most messages).
    label_map: class ids -> vocabulary types: a LabelMap, a shipped name (``coco80``, ``coco80-index``,
      ``vocabulary``) or a YAML/JSON file; None: the shipped map a ``vision_msgs/VisionInfo`` message of the
      bag names (``database_location: semantic_map/label_maps/<name>``), else ``coco80``.
    min_score: detections whose best hypothesis scores below this are dropped (``low_score``).
    map_frame: the frame of the map; ``map`` falls back to ``odom`` (warning) when the bag has no ``map``.
    base_frame: the robot frame whose origin makes the trajectory.
    tf_wait_s: how long (bag time, after a detection message arrives) it may wait for its transform.
    tf_cache_s: dynamic TF history kept per edge (tf2's default is 10 s).
    pose_period_s: the trajectory is sampled every this many seconds of stamp time.
    position_source: where a detection's position is read (box centre or hypothesis pose).
    detections2d_topic: a ``vision_msgs/Detection2DArray`` topic to read instead of 3D detections; None:
      found by type when the bag has no Detection3DArray topic.
    depth_topic, camera_info_topic: the depth image (``sensor_msgs/Image`` or ``CompressedImage``) and
      ``CameraInfo`` topics of 2D detections; None: found by type (see :mod:`semantic_map.ros.topics2d`).
    depth_tolerance_s: a 2D detection takes the depth image nearest its stamp, at most this far.
    """

    detections_topic: str | None = None
    label_map: LabelMap | str | Path | None = None
    min_score: float = 0.0
    map_frame: str = "map"
    base_frame: str = "base_link"
    tf_wait_s: float = 0.5
    tf_cache_s: float = 10.0
    pose_period_s: float = 0.2
    position_source: PositionSource = PositionSource.AUTO
    detections2d_topic: str | None = None
    depth_topic: str | None = None
    camera_info_topic: str | None = None
    depth_tolerance_s: float = 0.05

    def __post_init__(self) -> None:
        tol = float(self.depth_tolerance_s)
        if not (math.isfinite(tol) and 0 <= tol <= MAX_DURATION_S):
            raise InputError(f"depth_tolerance_s must be a number of seconds in [0, {MAX_DURATION_S:g}], "
                             f"got {self.depth_tolerance_s!r}")  # fmt: skip
        object.__setattr__(self, "depth_tolerance_s", tol)
        for name in ("tf_wait_s", "tf_cache_s", "pose_period_s"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and 0 < v <= MAX_DURATION_S):
                raise InputError(
                    f"{name} must be a positive number of seconds up to {MAX_DURATION_S:g}, got {getattr(self, name)!r}"
                )
            object.__setattr__(self, name, v)
        ms = float(self.min_score)
        if not (0.0 <= ms <= 1.0):
            raise InputError(f"min_score must lie in [0, 1], got {self.min_score!r}")
        object.__setattr__(self, "min_score", ms)
        object.__setattr__(self, "position_source", PositionSource(self.position_source))
        if not self.map_frame or not self.base_frame:
            raise InputError("map_frame and base_frame must be non-empty frame names")


def resolve_options(options: ReplayOptions | None, overrides: dict[str, Any]) -> ReplayOptions:
    """``options`` (or the defaults) with keyword overrides; unknown keys raise InputError."""
    base = options or ReplayOptions()
    names = {f.name for f in fields(ReplayOptions)}
    if bad := sorted(set(overrides) - names):
        raise InputError(f"unknown replay option(s) {bad}; the options are {sorted(names)}")
    return replace(base, **overrides) if overrides else base


@dataclass(frozen=True, slots=True)
class Pose:
    """A robot pose sample: stamp (s) and the base frame's origin in the map frame (m)."""

    stamp: float
    position: tuple[float, float, float]
