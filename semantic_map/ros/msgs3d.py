"""Building detection messages: the object hypothesis both detection layouts carry, and ``Detection3D``.

The one builder every writer of detections uses (the simulated walks, the apartment recorder, the
benchmarks). Layouts follow the store: ROS 2 (vision_msgs 4.x: an ``ObjectHypothesis`` with a
``class_id`` string) or ROS 1 (``id`` int64 on the hypothesis itself).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .writer import make_header, make_message

__all__ = ["detection3d_msg", "hypothesis_msg", "is_ros1_layout"]

HYPOTHESIS_WITH_POSE = "vision_msgs/msg/ObjectHypothesisWithPose"


def is_ros1_layout(store: Any) -> bool:
    """Whether ``store`` holds ROS 1's vision_msgs (integer class ids on the hypothesis)."""
    return "hypothesis" not in {f for f, _ in store.fielddefs[HYPOTHESIS_WITH_POSE][1]}


def hypothesis_msg(store: Any, class_id: str | int, score: float,
                   position_m: Sequence[float] | np.ndarray = (0.0, 0.0, 0.0)) -> Any:  # fmt: skip
    """``ObjectHypothesisWithPose`` of ``class_id`` (a string in ROS 2 layouts, an int in ROS 1's) with its
    pose at ``position_m`` (identity orientation)."""
    if is_ros1_layout(store):
        hyp = make_message(store, HYPOTHESIS_WITH_POSE, id=int(class_id), score=float(score))
    else:
        inner = make_message(store, "vision_msgs/msg/ObjectHypothesis", class_id=str(class_id), score=float(score))
        hyp = make_message(store, HYPOTHESIS_WITH_POSE, hypothesis=inner)
    p = hyp.pose.pose
    p.position.x, p.position.y, p.position.z = (float(v) for v in position_m)
    p.orientation.w = 1.0
    return hyp


def detection3d_msg(store: Any, stamp_ns: int, frame: str, class_id: str | int, score: float,
                    position_m: Sequence[float] | np.ndarray, size_m: Sequence[float] | np.ndarray) -> Any:  # fmt: skip
    """``Detection3D`` in ``frame``: one hypothesis at ``position_m`` and an axis-aligned box of ``size_m``
    (x, y, z extents in metres) centred there."""
    hyp = hypothesis_msg(store, class_id, score, position_m)
    det = make_message(store, "vision_msgs/msg/Detection3D", header=make_header(store, stamp_ns, frame), results=[hyp])
    c = det.bbox.center
    c.position.x, c.position.y, c.position.z = (float(v) for v in position_m)
    c.orientation.w = 1.0
    det.bbox.size.x, det.bbox.size.y, det.bbox.size.z = (float(v) for v in size_m)
    return det
