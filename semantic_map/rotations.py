"""Quaternions of rotations about one axis: the one place a yaw (or a camera's pitch) becomes a quaternion.

scipy's ``Rotation`` computes them, and they are returned as it gives them, not canonicalised: a rotation by
``a`` about one axis has ``w = cos(a / 2)``, so an unwrapped yaw beyond ±π (a robot that has turned more
than half a circle) gives ``w < 0``, the same rotation as ``-q``. Components are Python floats, in the order
the name says: ``quat_xyzw`` is ROS's order, ``quat_wxyz`` MuJoCo's.
"""

from __future__ import annotations

from scipy.spatial.transform import Rotation

__all__ = ["Quat", "pitch_quat_xyzw", "wxyz_from_xyzw", "yaw_quat_wxyz", "yaw_quat_xyzw"]

Quat = tuple[float, float, float, float]


def _about(axis: str, angle_rad: float) -> Quat:
    x, y, z, w = Rotation.from_euler(axis, float(angle_rad)).as_quat(canonical=False)
    return (float(x), float(y), float(z), float(w))


def yaw_quat_xyzw(yaw_rad: float) -> Quat:
    """``quat_xyzw`` of a rotation by ``yaw_rad`` about +z (counter-clockwise seen from above)."""
    return _about("z", yaw_rad)


def pitch_quat_xyzw(pitch_rad: float) -> Quat:
    """``quat_xyzw`` of a rotation by ``pitch_rad`` about +y (in REP-103's x forward, z up: nose down)."""
    return _about("y", pitch_rad)


def wxyz_from_xyzw(q_xyzw: Quat) -> Quat:
    """The same quaternion in MuJoCo's order."""
    x, y, z, w = q_xyzw
    return (w, x, y, z)


def yaw_quat_wxyz(yaw_rad: float) -> Quat:
    """``quat_wxyz`` (MuJoCo's order) of a rotation by ``yaw_rad`` about +z."""
    return wxyz_from_xyzw(yaw_quat_xyzw(yaw_rad))
