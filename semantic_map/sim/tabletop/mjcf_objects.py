"""MJCF geoms of one tabletop object: its shape (box, ball, cylinder, cup with handle, plate, tool), its
contact parameters (the stiffness and friction its adjectives ask for) and the cage and rattles of a noisy one.

Pure string building (no mujoco import); quaternions are MuJoCo's wxyz, lengths metres, in the object's body
frame. :mod:`semantic_map.sim.tabletop.mjcf` places the objects in the world (collision bits and contact
priorities are described there).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ...rotations import yaw_quat_wxyz
from .objects import ObjectSpec

__all__ = [
    "CONTACT_IMPEDANCE",
    "FINGER_MASS_KG",
    "OBJECT_PRIORITY",
    "RING_SEGMENTS",
    "cage_box",
    "cage_geoms",
    "effective_stiffness_n_per_m",
    "geom_xml",
    "mjcf_floats",
    "object_body_name",
    "rattle_offsets",
    "shape_geoms",
    "solref_for",
]

RING_SEGMENTS = 24  # box segments of a round cup wall or plate rim
FINGER_MASS_KG = 0.05  # a gripper finger: the other body of a grasp contact


def object_body_name(object_id: int) -> str:
    return f"obj{object_id}"


def mjcf_floats(*v: float) -> str:
    """Numbers as MJCF attribute text (6 significant digits, space-separated)."""
    return " ".join(f"{x:.6g}" for x in v)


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
        f'friction="{mjcf_floats(s.friction, 0.005, 0.001)}" '
        f'solref="{mjcf_floats(tau, zeta)}" solimp="{mjcf_floats(d, d, 0.001)}" '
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
        q = yaw_quat_wxyz(a)
        out.append(
            f'<geom name="{name}{k}" type="box" size="{mjcf_floats(thickness_m / 2, half_len, hz)}" '
            f'pos="{mjcf_floats(r_mid * math.cos(a), oy + r_mid * math.sin(a), zc)}" quat="{mjcf_floats(*q)}" {attrs}/>'
        )
    return out


def geom_xml(name: str, kind: str, size: Sequence[float], pos: Sequence[float], attrs: str) -> str:
    """One ``<geom>`` element."""
    return f'<geom name="{name}" type="{kind}" size="{mjcf_floats(*size)}" pos="{mjcf_floats(*pos)}" {attrs}/>'


def _square_wall(
    half_x: float, half_y: float, t: float, z_lo: float, z_hi: float, attrs: str, name: str, oy: float = 0.0
) -> list[str]:
    zc, hz = (z_lo + z_hi) / 2, (z_hi - z_lo) / 2
    return [
        geom_xml(f"{name}0", "box", (t / 2, half_y, hz), (half_x - t / 2, oy, zc), attrs),
        geom_xml(f"{name}1", "box", (t / 2, half_y, hz), (-half_x + t / 2, oy, zc), attrs),
        geom_xml(f"{name}2", "box", (half_x - t, t / 2, hz), (0, oy + half_y - t / 2, zc), attrs),
        geom_xml(f"{name}3", "box", (half_x - t, t / 2, hz), (0, oy - half_y + t / 2, zc), attrs),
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
            f'<geom name="{n}_h{k}" type="capsule" size="{mjcf_floats(r)}" fromto="{mjcf_floats(*p0, *p1)}" {attrs}/>'
            for k, (p0, p1) in enumerate(segs)
        ]
    ym = 0.5 * (y_wall + y_out + r)
    hy = 0.5 * (y_out + r - y_wall)
    return [
        geom_xml(f"{n}_h0", "box", (r, hy, r), (0, ym, z_hi), attrs),
        geom_xml(f"{n}_h1", "box", (r, r, (z_hi - z_lo) / 2 + r), (0, y_out, (z_lo + z_hi) / 2), attrs),
        geom_xml(f"{n}_h2", "box", (r, hy, r), (0, ym, z_lo), attrs),
    ]


def shape_geoms(s: ObjectSpec, timestep_s: float = 0.002) -> list[str]:
    """The visible, colliding geoms of an object in its body frame (origin: bounding-box centre)."""
    a = _contact_attrs(s, timestep_s)
    n = object_body_name(s.id)
    L, W, H = s.length_m, s.width_m, s.height_m
    if s.noun == "box":
        return [f'<geom name="{n}_g0" type="box" size="{mjcf_floats(L / 2, W / 2, H / 2)}" {a}/>']
    if s.noun == "ball":
        return [f'<geom name="{n}_g0" type="sphere" size="{mjcf_floats(L / 2)}" {a}/>']
    if s.noun == "cylinder":
        return [f'<geom name="{n}_g0" type="cylinder" size="{mjcf_floats(W / 2, H / 2)}" {a}/>']
    if s.noun in ("cup", "plate"):
        b = s.base_m
        z0 = -H / 2
        D = L  # body diameter / side (a cup's width includes its handle)
        oy = s.body_offset_y_m
        if s.round_section:
            base = geom_xml(f"{n}_g0", "cylinder", (D / 2 - 0.0005, b / 2), (0, oy, z0 + b / 2), a)
            walls = _ring(D / 2, s.wall_m, z0 + b, H / 2, RING_SEGMENTS, a, f"{n}_w", oy)
        else:
            base = geom_xml(f"{n}_g0", "box", (D / 2, D / 2, b / 2), (0, oy, z0 + b / 2), a)
            walls = _square_wall(D / 2, D / 2, s.wall_m, z0 + b, H / 2, a, f"{n}_w", oy)
        return [base, *walls, *(_cup_handle(s, a) if s.noun == "cup" else [])]
    # tool: handle along -x, head at +x
    head_len = s.head_frac * L
    handle_len = L - head_len
    hx = -L / 2 + handle_len / 2
    hz = -H / 2 + s.handle_m / 2
    if s.round_section:
        handle = (
            f'<geom name="{n}_g0" type="cylinder" size="{mjcf_floats(s.handle_m / 2, handle_len / 2 + 0.002)}" '
            f'pos="{mjcf_floats(hx, 0, hz)}" quat="{mjcf_floats(math.sqrt(0.5), 0, math.sqrt(0.5), 0)}" {a}/>'
        )
    else:
        handle = (
            f'<geom name="{n}_g0" type="box" '
            f'size="{mjcf_floats(handle_len / 2 + 0.002, s.handle_m / 2, s.handle_m / 2)}" '
            f'pos="{mjcf_floats(hx, 0, hz)}" {a}/>'
        )
    head = geom_xml(f"{n}_g1", "box", (head_len / 2, W / 2, H / 2), (L / 2 - head_len / 2, 0, 0), a)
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


def cage_geoms(s: ObjectSpec) -> list[str]:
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
        f'<geom name="{n}_cage{k}" type="box" size="{mjcf_floats(*h)}" pos="{mjcf_floats(*p)}" {attrs}/>'
        for k, (p, h) in enumerate(walls)
    ]
