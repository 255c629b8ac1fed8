"""Message definitions the package ships, and the type stores built from them.

rosbags' ROS 1 Noetic store lacks ``tf2_msgs`` and ``tf``, and no store has ``vision_msgs``. The shipped
``.msg`` files (``semantic_map/data/msg/ros1`` and ``.../ros2``) fill the gaps: :func:`shipped_typestore`
returns the rosbags base store of a ROS version with them registered on top. Bags that carry their own
definitions are read with those (see :mod:`semantic_map.ros.reader`); these stores are the fallback and
the source of the definitions written into example and marker bags.
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from importlib.resources.abc import Traversable
from typing import Any, Literal

from ..errors import BagError

__all__ = [
    "CAMERA_INFO",
    "COMPRESSED_IMAGE",
    "DETECTION2D_ARRAY",
    "DETECTION3D_ARRAY",
    "IMAGE",
    "MARKER_ARRAY",
    "POINTCLOUD2",
    "TF_MESSAGE",
    "TF_MESSAGE_ROS1_OLD",
    "VISION_INFO",
    "RosVersion",
    "dependencies",
    "shipped_definitions",
    "shipped_typestore",
]

RosVersion = Literal[1, 2]

DETECTION3D_ARRAY = "vision_msgs/msg/Detection3DArray"
DETECTION2D_ARRAY = "vision_msgs/msg/Detection2DArray"
IMAGE = "sensor_msgs/msg/Image"
COMPRESSED_IMAGE = "sensor_msgs/msg/CompressedImage"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
TF_MESSAGE_ROS1_OLD = "tf/msg/tfMessage"  # the ROS 1 tf (not tf2) type, same layout
MARKER_ARRAY = "visualization_msgs/msg/MarkerArray"
POINTCLOUD2 = "sensor_msgs/msg/PointCloud2"
VISION_INFO = "vision_msgs/msg/VisionInfo"  # a detector's metadata; database_location can name the label map


def _msg_root(ros_version: RosVersion) -> Traversable:
    return resources.files("semantic_map").joinpath("data", "msg", f"ros{ros_version}")


def _walk_msg_files(root: Traversable) -> list[tuple[str, str]]:
    """(normalised type name ``pkg/msg/Name``, text) of every ``pkg/msg/Name.msg`` below ``root``."""
    found: list[tuple[str, str]] = []
    for pkg in sorted(root.iterdir(), key=lambda p: p.name):
        msg_dir = pkg.joinpath("msg")
        if not pkg.is_dir() or not msg_dir.is_dir():
            continue
        for f in sorted(msg_dir.iterdir(), key=lambda p: p.name):
            if f.name.endswith(".msg"):
                found.append((f"{pkg.name}/msg/{f.name[:-4]}", f.read_text(encoding="utf-8")))
    return found


@cache
def shipped_definitions(ros_version: RosVersion) -> dict[str, Any]:
    """The shipped definitions of one ROS version as a rosbags ``Typesdict``."""
    from rosbags.typesys import get_types_from_msg

    types: dict[str, Any] = {}
    for name, text in _walk_msg_files(_msg_root(ros_version)):
        types.update(get_types_from_msg(text, name))
    return types


@cache
def shipped_typestore(ros_version: RosVersion) -> Any:
    """rosbags store of ROS ``ros_version`` (1: Noetic, 2: Humble) plus the shipped definitions (cached).

    Treat it as read-only: it is shared.
    """
    from rosbags.typesys import Stores, get_typestore

    if ros_version not in (1, 2):
        raise BagError(f"ROS version must be 1 or 2, got {ros_version!r}")
    store = get_typestore(Stores.ROS1_NOETIC if ros_version == 1 else Stores.ROS2_HUMBLE)
    shipped = shipped_definitions(ros_version)
    store.register({k: v for k, v in shipped.items() if k not in store.fielddefs})
    return store


def dependencies(fielddefs: dict[str, Any], msgtype: str) -> list[str]:
    """``msgtype`` and every type it refers to (transitively), from a rosbags ``fielddefs`` table."""
    from rosbags.interfaces import Nodetype

    seen: list[str] = []
    stack = [msgtype]
    while stack:
        name = stack.pop()
        if name in seen or name not in fielddefs:
            continue
        seen.append(name)
        _consts, fields = fielddefs[name]
        for _fname, desc in fields:
            node, arg = desc
            if node == Nodetype.NAME:
                stack.append(arg)
            elif node in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                (sub_node, sub_arg), _n = arg
                if sub_node == Nodetype.NAME:
                    stack.append(sub_arg)
    return seen
