"""Which topics a replay of 2D detections reads: the Detection2DArray, the depth image and the CameraInfo.

2D detections are read when ``detections2d_topic`` names a topic, or when none of ``detections_topic`` is
given and the bag has no ``Detection3DArray`` but a ``Detection2DArray`` topic. Found by type (each one
overridable by its option):
- detections: the ``Detection2DArray`` topic with most messages;
- depth: among ``sensor_msgs/Image`` and ``CompressedImage`` topics, those whose name contains ``depth``
  (``/camera/depth/image_raw``, ``.../compressedDepth``): raw images first, then most messages;
- camera info: among ``CameraInfo`` topics, the one sharing the longest name prefix with the depth topic
  (``/camera/depth/image_raw`` -> ``/camera/depth/camera_info``), then most messages.
A bag lacking one of them is a BagError naming the option that chooses it.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

from ..errors import BagError
from .msgdefs import CAMERA_INFO, COMPRESSED_IMAGE, DETECTION2D_ARRAY, DETECTION3D_ARRAY, IMAGE

__all__ = ["Inputs2D", "find_inputs_2d"]

log = logging.getLogger("semantic_map.ros")


@dataclass(frozen=True)
class Inputs2D:
    detections: str
    depth: str
    depth_msgtype: str
    camera_info: str


def _named(bag: Any, name: str, types: tuple[str, ...], option: str) -> Any:
    match = [t for t in bag.topics if t.name == name]
    if not match:
        raise BagError(
            f"bag {str(bag.path)!r} has no topic {name!r} ({option}); its topics are: {bag.describe_topics()}"
        )
    if match[0].msgtype not in types:
        raise BagError(
            f"topic {name!r} ({option}) carries {match[0].msgtype}, not {' or '.join(types)}; "
            f"the bag's topics are: {bag.describe_topics()}"
        )
    return match[0]


def _shared_prefix(a: str, b: str) -> int:
    """How many leading characters ``a`` and ``b`` share."""
    n = 0
    for x, y in zip(a, b, strict=False):
        if x != y:
            break
        n += 1
    return n


def _is_depth(t: Any) -> bool:
    return t.msgtype in (IMAGE, COMPRESSED_IMAGE) and "depth" in t.name.lower()


def find_inputs_2d(bag: Any, opts: Any) -> Inputs2D | None:
    """The 2D inputs of the bag, or None when the replay reads 3D detections (see the module doc)."""
    topics = bag.topics
    if opts.detections2d_topic is not None:
        det = _named(bag, opts.detections2d_topic, (DETECTION2D_ARRAY,), "--detections2d").name
    else:
        if opts.detections_topic is not None or any(t.msgtype == DETECTION3D_ARRAY for t in topics):
            return None
        found = sorted((t for t in topics if t.msgtype == DETECTION2D_ARRAY), key=lambda t: (-t.count, t.name))
        if not found:
            return None  # the 3D search reports the missing detections
        if len(found) > 1:
            log.warning("several 2D detection topics (%s); using %s (most messages) — choose with --detections2d",
                        ", ".join(t.name for t in found), found[0].name)  # fmt: skip
        det = found[0].name
    if opts.depth_topic is not None:
        depth = _named(bag, opts.depth_topic, (IMAGE, COMPRESSED_IMAGE), "--depth")
    else:
        cands = sorted((t for t in topics if _is_depth(t)), key=lambda t: (t.msgtype != IMAGE, -t.count, t.name))
        if not cands:
            raise BagError(
                f"2D detections ({det}) need a depth image, but bag {str(bag.path)!r} has no depth topic "
                f"(a sensor_msgs/Image or CompressedImage topic named '*depth*'); its topics "
                f"are: {bag.describe_topics()}. Name it with --depth"
            )
        depth = cands[0]
    if opts.camera_info_topic is not None:
        info = _named(bag, opts.camera_info_topic, (CAMERA_INFO,), "--camera-info").name
    else:
        infos = [t for t in topics if t.msgtype == CAMERA_INFO]
        if not infos:
            raise BagError(
                f"2D detections ({det}) need the depth camera's sensor_msgs/CameraInfo, but bag {str(bag.path)!r} "
                f"has none; its topics are: {bag.describe_topics()}. Name it with --camera-info"
            )
        infos.sort(key=lambda t: (-_shared_prefix(t.name, depth.name), -t.count, t.name))
        info = infos[0].name
    log.info("2D detections %s with depth %s and camera info %s", det, depth.name, info)
    return Inputs2D(det, depth.name, depth.msgtype, info)
