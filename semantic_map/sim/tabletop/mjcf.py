"""MJCF text for the tabletop world: table, invisible fence, Kinect-like camera, objects, rattles, tools.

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
RING_SEGMENTS = 24  # box segments of a round cup wall or plate rim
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


def object_body_name(object_id: int) -> str:
    return f"obj{object_id}"


def _f(*v: float) -> str:
    return " ".join(f"{x:.6g}" for x in v)


FINGER_MASS_KG = 0.05
OBJECT_PRIORITY = 1  # above the table, fence and tools (0): an object's own contact parameters win there
CONTACT_IMPEDANCE = 0.9  # flat solimp (d0 = dmax): the constraint's impedance at every depth


def solref_for(spec: ObjectSpec, timestep_s: float) -> tuple[float, float]:
    """MuJoCo (timeconst, dampratio) giving the object's contacts the stiffness ``stiffness_n_per_m``.

    MuJoCo's soft constraint is mass-normalised: in steady state a contact of effective mass m_eff holds a
    force F at penetration r = F (1 − d) / (d m_eff k), k = 1 / (d² τ² ζ²), so K = F / r gives
    τ = sqrt(m_eff / ((1 − d) d K)) / ζ, with m_eff that of a finger (FINGER_MASS_KG) on the object. τ is
    clamped to 2 timesteps (MuJoCo's stability limit).
    """
    m_obj = max(spec.mass_kg, 1e-3)
    m_eff = 1.0 / (1.0 / FINGER_MASS_KG + 1.0 / m_obj)
    d = CONTACT_IMPEDANCE
    tau = math.sqrt(m_eff / ((1 - d) * d * spec.stiffness_n_per_m)) / spec.dampratio
    return max(tau, 2 * timestep_s), spec.dampratio


def effective_stiffness_n_per_m(spec: ObjectSpec, timestep_s: float) -> float:
    """The finger-contact stiffness the MJCF actually gives (equals ``stiffness_n_per_m`` unless clamped)."""
    tau, zeta = solref_for(spec, timestep_s)
    m_obj = max(spec.mass_kg, 1e-3)
    m_eff = 1.0 / (1.0 / FINGER_MASS_KG + 1.0 / m_obj)
    d = CONTACT_IMPEDANCE
    return m_eff / ((1 - d) * d * tau * tau * zeta * zeta)


def _contact_attrs(s: ObjectSpec, timestep_s: float) -> str:
    condim = 6 if s.round_section and s.noun in ("ball", "cylinder") else 4
    tau, zeta = solref_for(s, timestep_s)
    d = CONTACT_IMPEDANCE
    return (
        f'contype="3" conaffinity="1" condim="{condim}" priority="{OBJECT_PRIORITY}" '
        f'friction="{_f(s.friction, 0.005, 0.001)}" '
        f'solref="{_f(tau, zeta)}" solimp="{_f(d, d, 0.001)}" '
        f'density="{s.density_kg_m3:.6g}"'
    )


def _ring(
    radius_m: float, thickness_m: float, z_lo: float, z_hi: float, n: int, attrs: str, name: str, oy: float = 0.0
) -> list[str]:
    """A circular wall of ``n`` box segments between heights z_lo and z_hi around (0, oy) (body frame)."""
    out = []
    r_mid = radius_m - thickness_m / 2
    half_len = math.pi * radius_m / n * 1.08
    zc, hz = (z_lo + z_hi) / 2, (z_hi - z_lo) / 2
    for k in range(n):
        a = 2 * math.pi * k / n
        q = quat_wxyz_from_yaw(a)
        out.append(
            f'<geom name="{name}{k}" type="box" size="{_f(thickness_m / 2, half_len, hz)}" '
            f'pos="{_f(r_mid * math.cos(a), oy + r_mid * math.sin(a), zc)}" quat="{_f(*q)}" {attrs}/>'
        )
    return out


def _geom(name: str, kind: str, size: Sequence[float], pos: Sequence[float], attrs: str) -> str:
    return f'<geom name="{name}" type="{kind}" size="{_f(*size)}" pos="{_f(*pos)}" {attrs}/>'


def _square_wall(
    half_x: float, half_y: float, t: float, z_lo: float, z_hi: float, attrs: str, name: str, oy: float = 0.0
) -> list[str]:
    zc, hz = (z_lo + z_hi) / 2, (z_hi - z_lo) / 2
    return [
        _geom(f"{name}0", "box", (t / 2, half_y, hz), (half_x - t / 2, oy, zc), attrs),
        _geom(f"{name}1", "box", (t / 2, half_y, hz), (-half_x + t / 2, oy, zc), attrs),
        _geom(f"{name}2", "box", (half_x - t, t / 2, hz), (0, oy + half_y - t / 2, zc), attrs),
        _geom(f"{name}3", "box", (half_x - t, t / 2, hz), (0, oy - half_y + t / 2, zc), attrs),
    ]


HANDLE_THICKNESS_M = 0.008


def _cup_handle(s: ObjectSpec, attrs: str) -> list[str]:
    """A handle on the cup's +y side: two stubs and a grip (capsules on round cups, boxes on square ones)."""
    n = object_body_name(s.id)
    r = HANDLE_THICKNESS_M / 2
    y_wall = s.body_offset_y_m + s.length_m / 2 - s.wall_m / 2
    y_out = s.width_m / 2 - r
    z_lo = -s.height_m / 2 + s.base_m + 0.25 * (s.height_m - s.base_m)
    z_hi = -s.height_m / 2 + s.base_m + 0.8 * (s.height_m - s.base_m)
    if s.round_section:
        segs = [
            ((0, y_wall, z_hi), (0, y_out, z_hi)),
            ((0, y_out, z_hi), (0, y_out, z_lo)),
            ((0, y_out, z_lo), (0, y_wall, z_lo)),
        ]
        return [
            f'<geom name="{n}_h{k}" type="capsule" size="{_f(r)}" fromto="{_f(*p0, *p1)}" {attrs}/>'
            for k, (p0, p1) in enumerate(segs)
        ]
    ym = 0.5 * (y_wall + y_out + r)
    hy = 0.5 * (y_out + r - y_wall)
    return [
        _geom(f"{n}_h0", "box", (r, hy, r), (0, ym, z_hi), attrs),
        _geom(f"{n}_h1", "box", (r, r, (z_hi - z_lo) / 2 + r), (0, y_out, (z_lo + z_hi) / 2), attrs),
        _geom(f"{n}_h2", "box", (r, hy, r), (0, ym, z_lo), attrs),
    ]


def shape_geoms(s: ObjectSpec, timestep_s: float = 0.002) -> list[str]:
    """The visible, colliding geoms of an object in its body frame (origin: bounding-box centre)."""
    a = _contact_attrs(s, timestep_s)
    n = object_body_name(s.id)
    L, W, H = s.length_m, s.width_m, s.height_m
    if s.noun == "box":
        return [f'<geom name="{n}_g0" type="box" size="{_f(L / 2, W / 2, H / 2)}" {a}/>']
    if s.noun == "ball":
        return [f'<geom name="{n}_g0" type="sphere" size="{_f(L / 2)}" {a}/>']
    if s.noun == "cylinder":
        return [f'<geom name="{n}_g0" type="cylinder" size="{_f(W / 2, H / 2)}" {a}/>']
    if s.noun in ("cup", "plate"):
        b = s.base_m
        z0 = -H / 2
        D = L  # body diameter / side (a cup's width includes its handle)
        oy = s.body_offset_y_m
        if s.round_section:
            base = _geom(f"{n}_g0", "cylinder", (D / 2 - 0.0005, b / 2), (0, oy, z0 + b / 2), a)
            walls = _ring(D / 2, s.wall_m, z0 + b, H / 2, RING_SEGMENTS, a, f"{n}_w", oy)
        else:
            base = _geom(f"{n}_g0", "box", (D / 2, D / 2, b / 2), (0, oy, z0 + b / 2), a)
            walls = _square_wall(D / 2, D / 2, s.wall_m, z0 + b, H / 2, a, f"{n}_w", oy)
        return [base, *walls, *(_cup_handle(s, a) if s.noun == "cup" else [])]
    # tool: handle along -x, head at +x
    head_len = s.head_frac * L
    handle_len = L - head_len
    hx = -L / 2 + handle_len / 2
    hz = -H / 2 + s.handle_m / 2
    if s.round_section:
        handle = (
            f'<geom name="{n}_g0" type="cylinder" size="{_f(s.handle_m / 2, handle_len / 2 + 0.002)}" '
            f'pos="{_f(hx, 0, hz)}" quat="{_f(math.sqrt(0.5), 0, math.sqrt(0.5), 0)}" {a}/>'
        )
    else:
        handle = (
            f'<geom name="{n}_g0" type="box" size="{_f(handle_len / 2 + 0.002, s.handle_m / 2, s.handle_m / 2)}" '
            f'pos="{_f(hx, 0, hz)}" {a}/>'
        )
    head = _geom(f"{n}_g1", "box", (head_len / 2, W / 2, H / 2), (L / 2 - head_len / 2, 0, 0), a)
    return [handle, head]


def cage_box(s: ObjectSpec) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """Centre and half-extents (body frame) of the invisible cavity the rattles move in."""
    L, W, H = s.length_m, s.width_m, s.height_m
    if s.noun == "box":
        return (0.0, 0.0, 0.0), (0.3 * L, 0.3 * W, 0.3 * H)
    if s.noun == "ball":
        c = 0.45 * 0.5 * L
        return (0.0, 0.0, 0.0), (c, c, c)
    if s.noun == "cylinder":
        return (0.0, 0.0, 0.0), (0.25 * W, 0.25 * W, 0.3 * H)
    if s.noun in ("cup", "plate"):
        c = 0.3 * s.base_m
        return (0.0, s.body_offset_y_m, -H / 2 + s.base_m / 2), (0.3 * L, 0.3 * L, c)
    head_len = s.head_frac * L
    return (L / 2 - head_len / 2, 0.0, 0.0), (0.3 * head_len, 0.3 * W, 0.3 * H)


def rattle_offsets(s: ObjectSpec) -> list[tuple[float, float, float]]:
    """Initial rattle centres in the body frame, spread inside the cage (rattles do not collide with each other)."""
    (cx, cy, cz), (hx, hy, hz) = cage_box(s)
    r = s.rattle_radius_m
    out = []
    for k in range(s.rattles):
        fx = -1.0 + 2.0 * (k + 0.5) / max(s.rattles, 1)
        fy = 0.3 * (-1) ** k
        out.append((cx + fx * max(hx - r, 0.0), cy + fy * max(hy - r, 0.0), cz + 0.5 * max(hz - r, 0.0)))
    return out


def _cage_geoms(s: ObjectSpec) -> list[str]:
    (cx, cy, cz), (hx, hy, hz) = cage_box(s)
    t = 0.001
    n = object_body_name(s.id)
    attrs = 'contype="4" conaffinity="0" group="3" density="0" solref="0.004 1" friction="0.3 0.005 0.001"'
    walls = [
        ((cx + hx + t, cy, cz), (t, hy + 2 * t, hz + 2 * t)),
        ((cx - hx - t, cy, cz), (t, hy + 2 * t, hz + 2 * t)),
        ((cx, cy + hy + t, cz), (hx, t, hz + 2 * t)),
        ((cx, cy - hy - t, cz), (hx, t, hz + 2 * t)),
        ((cx, cy, cz + hz + t), (hx, hy, t)),
        ((cx, cy, cz - hz - t), (hx, hy, t)),
    ]
    return [
        f'<geom name="{n}_cage{k}" type="box" size="{_f(*h)}" pos="{_f(*p)}" {attrs}/>'
        for k, (p, h) in enumerate(walls)
    ]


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
        lines += _cage_geoms(s)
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
        _geom("fence_front", "box", (ft, hy_front, fh), (x0 - ft, 0, fz), fence),
        _geom("fence_back", "box", (ft, hy_front, fh), (x1 + ft, 0, fz), fence),
        _geom("fence_left", "box", ((x1 - x0) / 2, ft, fh), ((x0 + x1) / 2, y1 + ft, fz), fence),
        _geom("fence_right", "box", ((x1 - x0) / 2, ft, fh), ((x0 + x1) / 2, y0 - ft, fz), fence),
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
