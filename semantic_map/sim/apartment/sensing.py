"""The object detector: a depth + segmentation frame in, detections in the camera's optical frame out.

Per frame (every rule and number is a :class:`~semantic_map.sim.apartment.params.SensorParams` field):

1. count the pixels of each target (object or door) with a depth return; fewer than ``min_pixels``:
   not visible (occluded, out of view, too small or too far for the depth sensor);
2. back-project up to ``max_points`` of its pixels, each depth with the sensor's noise
   (``CameraParams.depth_noise_at_1m_m * z**2``), into the optical frame; the detection's position is
   the centre of the box spanned by their trimmed percentiles, its size that box, plus a jitter
   (``position_sigma_m``). A partial view shifts the estimate to the visible part;
3. drop it when its nearest points lie beyond ``max_range_m``; doors: only in (nearly) full view
   (``door_min_extent`` of the door's width and height spanned by its points, in the map frame), miss
   with ``door_miss_probability``, label ``door``;
   objects: none at all while the robot stands in a doorway (``suppress_objects``), else miss with a
   probability falling with the pixel count (``miss_probability`` .. ``miss_probability_large``), score
   from the pixel count; a confusable object (drawn once per object, ``confusable_probability``) is
   reported under its fixed look-alike label with ``confusion_rate``;
4. add Poisson(``false_positives_per_frame``) false positives: a uniformly drawn object type at the
   back-projected point of a random pixel with a depth return, a low score;
5. emit the frame's detections by decreasing score, as non-maximum suppression does (so within a frame a
   map meets the big, clearly seen objects first).

Random draws come from the detector's own generator in a fixed order (targets by index), so a run is
reproducible bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...vocabulary import load_vocabulary
from .camera import Frame
from .confusion import CONFUSED_SCORE_FACTOR, confusion_assignment
from .floorplan import SimDoor
from .params import CameraParams, SensorParams
from .world import DOOR_LABEL, Target

__all__ = ["Detector", "SimDetection", "back_project"]

Vec3 = tuple[float, float, float]
FALSE_POSITIVE_SIZE_M = (0.2, 0.2, 0.2)


@dataclass(frozen=True, slots=True)
class SimDetection:
    """One detection in the optical frame; ``target`` is the true target index (-1: a false positive)."""

    label: str
    position_m: Vec3
    size_m: Vec3
    score: float
    target: int
    confused: bool = False


def back_project(u: np.ndarray, v: np.ndarray, z: np.ndarray, fx: float, fy: float, cx: float, cy: float
                 ) -> np.ndarray:
    """(N, 3) optical-frame points of pixels (u = column, v = row) at z-depth z."""
    return np.stack([(u + 0.5 - cx) * z / fx, (v + 0.5 - cy) * z / fy, z], axis=1)


class Detector:
    """Turns frames into detections; ``seed`` fixes every random draw."""

    def __init__(self, targets: tuple[Target, ...], sensor: SensorParams | None = None,
                 camera: CameraParams | None = None, seed: int = 0,
                 doors: dict[int, SimDoor] | None = None, vocabulary: str = "places") -> None:  # fmt: skip
        """``doors``: target index -> door geometry (for the full-view rule; without it doors need none);
        ``vocabulary``: the shipped vocabulary the objects are typed in (false positives, confusions)."""
        self.targets = targets
        self.doors = doors or {}
        self.sensor = sensor or SensorParams()
        self.camera = camera or CameraParams()
        self.rng = np.random.default_rng([seed, 0xDE7EC7])
        self.object_types = load_vocabulary(vocabulary).object_types
        self.confused_label = confusion_assignment(targets, self.sensor.confusable_probability, seed, vocabulary)

    def _score(self, pixels: int) -> float:
        S = self.sensor
        s = S.score_min + (S.score_max - S.score_min) * (1.0 - math.exp(-pixels / S.score_pixels))
        return s + S.score_sigma * float(self.rng.standard_normal())

    def _door_in_view(self, t: int, pts_optical: np.ndarray, frame: Frame) -> bool:
        door = self.doors.get(t)
        if door is None:
            return True
        T = frame.T_map_from_optical
        pw = pts_optical @ T[:3, :3].T + T[:3, 3]
        nx, ny = door.normal_xy
        along = pw[:, 0] * -ny + pw[:, 1] * nx
        q = (2.0, 98.0)
        width = float(np.subtract(*np.percentile(along, q[::-1])))
        height = float(np.subtract(*np.percentile(pw[:, 2], q[::-1])))
        need = self.sensor.door_min_extent
        return width >= need * door.width_m and height >= need * door.height_m

    def detect(self, frame: Frame, suppress_objects: bool = False) -> list[SimDetection]:
        S, rng = self.sensor, self.rng
        depth, target = frame.depth_m, frame.target
        W = depth.shape[1]
        flat_t = target.ravel()
        idx = np.flatnonzero(flat_t >= 0)
        tids = flat_t[idx]
        counts = np.bincount(tids, minlength=len(self.targets))
        order = np.argsort(tids, kind="stable")
        sorted_idx = idx[order]
        ends = np.cumsum(counts)
        flat_z = depth.ravel()
        noise_k = self.camera.depth_noise_at_1m_m
        lo_q, hi_q = S.trim_percent, 100.0 - S.trim_percent
        out: list[SimDetection] = []
        for t in np.flatnonzero(counts >= S.min_pixels):
            n = int(counts[t])
            pix = sorted_idx[ends[t] - n:ends[t]]
            if n > S.max_points:
                pix = pix[rng.integers(0, n, size=S.max_points)]
            z = flat_z[pix].astype(np.float64)
            z = z + rng.standard_normal(z.shape) * noise_k * z * z
            pts = back_project((pix % W).astype(np.float64), (pix // W).astype(np.float64), z,
                               frame.fx, frame.fy, frame.cx, frame.cy)  # fmt: skip
            lo, hi = np.percentile(pts, (lo_q, hi_q), axis=0)
            centre = (lo + hi) / 2 + S.position_sigma_m * rng.standard_normal(3)
            size = np.maximum(hi - lo, 0.01)
            u_miss = float(rng.random())
            tg = self.targets[int(t)]
            if float(np.percentile(np.linalg.norm(pts, axis=1), lo_q)) > S.max_range_m:
                continue
            if tg.is_door:
                if u_miss < S.door_miss_probability or not self._door_in_view(int(t), pts, frame):
                    continue
                label, confused, score = DOOR_LABEL, False, self._score(n)
            else:
                p_miss = S.miss_probability_large + (S.miss_probability - S.miss_probability_large) * math.exp(
                    -n / S.score_pixels)
                if suppress_objects or u_miss < p_miss:
                    continue
                score = self._score(n)
                label, confused = tg.label, False
                other = self.confused_label.get(int(t))
                if other is not None and float(rng.random()) < S.confusion_rate:
                    label, confused, score = other, True, score * CONFUSED_SCORE_FACTOR
            out.append(SimDetection(label, _vec(centre), _vec(size), _clip_score(score), int(t), confused))
        if not suppress_objects and S.false_positives_per_frame > 0:
            valid = np.flatnonzero(flat_z > 0)
            for _ in range(int(rng.poisson(S.false_positives_per_frame))):
                if valid.size == 0:
                    break
                p = int(valid[int(rng.integers(valid.size))])
                pt = back_project(np.array([float(p % W)]), np.array([float(p // W)]), np.array([float(flat_z[p])]),
                                  frame.fx, frame.fy, frame.cx, frame.cy)[0]  # fmt: skip
                label = self.object_types[int(rng.integers(len(self.object_types)))]
                score = float(rng.uniform(*S.false_positive_score))
                out.append(SimDetection(label, _vec(pt), FALSE_POSITIVE_SIZE_M, _clip_score(score), -1))
        out.sort(key=lambda d: -d.score)  # as a detector's non-maximum suppression emits them
        return out


def _vec(a: np.ndarray) -> Vec3:
    return (float(a[0]), float(a[1]), float(a[2]))


def _clip_score(s: float) -> float:
    return round(min(max(s, 0.01), 0.99), 4)
