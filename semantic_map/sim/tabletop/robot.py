"""The simulated robot's primitives: a mocap pusher, a two-finger gripper and a kinematic hand.

Every primitive steps the world itself and ends with the tools parked behind the camera. Motions are
piecewise linear at a given speed; the mocap bodies are moved every physics step, so contacts see a
continuously moving tool.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ...errors import SimulationError
from . import _mujoco
from .mjcf import FINGER_HALF_THICKNESS_M, GRIPPER_OPEN_HALF_M, PARK_POS, quat_wxyz_from_yaw
from .world import TabletopWorld, Vec

__all__ = ["GraspTrace", "Robot", "RobotConfig"]


@dataclass(frozen=True)
class RobotConfig:
    """Speeds and clearances of the primitives (m, m/s, s)."""

    tool_speed_m_s: float = 0.25
    approach_gap_m: float = 0.025
    pusher_half_thickness_m: float = 0.012
    grasp_close_s: float = 0.5
    pregrasp_gap_m: float = 0.01  # the fingers start this far from the object's surface
    grasp_min_height_m: float = 0.013  # finger pad centre above the table at least
    record_every: int = 2  # record traces every n physics steps


@dataclass(frozen=True)
class GraspTrace:
    """Index-finger traces of one grasp: normal contact force (N) and joint closure (m), per sample."""

    time_s: np.ndarray
    force_n: np.ndarray
    joint_m: np.ndarray


class Robot:
    """Primitives on a world built with ``tools=True``."""

    def __init__(self, world: TabletopWorld, config: RobotConfig | None = None) -> None:
        if not world.tools:
            raise SimulationError("the robot needs a world built with tools=True")
        self.world = world
        self.config = config or RobotConfig()

    # ------------------------------------------------------------------------------------ mocap helpers

    def _set_mocap(self, mocap: int, pos: Sequence[float], quat_wxyz: Sequence[float] | None = None) -> None:
        d = self.world.data
        d.mocap_pos[mocap] = pos
        if quat_wxyz is not None:
            d.mocap_quat[mocap] = quat_wxyz

    def park(self) -> None:
        w = self.world
        self._set_mocap(w.pusher_mocap, PARK_POS, (1, 0, 0, 0))
        w.teleport_palm((PARK_POS[0], PARK_POS[1] + 0.5, PARK_POS[2]), (1, 0, 0, 0))
        w.data.ctrl[:] = 0.0

    def _glide(
        self,
        mocap: int,
        start: np.ndarray,
        end: np.ndarray,
        speed_m_s: float,
        each: Callable[[], None] | None = None,
    ) -> None:
        w = self.world
        dist = float(np.linalg.norm(end - start))
        n = max(1, math.ceil(dist / speed_m_s / w.model.opt.timestep))
        for k in range(1, n + 1):
            self._set_mocap(mocap, start + (end - start) * (k / n))
            w.step(1)
            if each is not None:
                each()

    # ------------------------------------------------------------------------------------ pushing

    def push(
        self, object_id: int, direction_xy: Sequence[float], distance_m: float, height_m: float, speed_m_s: float
    ) -> None:
        """Push the object along ``direction_xy`` with the pusher's face at ``height_m`` above the table."""
        w = self.world
        c = self.config
        w.sync()
        dirv = np.array([direction_xy[0], direction_xy[1], 0.0], dtype=float)
        dirv /= np.linalg.norm(dirv)
        lo, hi = w.aabb(object_id)
        centre = 0.5 * (lo + hi)
        half_along = 0.5 * float(np.abs(hi - lo)[:2] @ np.abs(dirv[:2]))
        z = w.config.table_height_m + height_m
        start = centre - dirv * (half_along + c.approach_gap_m + c.pusher_half_thickness_m)
        start[2] = z
        end = start + dirv * (c.approach_gap_m + distance_m)
        yaw = math.atan2(dirv[1], dirv[0])
        self._set_mocap(w.pusher_mocap, start, quat_wxyz_from_yaw(yaw))
        w.step(1)
        self._glide(w.pusher_mocap, start, end, speed_m_s)
        back = end - dirv * 0.03
        self._glide(w.pusher_mocap, end, back, c.tool_speed_m_s)
        self._glide(w.pusher_mocap, back, back + np.array([0.0, 0.0, 0.03]), c.tool_speed_m_s)
        self.park()  # clear of the object: the pusher can jump home

    # ------------------------------------------------------------------------------------ holding

    def carry(
        self,
        object_id: int,
        waypoints: Sequence[Vec],
        speed_m_s: float,
        each: Callable[[], None] | None = None,
    ) -> np.ndarray:
        """Hold the object kinematically along ``waypoints`` (positions of its centre frame) at ``speed_m_s``.

        The object stays held at the last waypoint; returns its last velocity (m/s).
        """
        w = self.world
        _, q = w.pose(object_id)
        pts = [np.asarray(p, dtype=float) for p in waypoints]
        vel = np.zeros(3)
        dt = w.model.opt.timestep
        for a, b in itertools.pairwise(pts):
            dist = float(np.linalg.norm(b - a))
            n = max(1, math.ceil(dist / speed_m_s / dt))
            vel = (b - a) / (n * dt)
            for k in range(1, n + 1):
                w.hold(object_id, a + (b - a) * (k / n), q, vel)
                w.step(1)
                if each is not None:
                    each()
        w.hold(object_id, pts[-1], q, (0.0, 0.0, 0.0))
        return vel

    def hold_path(
        self,
        object_id: int,
        path: Callable[[float], tuple[np.ndarray, np.ndarray]],
        duration_s: float,
        each: Callable[[], None] | None = None,
    ) -> None:
        """Hold the object on ``path(t) -> (position, velocity)`` for ``duration_s``."""
        w = self.world
        _, q = w.pose(object_id)
        n = w.steps_for(duration_s)
        dt = w.model.opt.timestep
        for k in range(1, n + 1):
            p, v = path(k * dt)
            w.hold(object_id, p, q, v)
            w.step(1)
            if each is not None:
                each()

    def release(self, object_id: int, velocity: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        w = self.world
        h = w.handles[object_id]
        w.release(object_id)
        w.data.qvel[h.qvel_adr : h.qvel_adr + 3] = velocity
        w.data.qvel[h.qvel_adr + 3 : h.qvel_adr + 6] = 0.0

    # ------------------------------------------------------------------------------------ gripper

    def grasp_height_m(self, object_id: int) -> float:
        _, hi = self.world.aabb(object_id)
        table = self.world.config.table_height_m
        return max(self.config.grasp_min_height_m, 0.5 * float(hi[2] - table))

    def grasp_yaw_rad(self, object_id: int) -> float:
        """Palm yaw so the fingers close across the object's narrower horizontal body axis."""
        w = self.world
        _, q = w.pose(object_id)
        flat = np.zeros(9)
        _mujoco.mujoco.mju_quat2Mat(flat, q)
        R = flat.reshape(3, 3)
        spec = next(p.spec for p in w.placements if p.spec.id == object_id)
        # fingers close along the palm's y axis: align it with the body axis of the smaller extent
        axis = R[:, 1] if spec.width_m <= spec.length_m else R[:, 0]
        return float(math.atan2(axis[1], axis[0]) - math.pi / 2)

    def grasp(
        self,
        object_id: int,
        offset_xy: Sequence[float] = (0.0, 0.0),
        height_offset_m: float = 0.0,
        lift_m: float = 0.0,
        hold_s: float = 0.0,
    ) -> GraspTrace:
        """Close the two fingers on the object (across y), optionally lift, hold and put it back; open.

        Returns the index finger's traces during closing (the haptic/proprioceptive trial).
        """
        w = self.world
        c = self.config
        d, m = w.data, w.model
        w.sync()
        pos, quat = w.pose(object_id)
        body = np.zeros(9)
        _mujoco.mujoco.mju_quat2Mat(body, quat)
        centre = pos + body.reshape(3, 3) @ np.array([0.0, w.spec(object_id).body_offset_y_m, 0.0])
        z = w.config.table_height_m + self.grasp_height_m(object_id) + height_offset_m
        palm = np.array([centre[0] + offset_xy[0], centre[1] + offset_xy[1], z])
        w.teleport_palm(palm, quat_wxyz_from_yaw(self.grasp_yaw_rad(object_id)))
        qadr = int(m.jnt_qposadr[w.index_joint])
        obj_geoms = w.handles[object_id].geoms
        # pre-shape: both fingers start pregrasp_gap_m from the object's surface along the closing axis
        spec = w.spec(object_id)
        half = 0.5 * min(spec.width_m, spec.length_m)  # a cup closes across its body (length_m)
        q0 = max(0.0, GRIPPER_OPEN_HALF_M - FINGER_HALF_THICKNESS_M - half - c.pregrasp_gap_m)
        thumb_adr = int(m.jnt_qposadr[w.thumb_joint])
        d.qpos[qadr] = q0
        d.qpos[thumb_adr] = q0
        d.qvel[int(m.jnt_dofadr[w.index_joint])] = 0.0
        d.qvel[int(m.jnt_dofadr[w.thumb_joint])] = 0.0
        d.ctrl[:] = 0.0
        w.sync()
        w.step(1)
        times, forces, joints = [], [], []
        n_close = w.steps_for(c.grasp_close_s)
        f = float(m.actuator_ctrlrange[0, 1])
        d.ctrl[:] = f
        for k in range(n_close):
            w.step(1)
            if k % c.record_every == 0:
                times.append(k * m.opt.timestep)
                forces.append(w.contact_normal_force([w.index_geom], obj_geoms))
                joints.append(float(d.qpos[qadr]))
        if lift_m > 0:
            top = palm + np.array([0.0, 0.0, lift_m])
            self._glide(w.palm_mocap, palm, top, 0.2)
            w.step(w.steps_for(hold_s))
            if w.contact_normal_force([w.index_geom], obj_geoms) > 0.5:  # still held: put it back
                self._glide(w.palm_mocap, top, palm + np.array([0.0, 0.0, 0.003]), 0.2)
        d.ctrl[:] = -f
        w.step(w.steps_for(0.3))
        here = np.asarray(d.mocap_pos[w.palm_mocap]).copy()
        self._glide(w.palm_mocap, here, here + np.array([0.0, 0.0, 0.03]), c.tool_speed_m_s)
        self.park()  # the open fingers have left the object: the hand can jump home
        return GraspTrace(np.asarray(times), np.asarray(forces), np.asarray(joints))

    @staticmethod
    def open_half_m() -> float:
        return GRIPPER_OPEN_HALF_M
