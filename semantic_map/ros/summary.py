"""What a replay did: counts of messages, detections used and dropped (and why), and the one-line summary."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

__all__ = ["DropReason", "ReplayStats", "format_summary"]


class DropReason(StrEnum):
    """Why a detection did not reach the map."""

    NO_HYPOTHESIS = "no_hypothesis"  # a Detection3D without results
    NON_FINITE = "non_finite"  # NaN or infinite position or score (in the message, or after the transform)
    BAD_SCORE = "bad_score"  # score outside [0, 1]
    LOW_SCORE = "low_score"  # score below min_score
    UNMAPPED = "unmapped_class"  # class id the label map does not map
    TF_TIMEOUT = "tf_timeout"  # no transform to the map frame within tf_wait_s of its arrival
    TF_PAST = "tf_past"  # stamp before the oldest transform kept (before the first one, or pruned)
    END_OF_BAG = "end_of_bag"  # still waiting for its transform when the bag ended
    UNKNOWN_FRAME = "unknown_frame"  # its frame never appeared in the bag's TF (timed out or left at the end)
    UNKNOWN_LABEL = "unknown_label"  # the map rejected the label (not in its vocabulary)
    NO_DEPTH = "no_depth"  # a 2D detection with no depth image within depth_tolerance_s of its stamp
    NO_CAMERA_INFO = "no_camera_info"  # a 2D detection before any usable CameraInfo
    NO_VALID_DEPTH = "no_valid_depth"  # a 2D box without a valid depth pixel in its central region
    BAD_DEPTH_IMAGE = "bad_depth_image"  # its depth image does not decode (unknown encoding, corrupt data)
    DEPTH_SIZE_MISMATCH = "depth_size_mismatch"  # its depth image is not of CameraInfo's size


@dataclass
class ReplayStats:
    """Mutable counters filled during a replay (pass one in to read them afterwards)."""

    messages_read: int = 0
    bag_messages: int = 0  # every message of the bag (the replay reads the TF and detection topics)
    tf_messages: int = 0
    tf_rejected: int = 0
    detection_messages: int = 0
    empty_arrays: int = 0
    detections_seen: int = 0
    detections_used: int = 0
    doors_used: int = 0
    poses: int = 0
    dropped: Counter[DropReason] = field(default_factory=Counter)
    unmapped_classes: Counter[str] = field(default_factory=Counter)
    unknown_frames: Counter[str] = field(default_factory=Counter)  # frame -> detections dropped as unknown_frame
    undecodable: Counter[str] = field(default_factory=Counter)
    detections_topic: str = ""
    map_frame: str = ""
    label_map: str = ""  # the label map used (a shipped name or a file)
    objects: int = 0
    groups: int = 0
    places: int = 0

    @property
    def dropped_total(self) -> int:
        return sum(self.dropped.values())

    def as_dict(self) -> dict[str, Any]:
        """Plain JSON-able counts (sorted keys, so equal replays give equal text)."""
        return {
            "messages_read": self.messages_read,
            "bag_messages": self.bag_messages,
            "tf_messages": self.tf_messages,
            "tf_rejected": self.tf_rejected,
            "detection_messages": self.detection_messages,
            "empty_arrays": self.empty_arrays,
            "detections_seen": self.detections_seen,
            "detections_used": self.detections_used,
            "doors_used": self.doors_used,
            "poses": self.poses,
            "dropped": {r.value: n for r, n in sorted(self.dropped.items(), key=lambda kv: kv[0].value)},
            "unmapped_classes": dict(sorted(self.unmapped_classes.items())),
            "unknown_frames": dict(sorted(self.unknown_frames.items())),
            "undecodable": dict(sorted(self.undecodable.items())),
            "detections_topic": self.detections_topic,
            "map_frame": self.map_frame,
            "label_map": self.label_map,
        }


def format_summary(stats: ReplayStats, max_classes: int = 5) -> str:
    """One line: messages read, detections used, dropped (and why), objects, groups, places."""
    of_bag = f" of {stats.bag_messages}" if stats.bag_messages > stats.messages_read else ""
    parts = [f"{stats.messages_read}{of_bag} messages read ({stats.tf_messages} TF, "
             f"{stats.detection_messages} detection arrays"]  # fmt: skip
    if stats.empty_arrays:
        parts[-1] += f", {stats.empty_arrays} empty"
    parts[-1] += ")"
    undecodable = sum(stats.undecodable.values())
    if undecodable:
        parts.append(f"{undecodable} undecodable")
    parts.append(
        f"{stats.detections_used} of {stats.detections_seen} detections used"
        + (f" ({stats.doors_used} doors)" if stats.doors_used else "")
    )
    if stats.dropped_total:
        reasons = []
        for reason, n in sorted(stats.dropped.items(), key=lambda kv: (-kv[1], kv[0].value)):
            text = f"{reason.value} {n}"
            named = {DropReason.UNMAPPED: stats.unmapped_classes, DropReason.UNKNOWN_FRAME: stats.unknown_frames}
            if named.get(reason):
                top = named[reason].most_common(max_classes)
                more = len(named[reason]) - len(top)
                text += " [" + ", ".join(f"{c}: {k}" for c, k in top) + (f", +{more} more" if more > 0 else "") + "]"
            reasons.append(text)
        parts.append(f"{stats.dropped_total} dropped (" + "; ".join(reasons) + ")")
    else:
        parts.append("0 dropped")
    if stats.tf_rejected:
        parts.append(f"{stats.tf_rejected} TF transforms rejected")
    parts.append(f"{stats.objects} objects, {stats.groups} groups, {stats.places} places")
    return "replay: " + "; ".join(parts)
