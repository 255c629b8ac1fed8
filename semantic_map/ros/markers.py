"""The map as a ``visualization_msgs/MarkerArray`` bag for Foxglove and RViz.

One MarkerArray on ``/semantic_map/markers`` (stamped at the end of the replay), in the map frame:

| namespace     | marker              | what                                                          |
| ------------- | ------------------- | ------------------------------------------------------------- |
| (all)         | DELETEALL           | first, so a viewer drops markers of an earlier replay         |
| objects       | CUBE                | each object, in its group's concept colour (grey: none), at   |
|               |                     | its fused box's size and orientation (``cube_m`` if boxless)  |
| object_labels | TEXT_VIEW_FACING    | the object's label above it                                   |
| groups        | TRIANGLE_LIST       | each group's region (padded convex hull), translucent         |
| group_labels  | TEXT_VIEW_FACING    | "<id>: <concept>"                                             |
| places        | LINE_STRIP          | the outline around each place's objects                       |
| place_labels  | TEXT_VIEW_FACING    | "place <id>: <type>"                                          |
| doors         | CYLINDER            | each door                                                     |
| path          | LINE_STRIP          | the robot's path                                              |
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..viz.topdown import concept_colour, place_centre, region_polygon
from .msgdefs import MARKER_ARRAY
from .writer import BagWriter, make_header, make_message

__all__ = ["MARKER_TOPIC", "MarkerStyle", "build_marker_array", "write_marker_bag"]

MARKER_TOPIC = "/semantic_map/markers"

_CUBE, _CYLINDER, _LINE_STRIP, _TEXT, _TRIANGLE_LIST = 1, 3, 4, 9, 11
_ADD, _DELETEALL = 0, 3


@dataclass(frozen=True)
class MarkerStyle:
    """Sizes (m) and opacity of the markers."""

    cube_m: float = 0.2  # object cube edge
    text_m: float = 0.15  # object label height
    group_text_m: float = 0.25
    place_text_m: float = 0.45
    line_m: float = 0.03  # path and outline width
    group_margin_m: float = 0.3  # group region: hull of its objects grown by this
    place_margin_m: float = 0.6
    region_alpha: float = 0.35


def _rgba(store: Any, rgb: tuple[float, float, float], a: float = 1.0) -> Any:
    return make_message(store, "std_msgs/msg/ColorRGBA", r=float(rgb[0]), g=float(rgb[1]), b=float(rgb[2]), a=float(a))


def _point(store: Any, x: float, y: float, z: float) -> Any:
    return make_message(store, "geometry_msgs/msg/Point", x=float(x), y=float(y), z=float(z))


def _pose(store: Any, x: float = 0.0, y: float = 0.0, z: float = 0.0,
          quat_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)) -> Any:  # fmt: skip
    qx, qy, qz, qw = (float(v) for v in quat_xyzw)
    return make_message(
        store,
        "geometry_msgs/msg/Pose",
        position=_point(store, x, y, z),
        orientation=make_message(store, "geometry_msgs/msg/Quaternion", x=qx, y=qy, z=qz, w=qw),
    )


def _scale(store: Any, x: float, y: float, z: float) -> Any:
    return make_message(store, "geometry_msgs/msg/Vector3", x=float(x), y=float(y), z=float(z))


def build_marker_array(
    store: Any, doc: Mapping[str, Any], stamp_ns: int, style: MarkerStyle | None = None
) -> Any:
    """A MarkerArray of ``store``'s layout for the map document ``doc``."""
    style = style or MarkerStyle()
    frame = str(doc.get("frame", "map"))
    markers: list[Any] = []

    def marker(ns: str, mid: int, mtype: int, **kw: Any) -> None:
        markers.append(make_message(
            store, "visualization_msgs/msg/Marker", header=make_header(store, stamp_ns, frame), ns=ns, id=int(mid),
            type=mtype, action=_ADD, frame_locked=False, **kw,
        ))  # fmt: skip

    markers.append(make_message(store, "visualization_msgs/msg/Marker", header=make_header(store, stamp_ns, frame),
                                action=_DELETEALL))  # fmt: skip
    objects = doc.get("objects", [])
    groups = {g["id"]: g for g in doc.get("groups", [])}
    by_obj = {o["id"]: o for o in objects}
    white = (1.0, 1.0, 1.0)
    for o in objects:
        x, y, z = o["position"]
        g = groups.get(o.get("group"))
        rgb = concept_colour(g.get("concept") if g else None)
        box = o.get("box")
        if box:
            size, quat, top = box["size_m"], box["quat_xyzw"], 0.5 * max(box["size_m"]) + 0.5 * style.cube_m
        else:
            size, quat, top = (style.cube_m,) * 3, (0.0, 0.0, 0.0, 1.0), style.cube_m
        marker("objects", o["id"], _CUBE, pose=_pose(store, x, y, z, quat),
               scale=_scale(store, *size), color=_rgba(store, rgb, 0.9))  # fmt: skip
        marker("object_labels", o["id"], _TEXT, pose=_pose(store, x, y, z + top),
               scale=_scale(store, 0, 0, style.text_m), color=_rgba(store, white), text=str(o["label"]))  # fmt: skip
    for gid, g in groups.items():
        members = [by_obj[i]["position"] for i in g.get("objects", []) if i in by_obj]
        if not members:
            continue
        rgb = concept_colour(g.get("concept"))
        poly = region_polygon([p[:2] for p in members], style.group_margin_m)
        cx = sum(p[0] for p in members) / len(members)
        cy = sum(p[1] for p in members) / len(members)
        tri = []
        for k in range(len(poly)):
            a, b = poly[k], poly[(k + 1) % len(poly)]
            tri += [_point(store, cx, cy, 0.01), _point(store, a[0], a[1], 0.01), _point(store, b[0], b[1], 0.01)]
        marker("groups", gid, _TRIANGLE_LIST, pose=_pose(store), scale=_scale(store, 1, 1, 1),
               color=_rgba(store, rgb, style.region_alpha), points=tri)  # fmt: skip
        top = max(p[2] for p in members)
        concept = g.get("concept") or ("multiple" if g.get("outcome") == "multiple" else "none")
        marker("group_labels", gid, _TEXT, pose=_pose(store, cx, cy, top + 0.5),
               scale=_scale(store, 0, 0, style.group_text_m), color=_rgba(store, rgb),
               text=f"{gid}: {concept}")  # fmt: skip
    for place in doc.get("places", []):
        pts = [by_obj[i]["position"][:2] for gid in place.get("groups", [])
               for i in groups.get(gid, {}).get("objects", []) if i in by_obj]  # fmt: skip
        if not pts:
            continue
        poly = region_polygon(pts, style.place_margin_m)
        outline = [_point(store, p[0], p[1], 0.02) for p in [*poly, poly[0]]]
        marker("places", place["id"], _LINE_STRIP, pose=_pose(store), scale=_scale(store, style.line_m, 0, 0),
               color=_rgba(store, (0.9, 0.9, 0.9), 0.8), points=outline)  # fmt: skip
        cx, cy = place_centre(doc, place) or pts[0]
        marker("place_labels", place["id"], _TEXT, pose=_pose(store, cx, cy, 2.6),
               scale=_scale(store, 0, 0, style.place_text_m), color=_rgba(store, white),
               text=f"place {place['id']}: {place.get('type') or 'unknown'}")  # fmt: skip
    for d in doc.get("doors", []):
        x, y, z = d["position"]
        marker("doors", d["id"], _CYLINDER, pose=_pose(store, x, y, z), scale=_scale(store, 0.3, 0.3, 0.05),
               color=_rgba(store, (0.55, 0.27, 0.07), 0.9))  # fmt: skip
    traj = doc.get("trajectory", [])
    if len(traj) >= 2:
        marker("path", 0, _LINE_STRIP, pose=_pose(store), scale=_scale(store, style.line_m, 0, 0),
               color=_rgba(store, (1.0, 0.85, 0.1), 0.9),
               points=[_point(store, p[1], p[2], p[3]) for p in traj])  # fmt: skip
    return make_message(store, MARKER_ARRAY, markers=markers)


def write_marker_bag(
    path: str | Path, doc: Mapping[str, Any], stamp_ns: int, *, style: MarkerStyle | None = None,
    storage: str = "mcap",
) -> int:
    """Write the markers of ``doc`` into a bag (form from the suffix, see :class:`BagWriter`); returns the
    number of markers."""  # fmt: skip
    with BagWriter(path, storage=storage) as w:
        msg = build_marker_array(w.store, doc, stamp_ns, style)
        conn = w.add_topic(MARKER_TOPIC, MARKER_ARRAY)
        w.write(conn, stamp_ns, msg)
        return len(msg.markers)
