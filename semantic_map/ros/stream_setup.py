"""What a replay reads, chosen before its first message: the detection topic, the map frame (a first pass
over the TF topics only, stopping once the frame is seen) and the label map."""

from __future__ import annotations

import logging
import struct
from pathlib import Path

from ..errors import BagError
from .label_map import LabelMap, load_label_map, shipped_map_of_vision_info
from .msgdefs import DETECTION3D_ARRAY
from .reader import BagReader
from .tf_buffer import Transform, normalise_frame, transforms_of

__all__ = ["choose_label_map", "choose_map_frame", "find_detection_topic", "tf_frames"]

log = logging.getLogger("semantic_map.ros")


def find_detection_topic(bag: BagReader, wanted: str | None) -> str:
    topics = bag.topics
    if wanted is not None:
        match = [t for t in topics if t.name == wanted]
        if not match:
            raise BagError(
                f"bag {str(bag.path)!r} has no topic {wanted!r}; its topics are: {bag.describe_topics()}"
            )
        if match[0].msgtype != DETECTION3D_ARRAY:
            raise BagError(
                f"topic {wanted!r} carries {match[0].msgtype}, not {DETECTION3D_ARRAY}; "
                f"the bag's topics are: {bag.describe_topics()}"
            )
        return wanted
    found = [t for t in topics if t.msgtype == DETECTION3D_ARRAY]
    if not found:
        raise BagError(
            f"bag {str(bag.path)!r} has no {DETECTION3D_ARRAY} topic; its topics are: {bag.describe_topics()}. "
            "Record the detector's output, or name a topic with --detections"
        )
    found.sort(key=lambda t: (-t.count, t.name))
    if len(found) > 1:
        log.warning(
            "several detection topics (%s); using %s (most messages) — choose with --detections",
            ", ".join(t.name for t in found),
            found[0].name,
        )
    return found[0].name


def tf_frames(bag: BagReader, tf_topics: list[str], wanted: str) -> set[str]:
    """Frames named by the bag's TF messages, over the whole bag; stops early once ``wanted`` is seen."""
    frames: set[str] = set()
    if not tf_topics:
        return frames
    for conn, _log_ns, raw in bag.raw_messages(tf_topics):
        fast = bag.fast_decoder(conn.msgtype)
        transforms: list[Transform] | None = None
        if fast is not None:
            try:
                transforms = fast(raw)
            except (struct.error, ValueError, UnicodeDecodeError, IndexError):
                transforms = None
        if transforms is None:
            msg = bag.deserialize(conn, raw)
            if msg is None:
                continue
            transforms = transforms_of(msg)
        for parent, child, *_ in transforms:
            frames.add(normalise_frame(parent))
            frames.add(normalise_frame(child))
        if wanted in frames:
            break
    bag.undecodable.clear()  # the main pass counts them
    return frames


def choose_map_frame(wanted: str, frames: set[str], has_tf: bool) -> str:
    wanted = normalise_frame(wanted)
    if not has_tf:
        log.warning("the bag has no TF topics; only detections already in frame %r are used", wanted)
        return wanted
    if wanted in frames:
        return wanted
    if wanted == "map" and "odom" in frames:
        log.warning("the bag's TF tree has no 'map' frame; using 'odom' as the map frame (drift is not corrected)")
        return "odom"
    raise BagError(
        f"frame {wanted!r} is not in the bag's TF tree (frames seen: {', '.join(sorted(frames)) or 'none'}); "
        "choose the map frame with --map-frame"
    )


def choose_label_map(bag: BagReader, spec: LabelMap | str | Path | None, info_topics: list[str]) -> LabelMap:
    """``spec`` when given; else the shipped map a ``vision_msgs/VisionInfo`` of the bag names in its
    ``database_location`` (``semantic_map/label_maps/<name>``); else ``coco80``."""
    if spec is not None:
        return load_label_map(spec)
    for m in bag.messages(info_topics):
        name = shipped_map_of_vision_info(str(getattr(m.msg, "database_location", "")))
        if name is not None:
            log.info("label map %r, as the bag's %s names it", name, m.topic)
            return load_label_map(name)
        break
    return load_label_map(None)
