"""MJCF text for the tabletop world: table, invisible fence, Kinect-like camera, objects, rattles, tools
(the objects' own geoms, contact parameters and rattle cages: :mod:`semantic_map.sim.tabletop.mjcf_objects`).

Pure string building (no mujoco import). Frame: REP-103 robot frame = MuJoCo world frame, the robot at the
origin, x forward, y left, z up. Quaternions here are MuJoCo's wxyz.

Collision bits (contype/conaffinity) keep the parts apart:

========== ======= =========== =====================================================
part       contype conaffinity collides with
========== ======= =========== =====================================================
object     3       1           objects, table, fence, fingers, pusher
table      1       1           objects
fence      8       1           objects (keeps them inside the camera's view)
finger     0       2           objects
cage       4       0           rattles only (walls of the cavity inside an object)
rattle     0       4           cages only
========== ======= =========== =====================================================

Contact parameters: an object's geoms have ``priority`` OBJECT_PRIORITY, above the table, fence and tools
(0), so in those contacts the object's solref, solimp, friction and condim hold outright (MuJoCo's rule for
unequal priorities, the same in mujoco 4.0 and 4.1): the contact has the stiffness and friction the object's
adjectives ask for (``solref_for``). The table, fence and tools touch objects only, so they carry no contact
parameters of their own. Two objects (equal priorities) mix as MuJoCo's defaults do: solref and solimp
averaged, the larger friction and condim.

Geom group 3 (fence, cage, rattles, tools) is not rendered, so the depth camera sees the table and the
objects only. The tools (pusher, two-finger gripper) are mocap-driven and parked behind the camera.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ...rotations import yaw_quat_wxyz
from .mjcf_objects import (
    FINGER_MASS_KG,
    cage_box,
    cage_geoms,
    effective_stiffness_n_per_m,
    geom_xml,
    object_body_name,
    rattle_offsets,
    shape_geoms,
)
from .mjcf_objects import mjcf_floats as _f
from .objects import ObjectSpec

__all__ = [
    "GRIPPER_OPEN_HALF_M",
    "PARK_POS",
    "Placement",
    "WorldConfig",
    "cage_box",
    "effective_stiffness_n_per_m",
    "object_body_name",
    "quat_wxyz_from_yaw",
    "rattle_offsets",
    "world_xml",
]

GRIPPER_OPEN_HALF_M = 0.13  # finger y offset from the palm when open
GRIPPER_MIN_GAP_M = 0.012  # the fingers' joint limit keeps their pads this far apart
FINGER_HALF_THICKNESS_M = 0.006
PARK_POS = (-0.6, 0.0, 1.6)  # tools wait behind the camera


@dataclass(frozen=True)
class WorldConfig:
    """Table, camera and simulation parameters (robot frame, metres, seconds)."""

    timestep_s: float = 0.002
    table_height_m: float = 0.75
    table_centre_x_m: float = 0.68
    table_half_x_m: float = 0.42
    table_half_y_m: float = 0.55
    workspace_x_m: tuple[float, float] = (0.36, 1.02)  # fence: objects stay in view
    workspace_y_m: tuple[float, float] = (-0.38, 0.38)
    camera_pos: tuple[float, float, float] = (0.0, 0.0, 1.60)  # a head looking down ~52 degrees
    camera_target: tuple[float, float, float] = (0.68, 0.0, 0.75)
    image_width: int = 640
    image_height: int = 480
    horizontal_fov_deg: float = 57.0  # Kinect v1
    gripper_force_n: float = 8.0
    gripper_damping_ns_m: float = 25.0
    solver_iterations: int = 50

    @property
    def vertical_fov_deg(self) -> float:
        half = math.radians(self.horizontal_fov_deg) / 2
        return math.degrees(2 * math.atan(math.tan(half) * self.image_height / self.image_width))

    @property
    def workspace_centre(self) -> tuple[float, float]:
        return (0.5 * sum(self.workspace_x_m), 0.5 * sum(self.workspace_y_m))


@dataclass(frozen=True)
class Placement:
    """An object's initial pose: position of its bounding-box centre and orientation (quat wxyz)."""

    spec: ObjectSpec
    pos: tuple[float, float, float]
    quat_wxyz: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    extra: dict[str, float] = field(default_factory=dict)


quat_wxyz_from_yaw = yaw_quat_wxyz  # the one yaw conversion, under the name the tabletop modules use


def _rotate(q_wxyz: Sequence[float], v: Sequence[float]) -> np.ndarray:
    w, x, y, z = q_wxyz
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    return R @ np.asarray(v, dtype=float)


def _object_xml(p: Placement, timestep_s: float) -> list[str]:
    s = p.spec
    n = object_body_name(s.id)
    lines = [f'<body name="{n}" pos="{_f(*p.pos)}" quat="{_f(*p.quat_wxyz)}">', f'<freejoint name="{n}_free"/>']
    lines += shape_geoms(s, timestep_s)
    if s.rattles:
        lines += cage_geoms(s)
    lines.append("</body>")
    for k, off in enumerate(rattle_offsets(s)):
        w = np.asarray(p.pos) + _rotate(p.quat_wxyz, off)
        lines += [
            f'<body name="{n}_rattle{k}" pos="{_f(*w)}">',
            f'<freejoint name="{n}_rattle{k}_free"/>',
            f'<geom name="{n}_rattle{k}_g" type="sphere" size="{_f(s.rattle_radius_m)}" mass="{s.rattle_mass_kg:.6g}" '
            'contype="0" conaffinity="4" group="3" condim="3" friction="0.3 0.005 0.001" solref="0.004 0.5"/>',
            "</body>",
        ]
    return lines


