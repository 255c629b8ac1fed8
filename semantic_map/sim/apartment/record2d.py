"""The apartment recorded as a 2D detector and an RGB-D camera give it (``RecordParams.detections = "2d"``).

Per rendered frame, all stamped with the image's time in ``camera_optical_frame``:
- ``/camera/depth/image_raw``: ``sensor_msgs/Image`` 16UC1 (mm, 0 = no return), the render downsampled by
  ``depth_scale`` (every ``depth_scale``-th pixel), with the camera's depth noise
  (``CameraParams.depth_noise_at_1m_m * z**2``, its own random generator);
- ``/camera/depth/camera_info``: ``sensor_msgs/CameraInfo`` of that image (K scaled, ROS pixel-centre
  convention: ``cx = W / 2 - 0.5``);
- ``/detections``: ``vision_msgs/Detection2DArray``: per detection the pixel bounding box of its target in
  the segmentation render (false positives: the 0.2 m box around their point, projected), in the
  depth image's pixels; same classes and scores as the 3D recording.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...ros.depth import CameraIntrinsics
from ...ros.msgdefs import CAMERA_INFO, DETECTION2D_ARRAY, IMAGE
from ...ros.msgs2d import DepthEncoding, camera_info_msg, depth_msg, detection2d_array_msg
from .camera import Frame
from .sensing import SimDetection

__all__ = ["DEPTH_TOPIC", "INFO_TOPIC", "Recorder2D", "target_boxes"]

DEPTH_TOPIC = "/camera/depth/image_raw"
INFO_TOPIC = "/camera/depth/camera_info"


def target_boxes(target: np.ndarray, n_targets: int) -> np.ndarray:
    """(n_targets, 4) pixel bounds (u min, u max, v min, v max; inclusive) of each target in a target image;
    -1 rows for targets not in view."""
    flat = target.ravel()
    idx = np.flatnonzero(flat >= 0)
    t = flat[idx]
    W = target.shape[1]
    u, v = idx % W, idx // W
    out = np.full((n_targets, 4), -1, dtype=np.int64)
    if t.size == 0:
        return out
    big = np.iinfo(np.int64).max
    lo_u = np.full(n_targets, big)
    lo_v = np.full(n_targets, big)
    hi_u = np.full(n_targets, -1)
    hi_v = np.full(n_targets, -1)
    np.minimum.at(lo_u, t, u)
    np.minimum.at(lo_v, t, v)
    np.maximum.at(hi_u, t, u)
    np.maximum.at(hi_v, t, v)
    seen = hi_u >= 0
    out[seen] = np.stack([lo_u, hi_u, lo_v, hi_v], axis=1)[seen]
    return out


class Recorder2D:
    """Writes the 2D detections, depth image and CameraInfo of each frame."""

    def __init__(self, writer: Any, frame_id: str, width: int, height: int, fx: float, scale: int, ids: dict[str, int],
                 unknown_id: int, seed: int, noise_at_1m_m: float) -> None:  # fmt: skip
        self.w = writer
        self.frame_id = frame_id
        self.scale = scale
        self.ids = ids
        self.unknown_id = unknown_id
        self.ros1 = writer.ros_version == 1
        self.noise_k = noise_at_1m_m
        self.rng = np.random.default_rng([seed, 0xDE9])
        w, h = len(range(0, width, scale)), len(range(0, height, scale))
        self.cam = CameraIntrinsics(w, h, fx / scale, fx / scale, width / 2 / scale - 0.5, height / 2 / scale - 0.5)
        self.fx_full = fx
        self.c_det = writer.add_topic("/detections", DETECTION2D_ARRAY)
        self.c_depth = writer.add_topic(DEPTH_TOPIC, IMAGE)
        self.c_info = writer.add_topic(INFO_TOPIC, CAMERA_INFO)

    def _box(self, d: SimDetection, bounds: np.ndarray, frame: Frame) -> tuple[float, float, float, float]:
        s = self.scale
        if d.target >= 0 and bounds[d.target, 0] >= 0:
            u0, u1, v0, v1 = (float(x) for x in bounds[d.target])
        else:  # a false positive: its 3D box projected
            x, y, z = d.position_m
            half = 0.5 * d.size_m[0] * frame.fx / max(z, 1e-3)
            uc, vc = x * frame.fx / z + frame.cx - 0.5, y * frame.fy / z + frame.cy - 0.5
            u0, u1, v0, v1 = uc - half, uc + half, vc - half, vc + half
        # full-resolution pixels u0..u1 cover [u0, u1 + 1); in the scaled image, pixel centres at integers
        return ((u0 + u1 + 1) / 2 / s - 0.5, (v0 + v1 + 1) / 2 / s - 0.5, (u1 - u0 + 1) / s, (v1 - v0 + 1) / s)

    def write(self, log_ns: int, stamp_ns: int, frame: Frame, dets: list[SimDetection]) -> int:
        """Write one frame (depth and camera info before the detections); returns the messages written."""
        st, s = self.w.store, self.scale
        z = frame.depth_m[s // 2 :: s, s // 2 :: s].astype(np.float64)
        z = z[: self.cam.height, : self.cam.width]
        if self.noise_k > 0:
            z = z + self.rng.standard_normal(z.shape) * self.noise_k * z * z
        z[frame.depth_m[s // 2 :: s, s // 2 :: s][: self.cam.height, : self.cam.width] <= 0] = 0.0
        self.w.write(self.c_depth, log_ns - 2000, depth_msg(st, stamp_ns, self.frame_id, z, DepthEncoding.MM16))
        self.w.write(self.c_info, log_ns - 1000, camera_info_msg(st, stamp_ns, self.frame_id, self.cam))
        n_targets = int(frame.target.max()) + 1 if frame.target.size else 0
        n_targets = max(n_targets, max((d.target for d in dets), default=-1) + 1)
        bounds = target_boxes(frame.target, n_targets)
        boxes = []
        for d in dets:
            cid: str | int = self.ids.get(d.label, self.unknown_id) if self.ros1 else d.label
            boxes.append((cid, d.score, *self._box(d, bounds, frame)))
        self.w.write(self.c_det, log_ns, detection2d_array_msg(st, stamp_ns, self.frame_id, boxes))
        return 3
