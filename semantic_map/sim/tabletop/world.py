"""A compiled tabletop world: objects on the table, stepping with warning checks, poses, contacts, AABBs.

Objects are free bodies named ``obj<id>``; their rattles ``obj<id>_rattle<k>``. A *held* object is driven
kinematically (its free joint's qpos and qvel are overwritten every step), which is how the robot's hand
moves, lifts, shakes and throws; its rattles stay dynamic and bounce in their cage.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ...errors import SimulationError
from . import _mujoco
from .mjcf import Placement, WorldConfig, object_body_name, world_xml
from .objects import ObjectSpec

mujoco = _mujoco.mujoco

__all__ = ["ObjectHandle", "TabletopWorld", "Vec"]

Vec = Sequence[float] | np.ndarray  # a 3- or 4-vector as a sequence or an array

log = logging.getLogger("semantic_map.sim.tabletop")

WARNING_CHECK_EVERY = 100


@dataclass(frozen=True)
class ObjectHandle:
    """Indices of one object inside a compiled model."""

    object_id: int
    body: int
    qpos_adr: int
    qvel_adr: int
    geoms: tuple[int, ...]  # visible, colliding geoms
    rattle_bodies: tuple[int, ...]
    rattle_geoms: tuple[int, ...]
    cage_geoms: tuple[int, ...]


class TabletopWorld:
    """Compile ``placements`` (and optionally the tools) into a MuJoCo model and data."""

    def __init__(self, placements: Sequence[Placement], config: WorldConfig | None = None, tools: bool = False) -> None:
        self.config = config or WorldConfig()
        self.placements = tuple(placements)
        self.xml = world_xml(self.placements, self.config, tools=tools)
        try:
            self.model = mujoco.MjModel.from_xml_string(self.xml)
        except ValueError as exc:
            raise SimulationError(f"the tabletop world does not compile: {exc}") from exc
        self.data = mujoco.MjData(self.model)
        self.tools = tools
        self.handles: dict[int, ObjectHandle] = {}
        m = self.model
        geom_body = np.asarray(m.geom_bodyid)
        for p in self.placements:
            oid = p.spec.id
            name = object_body_name(oid)
            body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
            jnt = int(m.body_jntadr[body])
            geoms = tuple(int(g) for g in np.flatnonzero(geom_body == body) if m.geom_contype[g] == 3)
            cage = tuple(int(g) for g in np.flatnonzero(geom_body == body) if m.geom_contype[g] == 4)
            rb = tuple(
                mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{name}_rattle{k}") for k in range(p.spec.rattles)
            )
            rg = tuple(int(np.flatnonzero(geom_body == b)[0]) for b in rb)
            self.handles[oid] = ObjectHandle(
                oid, body, int(m.jnt_qposadr[jnt]), int(m.jnt_dofadr[jnt]), geoms, rb, rg, cage
            )
        self._geom_object = np.full(m.ngeom, -1, dtype=np.int64)
        for h in self.handles.values():
            self._geom_object[list(h.geoms)] = h.object_id
        self._held: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self._since_check = 0
        self._warning_names = [(n, int(w)) for n, w in mujoco.mjtWarning.__members__.items() if n != "mjNWARNING"]
        if tools:
            self.pusher_mocap = int(m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "pusher")])
            self.palm_mocap = int(m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "palm_target")])
            palm_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "palm")
            self.palm_qpos_adr = int(m.jnt_qposadr[m.body_jntadr[palm_body]])
            self.palm_qvel_adr = int(m.jnt_dofadr[m.body_jntadr[palm_body]])
            self.index_joint = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "index_slide")
            self.thumb_joint = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "thumb_slide")
            self.index_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "index_pad")
            self.thumb_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "thumb_pad")
        mujoco.mj_forward(self.model, self.data)

    # ----------------------------------------------------------------------------------------- stepping

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    @property
    def geom_object(self) -> np.ndarray:
        """Object id per geom (-1: not an object's visible geom)."""
        return self._geom_object

    def warnings(self) -> dict[str, int]:
        """Nonzero MuJoCo warning counters by name."""
        numbers = self.data.warning.number
        if not np.any(numbers):
            return {}
        return {name: int(numbers[k]) for name, k in self._warning_names if numbers[k]}

    def check_warnings(self) -> None:
        w = self.warnings()
        if w:
            raise SimulationError(
                f"MuJoCo raised warnings {w} at t={self.time_s:.3f} s; the world is not physically sound "
                "(check object sizes, placements and solver settings)"
            )

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps; warnings are checked every ``WARNING_CHECK_EVERY`` steps and after
        every multi-step call. Kinematic quantities (xpos, contacts) lag ``qpos`` by one step until
        :meth:`sync`."""
        m, d = self.model, self.data
        for _ in range(n):
            self._drive_held()
            mujoco.mj_step(m, d)
        self._since_check += n
        if n > 1 or self._since_check >= WARNING_CHECK_EVERY:
            self._since_check = 0
            self.check_warnings()

    def sync(self) -> None:
        """Recompute positions and contacts for the current state (mj_forward) and check warnings."""
        self._drive_held()
        mujoco.mj_forward(self.model, self.data)
        self.check_warnings()

    def settle(self, seconds: float) -> None:
        self.step(max(1, round(seconds / self.model.opt.timestep)))
        self.sync()

    def steps_for(self, seconds: float) -> int:
        return max(1, round(seconds / self.model.opt.timestep))

    # ----------------------------------------------------------------------------------------- poses

    def spec(self, object_id: int) -> ObjectSpec:
        for p in self.placements:
            if p.spec.id == object_id:
                return p.spec
        raise SimulationError(f"object {object_id} is not in this world")

    def pose(self, object_id: int) -> tuple[np.ndarray, np.ndarray]:
        """Body position and quaternion (wxyz) of an object's bounding-box centre frame."""
        h = self.handles[object_id]
        q = self.data.qpos[h.qpos_adr : h.qpos_adr + 7]
        return q[:3].copy(), q[3:7].copy()

    def velocity(self, object_id: int) -> np.ndarray:
        h = self.handles[object_id]
        return self.data.qvel[h.qvel_adr : h.qvel_adr + 6].copy()

    def aabb(self, object_id: int) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned bounding box (lo, hi) of the object's visible geoms."""
        m, d = self.model, self.data
        los, his = [], []
        for g in self.handles[object_id].geoms:
            centre_local, half = m.geom_aabb[g, :3], m.geom_aabb[g, 3:]
            R = d.geom_xmat[g].reshape(3, 3)
            c = d.geom_xpos[g] + R @ centre_local
            ext = np.full(3, m.geom_size[g, 0]) if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE else np.abs(R) @ half
            los.append(c - ext)
            his.append(c + ext)
        return np.min(los, axis=0), np.max(his, axis=0)

    def centre(self, object_id: int) -> np.ndarray:
        lo, hi = self.aabb(object_id)
        return 0.5 * (lo + hi)

    def tilt_rad(self, object_id: int) -> float:
        """Angle between the object's body z axis and the world z axis."""
        _, q = self.pose(object_id)
        _w, x, y, _z = q
        zz = 1 - 2 * (x * x + y * y)
        return float(math.acos(max(-1.0, min(1.0, zz))))

    def touching(self, a: int, b: int) -> bool:
        """True when a visible geom of object ``a`` is in contact with one of object ``b``."""
        d = self.data
        go = self._geom_object
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom1[i]), int(d.contact.geom2[i])
            if {int(go[g1]), int(go[g2])} == {a, b} and d.contact.dist[i] < 0.002:
                return True
        return False

    def touches_table(self, a: int) -> bool:
        d = self.data
        table = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, "table")
        go = self._geom_object
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom1[i]), int(d.contact.geom2[i])
            if (go[g1] == a and g2 == table) or (go[g2] == a and g1 == table):
                return True
        return False

    # ----------------------------------------------------------------------------------------- holding

    def set_pose(self, object_id: int, pos: Vec, quat_wxyz: Vec, qvel: Vec | None = None) -> None:
        """Teleport an object (and its rattles with it); ``qvel`` = (linear world, angular local) velocity."""
        h = self.handles[object_id]
        d = self.data
        old_pos, old_q = self.pose(object_id)
        new_pos = np.asarray(pos, float)
        new_q = np.asarray(quat_wxyz, float)
        new_q = new_q / np.linalg.norm(new_q)
        if h.rattle_bodies:
            R_old, R_new = _rot(old_q), _rot(new_q)
            for b in h.rattle_bodies:
                jadr = int(self.model.jnt_qposadr[self.model.body_jntadr[b]])
                rel = R_old.T @ (d.qpos[jadr : jadr + 3] - old_pos)
                d.qpos[jadr : jadr + 3] = new_pos + R_new @ rel
        d.qpos[h.qpos_adr : h.qpos_adr + 3] = new_pos
        d.qpos[h.qpos_adr + 3 : h.qpos_adr + 7] = new_q
        d.qvel[h.qvel_adr : h.qvel_adr + 6] = 0.0 if qvel is None else np.asarray(qvel, float)

    def hold(self, object_id: int, pos: Vec, quat_wxyz: Vec, lin_vel: Vec = (0.0, 0.0, 0.0)) -> None:
        """Drive the object kinematically: it is at ``pos`` with ``lin_vel`` until :meth:`release`."""
        self._held[object_id] = (np.asarray(pos, float), np.asarray(quat_wxyz, float), np.asarray(lin_vel, float))

    def release(self, object_id: int) -> None:
        self._held.pop(object_id, None)

    def _drive_held(self) -> None:
        d = self.data
        for oid, (pos, q, v) in self._held.items():
            h = self.handles[oid]
            d.qpos[h.qpos_adr : h.qpos_adr + 3] = pos
            d.qpos[h.qpos_adr + 3 : h.qpos_adr + 7] = q
            d.qvel[h.qvel_adr : h.qvel_adr + 3] = v
            d.qvel[h.qvel_adr + 3 : h.qvel_adr + 6] = 0.0

    def teleport_palm(self, pos: Vec, quat_wxyz: Vec) -> None:
        """Put the gripper's palm and its mocap target at a pose at rest (fingers keep their joints)."""
        d = self.data
        d.mocap_pos[self.palm_mocap] = pos
        d.mocap_quat[self.palm_mocap] = quat_wxyz
        d.qpos[self.palm_qpos_adr : self.palm_qpos_adr + 3] = pos
        d.qpos[self.palm_qpos_adr + 3 : self.palm_qpos_adr + 7] = quat_wxyz
        d.qvel[self.palm_qvel_adr : self.palm_qvel_adr + 6] = 0.0
        mujoco.mj_forward(self.model, d)

    # ----------------------------------------------------------------------------------------- contacts

    def contact_normal_force(self, geoms_a: Sequence[int], geoms_b: Sequence[int] | None = None) -> float:
        """Sum of normal contact forces (N) between geoms in ``geoms_a`` and ``geoms_b`` (None: anything)."""
        d, m = self.data, self.model
        sa = set(geoms_a)
        sb = None if geoms_b is None else set(geoms_b)
        out = np.zeros(6)
        total = 0.0
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom1[i]), int(d.contact.geom2[i])
            if (g1 in sa and (sb is None or g2 in sb)) or (g2 in sa and (sb is None or g1 in sb)):
                mujoco.mj_contactForce(m, d, i, out)
                total += abs(float(out[0]))
        return total


def _rot(q: np.ndarray) -> np.ndarray:
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(q, float))
    return R.reshape(3, 3)
