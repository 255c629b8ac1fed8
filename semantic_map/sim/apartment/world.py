"""The live MuJoCo apartment: the compiled model, the robot's pose, the doors, collisions and warnings.

``ApartmentWorld(apartment)`` compiles :func:`~semantic_map.sim.apartment.mjcf.apartment_xml`. Targets are
what the detector may report: the apartment's objects (index ``i`` = ``apartment.objects[i]``) followed by
its doors (index ``len(objects) + door id``); ``geom_target[g]`` maps every geom to its target or -1
(walls, floor, fixtures, the robot). The robot is placed kinematically (``set_pose``), the doors opened
and closed by moving their panels (``set_doors``); ``forward`` recomputes kinematics and contacts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import SimulationError
from ._mujoco import mujoco
from .floorplan import Apartment
from .mjcf import ROBOT_GROUP, apartment_xml
from .params import CameraParams, DriveParams

__all__ = ["DOOR_LABEL", "ApartmentWorld", "Target"]

DOOR_LABEL = "door"
_PANEL_HIDDEN_DZ_M = -50.0


@dataclass(frozen=True, slots=True)
class Target:
    """Something the detector can report: an object (``key`` = ``<room>/<id>``) or a door (``door:<id>``)."""

    index: int
    key: str
    label: str
    room: str
    is_door: bool


class ApartmentWorld:
    """The compiled apartment with the robot; see the module docstring."""

    def __init__(self, apartment: Apartment, camera: CameraParams | None = None,
                 drive: DriveParams | None = None) -> None:  # fmt: skip
        self.apartment = apartment
        self.camera_params = camera or CameraParams()
        self.drive = drive or DriveParams()
        self.xml = apartment_xml(apartment, self.camera_params, self.drive)
        try:
            self.model = mujoco.MjModel.from_xml_string(self.xml)
        except ValueError as exc:
            raise SimulationError(f"the apartment of seed {apartment.seed} does not compile: {exc}") from None
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._qadr = [int(m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)])
                      for j in ("base_x", "base_y", "base_yaw")]  # fmt: skip
        self.camera_id = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "rgbd")
        targets = [Target(i, o.key, o.label, o.room, False) for i, o in enumerate(apartment.objects)]
        n_obj = len(targets)
        targets += [Target(n_obj + d.id, f"door:{d.id}", DOOR_LABEL, d.room, True) for d in apartment.doors]
        self.targets: tuple[Target, ...] = tuple(targets)
        self.n_objects = n_obj
        body_target = np.full(m.nbody, -1, dtype=np.int64)
        for t in targets:
            name = f"door:{t.key[5:]}" if t.is_door else f"obj:{t.key}"
            bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
            if bid < 0:  # pragma: no cover - the XML names every body
                raise SimulationError(f"body {name!r} missing from the compiled apartment")
            body_target[bid] = t.index
        self.geom_target = body_target[m.geom_bodyid]
        self._panels = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"door_panel:{d.id}") for d in apartment.doors]
        self._panel_z = [float(m.geom_pos[g][2]) for g in self._panels]
        self.doors_open = [False] * len(self._panels)
        self.robot_geoms = frozenset(int(g) for g in np.flatnonzero(m.geom_group == ROBOT_GROUP))
        mujoco.mj_forward(m, self.data)

    # ------------------------------------------------------------------ state
    def set_pose(self, x: float, y: float, yaw: float) -> None:
        q = self.data.qpos
        q[self._qadr[0]], q[self._qadr[1]], q[self._qadr[2]] = x, y, yaw
        self.data.qvel[:] = 0.0

    def set_doors(self, open_mask: list[bool]) -> None:
        for k, (g, z) in enumerate(zip(self._panels, self._panel_z, strict=True)):
            if open_mask[k] != self.doors_open[k]:
                self.model.geom_pos[g][2] = z + (_PANEL_HIDDEN_DZ_M if open_mask[k] else 0.0)
                self.doors_open[k] = bool(open_mask[k])

    def open_doors_near(self, x: float, y: float, radius_m: float) -> list[bool]:
        """Open the doors within ``radius_m`` (xy) of (x, y), close the others; returns the mask."""
        mask = [math.hypot(d.position[0] - x, d.position[1] - y) < radius_m for d in self.apartment.doors]
        self.set_doors(mask)
        return mask

    def forward(self) -> None:
        mujoco.mj_forward(self.model, self.data)

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            mujoco.mj_step(self.model, self.data)

    # ------------------------------------------------------------------ queries
    def robot_contacts(self) -> int:
        """Contacts between the robot and anything (after ``forward``)."""
        d = self.data
        rg = self.robot_geoms
        return sum(1 for i in range(d.ncon) if int(d.contact[i].geom1) in rg or int(d.contact[i].geom2) in rg)

    def warnings(self) -> dict[str, int]:
        """MuJoCo's warning counters that are non-zero (name -> count)."""
        out = {}
        for name, w in mujoco.mjtWarning.__members__.items():
            if name == "mjNWARNING":
                continue
            n = int(self.data.warning[int(w)].number)
            if n:
                out[name] = n
        return out

    def T_map_from_optical(self) -> np.ndarray:
        """4x4 pose of the camera's optical frame (x right, y down, z forward) in the world, from MuJoCo."""
        d, cid = self.data, self.camera_id
        T = np.eye(4)
        T[:3, :3] = d.cam_xmat[cid].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
        T[:3, 3] = d.cam_xpos[cid]
        return T
