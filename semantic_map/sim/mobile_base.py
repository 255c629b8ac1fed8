"""The simulated mobile base both simulations drive: its timed path and its frames (REP-103 / REP-105).

- :class:`Trajectory`: key poses (time, x, y, yaw, path length) interpolated linearly in between, yaw
  unwrapped (a full turn in place goes from ``yaw`` to ``yaw + 2π``), so a pose is one ``np.interp`` per
  coordinate and never jumps;
- :func:`planar_transform`: ``T_map_from_base_link`` (or any planar pose) of x, y, yaw at floor height;
- :func:`camera_mount`: the two static transforms of a camera on a mast: ``base_link -> camera_link``
  (mast offset, pitched nose down about +y) and ``camera_link -> camera_optical_frame`` (the optical
  convention: z forward into the image, x right, y down; ``quat_xyzw = (-0.5, 0.5, -0.5, 0.5)``).

Pure numpy; the quaternions come from :mod:`semantic_map.rotations`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..ros.tf_buffer import RigidTransform
from ..rotations import pitch_quat_xyzw, yaw_quat_xyzw

__all__ = ["OPTICAL_FROM_LINK_XYZW", "Trajectory", "camera_mount", "planar_transform"]

OPTICAL_FROM_LINK_XYZW = (-0.5, 0.5, -0.5, 0.5)  # T_camera_link_from_optical rotation (REP-103)


@dataclass(frozen=True)
class Trajectory:
    """Key poses: time (s from the start, non-decreasing), x, y (m), yaw (rad, unwrapped), path length so far (m).

    Between keys every coordinate is interpolated linearly in time; before the first key and after the last
    the end poses hold.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    s: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.t)
        if n == 0 or any(len(a) != n for a in (self.x, self.y, self.yaw, self.s)):
            raise InputError(f"a trajectory needs at least one key and equally many t, x, y, yaw and s; got "
                             f"{[len(a) for a in (self.t, self.x, self.y, self.yaw, self.s)]}")  # fmt: skip
        if np.any(np.diff(self.t) < 0):
            raise InputError("trajectory key times must not decrease; build the keys in time order")

    @classmethod
    def from_keys(cls, keys: list[tuple[float, float, float, float, float]]) -> Trajectory:
        """From (t, x, y, yaw, s) rows."""
        a = np.array(keys, dtype=float).reshape(-1, 5)
        return cls(a[:, 0], a[:, 1], a[:, 2], a[:, 3], a[:, 4])

    @property
    def duration_s(self) -> float:
        return float(self.t[-1])

    @property
    def length_m(self) -> float:
        return float(self.s[-1])

    def at(self, t: float) -> tuple[float, float, float]:
        """(x, y, yaw) at time ``t``."""
        return (float(np.interp(t, self.t, self.x)), float(np.interp(t, self.t, self.y)),
                float(np.interp(t, self.t, self.yaw)))  # fmt: skip

    def travelled_m(self, t: float) -> float:
        """Path length driven by time ``t``."""
        return float(np.interp(t, self.t, self.s))


def planar_transform(x_m: float, y_m: float, yaw_rad: float) -> RigidTransform:
    """A pose on the floor: translation (x, y, 0), rotation ``yaw_rad`` about +z."""
    return RigidTransform((x_m, y_m, 0.0), yaw_quat_xyzw(yaw_rad))


def camera_mount(mount_xyz_m: tuple[float, float, float], pitch_rad: float) -> tuple[RigidTransform, RigidTransform]:
    """(``T_base_link_from_camera_link``, ``T_camera_link_from_optical``): a camera at ``mount_xyz_m`` in
    ``base_link``, pitched nose down by ``pitch_rad``."""
    return (RigidTransform(mount_xyz_m, pitch_quat_xyzw(pitch_rad)),
            RigidTransform((0.0, 0.0, 0.0), OPTICAL_FROM_LINK_XYZW))  # fmt: skip
