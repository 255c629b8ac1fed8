"""``semantic-map replay BAG``: a recorded run in, a JSON map, a marker bag and a top-down PNG out."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..extras import Extra
from ..ros.stream import MAX_DURATION_S
from .argtypes import bounded_float
from .export import add_graph_options, add_rerun_option, graph_outputs, live_logger

__all__ = ["add_replay_options", "register", "replay_inputs", "replay_kwargs", "run_replay"]

_DESCRIPTION = """\
Replay a ROS 1 .bag, a ROS 2 bag folder (sqlite3 or mcap) or a bare .db3/.mcap file into a semantic map.
Detections: vision_msgs/Detection3DArray (topic found by type); transforms: /tf and /tf_static.
Without --out/--markers/--png all three are written beside each other in the current folder, named
after the bag (<name>_map.json, <name>_markers.mcap, <name>_map.png); with any of them, only those."""


def add_replay_options(p: argparse.ArgumentParser) -> None:
    """The options of how a bag is read into a map, shared by ``replay`` and ``replay-batch``."""
    p.add_argument("--detections", metavar="TOPIC", help="the Detection3DArray topic (default: found by type)")
    p.add_argument("--label-map", metavar="FILE",
                   help="class ids -> vocabulary types: a YAML/JSON file, or coco80 (COCO category ids), "
                        "coco80-index (0..79 ids), vocabulary (the vocabulary's own names and ids); default: the "
                        "map the bag's vision_msgs/VisionInfo names, else coco80")  # fmt: skip
    p.add_argument("--min-score", type=bounded_float(0.0, 1.0), default=0.0, metavar="S",
                   help="drop detections scoring below S (0..1)")  # fmt: skip
    p.add_argument("--map-frame", default="map", help="the map frame (default map; falls back to odom if absent)")
    p.add_argument("--base-frame", default="base_link", help="the robot frame of the trajectory")
    p.add_argument("--tf-wait", type=bounded_float(0.0, MAX_DURATION_S, low_open=True, unit="seconds"), default=0.5,
                   metavar="SECONDS",
                   help="how long a detection may wait for its transform (bag time; default 0.5)")
    p.add_argument("--detections2d", metavar="TOPIC",
                   help="read this vision_msgs/Detection2DArray topic with a depth image (default: found by type "
                        "when the bag has no Detection3DArray)")  # fmt: skip
    p.add_argument("--depth", metavar="TOPIC", help="the depth image topic of 2D detections (Image 16UC1/32FC1 or "
                   "CompressedImage compressedDepth; default: found by type and name)")  # fmt: skip
    p.add_argument("--camera-info", metavar="TOPIC", help="the depth camera's CameraInfo topic (default: found by "
                   "type, nearest the depth topic's name)")  # fmt: skip
    p.add_argument("--depth-tolerance", type=bounded_float(0.0, MAX_DURATION_S, unit="seconds"), default=0.05,
                   metavar="SECONDS",
                   help="a 2D detection takes the depth image nearest its stamp, at most this far (default 0.05)")
    p.add_argument("--models", metavar="NAME|FILE",
                   help="a shipped model's name (office_kitchen, home) or a model file (default: office_kitchen)")


def replay_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of ``semantic_map.ros.replay`` from the options of ``add_replay_options``."""
    return {
        "models": args.models, "detections_topic": args.detections, "label_map": args.label_map,
        "min_score": args.min_score, "map_frame": args.map_frame, "base_frame": args.base_frame,
        "tf_wait_s": args.tf_wait, "detections2d_topic": args.detections2d, "depth_topic": args.depth,
        "camera_info_topic": args.camera_info, "depth_tolerance_s": args.depth_tolerance,
    }  # fmt: skip


def replay_inputs(args: argparse.Namespace, bags: list[Path]) -> list[tuple[str, Path | None]]:
    """The files a replay reads (for :func:`semantic_map.cli.paths.check_outputs`): the bags, the label map
    and model files."""
    label_map = Path(args.label_map) if args.label_map and Path(args.label_map).exists() else None
    return [*(("the input bag", b) for b in bags), ("--label-map", label_map),
            ("--models", Path(args.models) if args.models else None)]  # fmt: skip


def register(top: Any, groups: dict[str, Any]) -> None:
    p = top.add_parser("replay", help="replay a rosbag into a semantic map", description=_DESCRIPTION,
                       formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    p.add_argument("bag", help="ROS 1 .bag, ROS 2 bag folder, or .db3/.mcap file")
    p.add_argument("--out", metavar="MAP.json", help="write the JSON map here")
    p.add_argument("--markers", metavar="OUT.mcap",
                   help="write a visualization_msgs/MarkerArray bag here (.mcap default; .bag: ROS 1; .db3: sqlite3)")
    p.add_argument("--png", metavar="MAP.png", help="write a top-down figure here")
    add_graph_options(p)
    add_rerun_option(p)
    add_replay_options(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run_replay, extras=(Extra.ROS,))


def run_replay(args: argparse.Namespace) -> int:
    from ..ros import ReplayStats, format_summary, replay
    from ..ros.outputs import ReplayOutputs, default_outputs, write_replay_outputs
    from ..ros.reader import bag_kind
    from .paths import check_outputs

    bag = Path(args.bag)
    bag_kind(bag)  # a clear error before anything else
    outs = (args.out, args.markers, args.png)
    outputs = ReplayOutputs(*(Path(x) if x else None for x in outs)) if any(outs) else default_outputs(bag)
    graph, graph_format = graph_outputs(args)
    outputs = replace(outputs, graph=graph, graph_format=graph_format)
    check_outputs(replay_inputs(args, [bag]), [("--out", outputs.map_json), ("--markers", outputs.markers),
                                               ("--png", outputs.png), ("--graph", outputs.graph)])  # fmt: skip
    for path in outputs.paths():  # a folder that cannot be made fails now, not after the replay
        path.parent.mkdir(parents=True, exist_ok=True)
    stats = ReplayStats()
    live = live_logger(args, "replay --rerun")
    try:
        smap = replay(bag, stats=stats, progress=not args.quiet, observer=live, **replay_kwargs(args))
    except BaseException:
        if live is not None:
            live.abort()
        raise
    written = write_replay_outputs(bag, smap, stats, outputs)
    if live is not None and (rrd := live.close(smap)) is not None:
        written.append(rrd)
    sys.stdout.write(format_summary(stats) + "\n")
    sys.stdout.write("wrote " + ", ".join(str(p) for p in written) + "\n")
    return 0
