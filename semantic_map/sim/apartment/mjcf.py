"""The apartment as MJCF (MuJoCo XML): floor, walls, fixtures, one body per object and door, the robot.

Names and tags, so the ground truth travels with the model:

- object bodies are ``obj:<room>/<id>``, door bodies ``door:<id>``; each has a custom text element
  ``tag:<body name>`` whose data is ``label=...;group=...;concept=...;room=...`` (group and concept are
  ``-`` for a free-standing object), read back by :func:`body_tags`;
- walls ``wall:<i>`` and fixtures ``fixture:<room>/<i>`` are geoms of the world body;
- the robot ``robot`` has three joints (``base_x``, ``base_y`` slides, ``base_yaw`` hinge), a base cylinder
  and a mast in geom group 3 (collides, never rendered), and a body ``camera_link`` (``CameraParams``
  mount and pitch) holding the camera ``rgbd``: MuJoCo cameras look along their -z with y up, so
  ``xyaxes="0 -1 0 0 0 1"`` makes it look along camera_link's +x (REP-103).

A door is a frame (two jambs and a head) and a panel filling the opening; the simulation opens a door by
moving its panel out of the scene. Objects and doors are static bodies: MuJoCo never collides two static
bodies, so nested shelf items cost nothing; only the robot collides.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

from ...rotations import pitch_quat_xyzw, wxyz_from_xyzw, yaw_quat_wxyz
from .floorplan import Apartment, SimObject
from .params import CameraParams, DriveParams
from .shapes import OPEN_UNITS, Primitive, colour_of, primitives

__all__ = ["DOOR_FRAME_M", "ROBOT_GROUP", "apartment_xml", "body_tags", "shelf_boards"]

ROBOT_GROUP = 3
DOOR_FRAME_M = 0.05  # jamb width and head height of a door frame
DOOR_PANEL_M = 0.04
_VISUAL_EXTENT_M = 10.0
_NEAR_M, _FAR_M = 0.05, 40.0


def _f(v: float) -> str:
    return f"{v:.10g}"


def _vec(values: tuple[float, ...] | list[float]) -> str:
    return " ".join(_f(float(v)) for v in values)


def _geom(p: Primitive, rgba: tuple[float, ...], name: str | None = None) -> str:
    size = p.size[:2] if p.kind == "cylinder" else p.size
    attr = f' name={quoteattr(name)}' if name else ""
    return f'<geom{attr} type="{p.kind}" pos="{_vec(p.pos)}" size="{_vec(size)}" rgba="{_vec(rgba)}"/>'


def shelf_boards(unit: SimObject, others: list[SimObject]) -> list[float]:
    """Board heights (above the unit's bottom) of an open shelf unit: one under each object standing in it,
    else boards at thirds of its height."""
    w, d, h = unit.size_m
    c, s = math.cos(unit.yaw_rad), math.sin(unit.yaw_rad)
    z0 = unit.bottom_z
    heights: list[float] = []
    for o in others:
        if o.room != unit.room or o.key == unit.key:
            continue
        dx, dy = o.position[0] - unit.position[0], o.position[1] - unit.position[1]
        u, v = c * dx + s * dy, -s * dx + c * dy
        zb = o.bottom_z - z0
        if abs(u) <= w / 2 and abs(v) <= d / 2 and 0.1 < zb < h - 0.05:
            heights.append(round(zb, 3))
    boards: list[float] = []
    for zb in sorted(heights):
        if not boards or zb - boards[-1] > 0.02:
            boards.append(zb)
    if not boards:
        boards = [h / 3, 2 * h / 3]
    return boards


def _tag(label: str, group: int | None, concept: str | None, room: str) -> str:
    g = "-" if group is None else str(group)
    return f"label={label};group={g};concept={concept or '-'};room={room}"


def apartment_xml(apartment: Apartment, camera: CameraParams | None = None, drive: DriveParams | None = None) -> str:
    """The MJCF text of ``apartment`` with the robot at the origin."""
    cam = camera or CameraParams()
    drv = drive or DriveParams()
    P = apartment.params
    x0, y0, x1, y1 = apartment.bounds_xy
    out: list[str] = [
        f'<mujoco model="apartment_{apartment.seed}">',
        '<compiler angle="radian" autolimits="true"/>',
        '<option timestep="0.01"/>',
        f'<statistic extent="{_VISUAL_EXTENT_M}" center="{_vec(((x0 + x1) / 2, (y0 + y1) / 2, 1.0))}"/>',
        f'<visual><global offwidth="{cam.width}" offheight="{cam.height}"/>'
        f'<map znear="{_NEAR_M / _VISUAL_EXTENT_M}" zfar="{_FAR_M / _VISUAL_EXTENT_M}"/>'
        '<quality shadowsize="0"/><headlight ambient="0.5 0.5 0.5" diffuse="0.4 0.4 0.4"/></visual>',
        "<worldbody>",
        f'<geom name="floor" type="plane" pos="{_vec(((x0 + x1) / 2, (y0 + y1) / 2, 0))}" '
        f'size="{_vec(((x1 - x0) / 2 + 1, (y1 - y0) / 2 + 1, 0.1))}" rgba="0.55 0.52 0.48 1"/>',
    ]
    tags: list[tuple[str, str]] = []
    for i, (bx0, by0, bz0, bx1, by1, bz1) in enumerate(apartment.walls):
        centre = ((bx0 + bx1) / 2, (by0 + by1) / 2, (bz0 + bz1) / 2)
        half = ((bx1 - bx0) / 2, (by1 - by0) / 2, (bz1 - bz0) / 2)
        out.append(f'<geom name="wall:{i}" type="box" pos="{_vec(centre)}" size="{_vec(half)}" '
                   'rgba="0.9 0.88 0.82 1"/>')  # fmt: skip
    counts: dict[str, int] = {}
    for f in apartment.fixtures:
        k = counts[f.room] = counts.get(f.room, -1) + 1
        fhalf = tuple(v / 2 for v in f.size_m)
        out.append(f'<geom name="fixture:{f.room}/{k}" type="box" pos="{_vec(f.position)}" size="{_vec(fhalf)}" '
                   f'quat="{_vec(yaw_quat_wxyz(f.yaw_rad))}" rgba="0.7 0.66 0.6 1"/>')  # fmt: skip
    by_room: dict[str, list[SimObject]] = {}
    for o in apartment.objects:
        by_room.setdefault(o.room, []).append(o)
    for o in apartment.objects:
        boards = shelf_boards(o, by_room[o.room]) if o.label in OPEN_UNITS else []
        rgba = (*colour_of(o.label), 1.0)
        name = f"obj:{o.key}"
        out.append(f'<body name={quoteattr(name)} pos="{_vec(o.position)}" quat="{_vec(yaw_quat_wxyz(o.yaw_rad))}">')
        out.extend(_geom(p, rgba) for p in primitives(o.label, o.size_m, boards))
        out.append("</body>")
        tags.append((name, _tag(o.label, o.group, o.concept, o.room)))
    t = P.wall_thickness_m
    fm = DOOR_FRAME_M
    for d in apartment.doors:
        name = f"door:{d.id}"
        w, h = d.width_m, d.height_m
        out.append(f'<body name="{name}" pos="{_vec(d.position)}">')
        frame_rgba = (0.45, 0.3, 0.18, 1.0)
        for sx in (-1, 1):
            out.append(_geom(Primitive("box", (sx * (w / 2 - fm / 2), 0.0, 0.0), (fm / 2, t / 2 + 0.01, h / 2)),
                             frame_rgba))  # fmt: skip
        out.append(_geom(Primitive("box", (0.0, 0.0, h / 2 - fm / 2), (w / 2, t / 2 + 0.01, fm / 2)), frame_rgba))
        out.append(_geom(Primitive("box", (0.0, 0.0, -fm / 2), (w / 2 - fm, DOOR_PANEL_M / 2, h / 2 - fm / 2)),
                         (0.6, 0.42, 0.25, 1.0), name=f"door_panel:{d.id}"))  # fmt: skip
        out.append("</body>")
        tags.append((name, _tag("door", None, None, d.room)))
    r = drv.robot_radius_m
    mx, my, mz = cam.mount_xyz_m
    p = cam.pitch_rad
    g = ROBOT_GROUP
    out += [
        '<body name="robot" pos="0 0 0">',
        '<joint name="base_x" type="slide" axis="1 0 0"/>',
        '<joint name="base_y" type="slide" axis="0 1 0"/>',
        '<joint name="base_yaw" type="hinge" axis="0 0 1"/>',
        f'<geom name="robot_base" type="cylinder" size="{_f(r)} 0.15" pos="0 0 0.17" group="{g}" mass="25" '
        'rgba="0.2 0.2 0.25 1"/>',
        f'<geom name="robot_mast" type="box" size="0.03 0.03 {_f(mz / 2 - 0.1)}" pos="0 0 {_f(mz / 2 + 0.1)}" '
        f'group="{g}" mass="2" rgba="0.3 0.3 0.3 1"/>',
        f'<body name="camera_link" pos="{_vec((mx, my, mz))}" quat="{_vec(wxyz_from_xyzw(pitch_quat_xyzw(p)))}">',
        f'<geom name="camera_head" type="box" size="0.025 0.08 0.02" pos="-0.04 0 0" group="{g}" mass="0.3"/>',
        f'<camera name="rgbd" xyaxes="0 -1 0 0 0 1" fovy="{_f(cam.vfov_deg)}"/>',
        "</body>",
        "</body>",
        "</worldbody>",
        "<custom>",
    ]
    out.extend(f"<text name={quoteattr('tag:' + n)} data={quoteattr(data)}/>" for n, data in tags)
    out += ["</custom>", "</mujoco>"]
    return "\n".join(out)


def body_tags(model: object) -> dict[str, dict[str, str]]:
    """Body name -> its tag fields (label, group, concept, room) from a compiled model's custom texts."""
    from ._mujoco import mujoco

    m = model
    out: dict[str, dict[str, str]] = {}
    for i in range(m.ntext):  # type: ignore[attr-defined]
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_TEXT, i)
        if not name or not name.startswith("tag:"):
            continue
        adr, size = int(m.text_adr[i]), int(m.text_size[i])  # type: ignore[attr-defined]
        data = bytes(m.text_data[adr:adr + size]).split(b"\0", 1)[0].decode()  # type: ignore[attr-defined]
        out[name[4:]] = dict(kv.split("=", 1) for kv in data.split(";"))
    return out
