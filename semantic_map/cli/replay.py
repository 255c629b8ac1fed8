"""``semantic-map replay BAG``: a recorded run in, a JSON map, a marker bag and a top-down PNG out."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

__all__ = ["register", "run_replay"]

_DESCRIPTION = """\
Replay a ROS 1 .bag, a ROS 2 bag folder (sqlite3 or mcap) or a bare .db3/.mcap file into a semantic map.
Detections: vision_msgs/Detection3DArray (topic found by type); transforms: /tf and /tf_static.
Without --out/--markers/--png all three are written beside each other in the current folder, named
after the bag (<name>_map.json, <name>_markers.mcap, <name>_map.png); with any of them, only those."""


def register(top: Any, groups: dict[str, Any]) -> None:
    p = top.add_parser("replay", help="replay a rosbag into a semantic map", description=_DESCRIPTION,
                       formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    p.add_argument("bag", help="ROS 1 .bag, ROS 2 bag folder, or .db3/.mcap file")
    p.add_argument("--out", metavar="MAP.json", help="write the JSON map here")
    p.add_argument("--markers", metavar="OUT.mcap",
                   help="write a visualization_msgs/MarkerArray bag here (.mcap default; .bag: ROS 1; .db3: sqlite3)")
    p.add_argument("--png", metavar="MAP.png", help="write a top-down figure here")
    p.add_argument("--detections", metavar="TOPIC", help="the Detection3DArray topic (default: found by type)")
    p.add_argument("--label-map", metavar="FILE", default="coco80",
                   help="class ids -> vocabulary types: a YAML/JSON file, or coco80 (default; COCO category ids), "
                        "coco80-index (0..79 ids), vocabulary (the vocabulary's own names and ids)")  # fmt: skip
    p.add_argument("--min-score", type=float, default=0.0, metavar="S", help="drop detections scoring below S")
    p.add_argument("--map-frame", default="map", help="the map frame (default map; falls back to odom if absent)")
    p.add_argument("--base-frame", default="base_link", help="the robot frame of the trajectory")
    p.add_argument("--tf-wait", type=float, default=0.5, metavar="SECONDS",
                   help="how long a detection may wait for its transform (bag time; default 0.5)")
    p.add_argument("--models", metavar="FILE", help="concept model file (default: the shipped models)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run_replay)


def run_replay(args: argparse.Namespace) -> int:
    from ..ros import ReplayStats, format_summary, map_document, replay
    from ..ros.reader import bag_kind

    bag = Path(args.bag)
    bag_kind(bag)  # a clear error before anything else
    outs = (args.out, args.markers, args.png)
    stem = bag.stem if bag.is_file() else bag.name
    out: Path | None
    markers: Path | None
    png: Path | None
    if not any(outs):
        out, markers, png = Path(f"{stem}_map.json"), Path(f"{stem}_markers.mcap"), Path(f"{stem}_map.png")
    else:
        out, markers, png = (Path(x) if x else None for x in outs)
    stats = ReplayStats()
    smap = replay(
        bag, models=args.models, stats=stats, progress=not args.quiet, detections_topic=args.detections,
        label_map=args.label_map, min_score=args.min_score, map_frame=args.map_frame,
        base_frame=args.base_frame, tf_wait_s=args.tf_wait,
    )  # fmt: skip
    doc = map_document(smap)
    doc["frame"] = stats.map_frame
    if out is not None:
        from ..atomic import atomic_write_text

        atomic_write_text(out, json.dumps(doc, indent=1, sort_keys=False) + "\n")
    if markers is not None:
        from ..ros.markers import write_marker_bag

        traj = doc.get("trajectory") or []
        stamp_ns = round(traj[-1][0] * 1e9) if traj else 0
        write_marker_bag(markers, doc, stamp_ns)
    if png is not None:
        from ..viz.topdown import write_topdown_png

        write_topdown_png(doc, png, title=f"{bag.name}: {stats.objects} objects, {stats.groups} groups")
    sys.stdout.write(format_summary(stats) + "\n")
    written = [str(p) for p in (out, markers, png) if p is not None]
    sys.stdout.write("wrote " + ", ".join(written) + "\n")
    return 0