def _camera_xyaxes(pos: Sequence[float], target: Sequence[float]) -> tuple[float, ...]:
    f = np.asarray(target, float) - np.asarray(pos, float)
    f /= np.linalg.norm(f)
    x = np.cross(f, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(x, f)
    return (*x.tolist(), *y.tolist())


def _tools_xml(c: WorldConfig) -> list[str]:
    """The pusher (a mocap plate) and the gripper: a dynamic palm welded to a mocap target, so the palm
    moves with a real velocity (MuJoCo's friction acts on relative velocity; a teleported mocap body drags
    nothing) and carries two fingers on force-driven slide joints."""
    tool = 'contype="0" conaffinity="2" group="3"'
    o = GRIPPER_OPEN_HALF_M
    stroke = o - GRIPPER_MIN_GAP_M / 2 - FINGER_HALF_THICKNESS_M
    palm = (PARK_POS[0], PARK_POS[1] + 0.5, PARK_POS[2])
    t = FINGER_HALF_THICKNESS_M
    damping = f'damping="{c.gripper_damping_ns_m:.6g}"'
    return [
        f'<body name="pusher" mocap="true" pos="{_f(*PARK_POS)}">',
        f'<geom name="pusher_g" type="box" size="0.012 0.035 0.015" {tool}/>',
        "</body>",
        f'<body name="palm_target" mocap="true" pos="{_f(*palm)}"/>',
        f'<body name="palm" pos="{_f(*palm)}" gravcomp="1">',
        '<freejoint name="palm_free"/>',
        '<geom name="palm_g" type="box" size="0.02 0.02 0.01" mass="0.3" contype="0" conaffinity="0" group="3"/>',
        f'<body name="finger_index" pos="0 {o:.6g} 0" gravcomp="1">',
        f'<joint name="index_slide" type="slide" axis="0 -1 0" range="0 {stroke:.6g}" {damping}/>',
        f'<geom name="index_pad" type="box" size="0.012 {t:.6g} 0.012" mass="{FINGER_MASS_KG}" {tool}/>',
        "</body>",
        f'<body name="finger_thumb" pos="0 {-o:.6g} 0" gravcomp="1">',
        f'<joint name="thumb_slide" type="slide" axis="0 1 0" range="0 {stroke:.6g}" {damping}/>',
        f'<geom name="thumb_pad" type="box" size="0.012 {t:.6g} 0.012" mass="{FINGER_MASS_KG}" {tool}/>',
        "</body>",
        "</body>",
    ]


def world_xml(placements: Sequence[Placement], config: WorldConfig | None = None, tools: bool = False) -> str:
    """The MJCF document of a table with the given objects (and optionally the pusher and the gripper)."""
    c = config or WorldConfig()
    th = c.table_height_m
    (x0, x1), (y0, y1) = c.workspace_x_m, c.workspace_y_m
    fence = 'contype="8" conaffinity="1" group="3"'
    table = (
        f'<geom name="table" type="box" size="{_f(c.table_half_x_m, c.table_half_y_m, 0.02)}" '
        f'pos="{_f(c.table_centre_x_m, 0, th - 0.02)}" contype="1" conaffinity="1" '
        'rgba="0.6 0.5 0.4 1"/>'
    )
    fz, fh, ft = th + 0.4, 0.4, 0.05  # centre height, half height, half thickness
    hy_front = (y1 - y0) / 2 + 2 * ft
    fences = [
        geom_xml("fence_front", "box", (ft, hy_front, fh), (x0 - ft, 0, fz), fence),
        geom_xml("fence_back", "box", (ft, hy_front, fh), (x1 + ft, 0, fz), fence),
        geom_xml("fence_left", "box", ((x1 - x0) / 2, ft, fh), ((x0 + x1) / 2, y1 + ft, fz), fence),
        geom_xml("fence_right", "box", ((x1 - x0) / 2, ft, fh), ((x0 + x1) / 2, y0 - ft, fz), fence),
    ]
    xy = _camera_xyaxes(c.camera_pos, c.camera_target)
    lines = [
        '<mujoco model="tabletop">',
        '<compiler angle="radian" inertiafromgeom="true"/>',
        f'<option timestep="{c.timestep_s:.6g}" integrator="implicitfast" cone="elliptic" impratio="10" '
        f'iterations="{c.solver_iterations}"/>',
        '<size memory="8M"/>',
        "<visual>",
        f'<global offwidth="{c.image_width}" offheight="{c.image_height}"/>',
        '<map znear="0.05" zfar="20"/>',
        "</visual>",
        '<statistic extent="2" center="0.6 0 0.8"/>',
        "<worldbody>",
        '<light pos="0.3 0 2.5" dir="0 0 -1" directional="true"/>',
        f'<camera name="kinect" pos="{_f(*c.camera_pos)}" xyaxes="{_f(*xy)}" fovy="{c.vertical_fov_deg:.6g}"/>',
        table,
        *fences,
    ]
    for p in placements:
        lines += _object_xml(p, c.timestep_s)
    if tools:
        lines += _tools_xml(c)
    lines.append("</worldbody>")
    if tools:
        f = c.gripper_force_n
        lines += [
            "<equality>",
            '<weld name="palm_weld" body1="palm_target" body2="palm" solref="0.01 1"/>',
            "</equality>",
            "<actuator>",
            f'<motor name="index_motor" joint="index_slide" ctrlrange="{-f:.6g} {f:.6g}" ctrllimited="true"/>',
            f'<motor name="thumb_motor" joint="thumb_slide" ctrlrange="{-f:.6g} {f:.6g}" ctrllimited="true"/>',
            "</actuator>",
        ]
    lines.append("</mujoco>")
    return "\n".join(lines)
