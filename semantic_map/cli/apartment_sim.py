"""``semantic-map simulate apartment``: a MuJoCo apartment explored by a robot, recorded as a rosbag."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..extras import Extra
from .export import add_rerun_option, live_logger
from .paths import check_outputs

__all__ = ["add_kind_option", "apartment_settings", "parse_seeds", "register", "run_evaluate_apartment",
           "run_simulate_apartment"]

_DESCRIPTION = """\
Generate the apartment of --seed (a corridor with doors to offices and kitchens furnished by the layout
model; --kind home: to bedrooms, a living room, a bathroom, a kitchen and a study furnished by the home
layout model), drive a robot with an RGB-D camera (640x480, 60 deg) through every room, detect objects and doors
in depth + segmentation renders, and record Detection3DArray (camera optical frame) and TF
(map -> odom -> base_link -> camera) into --out (.mcap default; .db3: ROS 2 sqlite3; .bag: ROS 1).
Replay it with: semantic-map replay run.mcap --label-map vocabulary --min-score 0.6
(a home: semantic-map replay run.mcap --models home --min-score 0.6; its bag names its label map)"""


def _kind(text: str) -> Any:
    from ..sim.apartment.params import ApartmentKind

    try:
        return ApartmentKind(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid kind {text!r}: expected "
                                         f"{' or '.join(k.value for k in ApartmentKind)}") from None


def add_kind_option(p: Any) -> None:
    """``--kind office|home`` (the apartment's kind)."""
    p.add_argument("--kind", type=_kind, default="office", metavar="office|home",
                   help="offices and kitchens (default), or a home: bedrooms, a living room, a bathroom, a kitchen "
                   "and a study; a home is typed with the home model unless --models says otherwise")


def apartment_settings(small: bool, kind: Any) -> Any:
    """The SimulationSettings of ``--small`` and ``--kind``."""
    from dataclasses import replace

    from ..sim.apartment.params import ApartmentKind, ApartmentParams, small_apartment
    from ..sim.apartment.simulate import SimulationSettings

    kind = ApartmentKind(kind)
    settings = SimulationSettings()
    if small:
        return replace(settings, apartment=small_apartment(kind))
    if kind is ApartmentKind.HOME:
        return replace(settings, apartment=ApartmentParams(kind=kind))
    return settings


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid seed {text!r}: expected a non-negative integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"invalid seed {value}: expected a non-negative integer")
    return value


def parse_seeds(text: str) -> list[int]:
    """``"0-9"``, ``"3,5,11"`` or a mix (``"0-4,10"``) -> the seeds, in order, without repeats."""
    seeds: list[int] = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part[1:]:
                a, b = part.split("-", 1)
                lo, hi = int(a), int(b)
                if lo > hi:
                    raise ValueError
                values = list(range(lo, hi + 1))
            else:
                values = [int(part)]
        except ValueError:
            raise argparse.ArgumentTypeError(f"invalid seeds {text!r}: expected e.g. 0-9 or 3,5,11") from None
        if any(v < 0 for v in values):
            raise argparse.ArgumentTypeError(f"invalid seeds {text!r}: seeds are non-negative integers")
        seeds += [v for v in values if v not in seeds]
    return seeds


def register(top: Any, groups: dict[str, Any]) -> None:
    del top
    e = groups["evaluate"].add_parser(
        "apartment", help="simulate, replay and score apartments (rooms typed, fused rooms, group concepts)",
        description="For each seed: simulate the apartment, replay its bag (vocabulary label map, min score "
        "0.6) and score the map against the truth (see semantic_map.sim.apartment.evaluate).")  # fmt: skip
    e.add_argument("--seeds", type=parse_seeds, required=True, help="seeds, e.g. 0-9 or 3,5,11")
    e.add_argument("--frames", type=int, metavar="K", help="frames per apartment (default: 4 per second of driving)")
    e.add_argument("--small", action="store_true", help="small apartments")
    add_kind_option(e)
    e.add_argument("--models", metavar="NAME|FILE",
                   help="a shipped model's name (office_kitchen, home) or a model file (default: office_kitchen)")
    e.add_argument("--json", type=Path, metavar="OUT", help="write every score as JSON here")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.set_defaults(func=run_evaluate_apartment, extras=(Extra.SIM, Extra.ROS))
    p = groups["simulate"].add_parser("apartment", help="simulate a robot exploring an apartment into a rosbag",
                                      description=_DESCRIPTION,
                                      formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    p.add_argument("--seed", type=_seed, required=True, help="apartment seed (non-negative integer)")
    p.add_argument("--out", type=Path, required=True, metavar="RUN.mcap", help="the bag to write")
    p.add_argument("--truth", type=Path, metavar="TRUTH.json",
                   help="also write the true rooms as place files: a .json list file, or a folder")
    p.add_argument("--frames", type=int, metavar="K", help="render K frames spread over the whole path "
                   "(default: 4 per second of driving)")  # fmt: skip
    p.add_argument("--small", action="store_true", help="two small offices and two small kitchens (quick runs); "
                   "a home: a bedroom and a bathroom")
    add_kind_option(p)
    p.add_argument("--pointcloud", action="store_true", help="also record sensor_msgs/PointCloud2 of the depth")
    p.add_argument("--drift", action="store_true", help="odometry drift corrected by an imperfect map -> odom")
    p.add_argument("--detections", choices=("3d", "2d"), default="3d",
                   help="3d: vision_msgs/Detection3DArray (default); 2d: Detection2DArray boxes with the depth "
                        "image (16UC1) and CameraInfo, as a 2D detector with an RGB-D camera gives them")  # fmt: skip
    p.add_argument("--depth-scale", type=int, default=2, metavar="K",
                   help="with --detections 2d: the depth image is the render downsampled by K (1..8, default 2)")
    add_rerun_option(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run_simulate_apartment, extras=(Extra.SIM, Extra.ROS))


def run_simulate_apartment(args: argparse.Namespace) -> int:
    if args.frames is not None and args.frames <= 0:
        raise InputError(f"--frames must be a positive number of frames, got {args.frames}")
    check_outputs([], [("--out", args.out), ("--truth", args.truth)])
    from dataclasses import replace

    from ..sim.apartment.simulate import simulate_apartment

    settings = apartment_settings(args.small, args.kind)
    if args.pointcloud or args.drift or args.detections != "3d" or args.depth_scale != 2:
        settings = replace(settings, record=replace(settings.record, pointcloud=args.pointcloud,
                                                    odometry_drift=args.drift, detections=args.detections,
                                                    depth_scale=args.depth_scale))  # fmt: skip
    live = live_logger(args, "simulate apartment --rerun")  # a missing extra fails before the simulation
    run = simulate_apartment(args.seed, args.out, truth=args.truth, frames=args.frames, settings=settings,
                             progress=not args.quiet)  # fmt: skip
    rrd = None
    if live is not None:  # the recorded run replayed as `evaluate apartment` does, logged as the map grows
        from ..sim.apartment.evaluate import replay_run

        try:
            models = "home" if settings.apartment.kind.value == "home" else None
            smap = replay_run(args.out, models=models, observer=live)
        except BaseException:
            live.abort()
            raise
        rrd = live.close(smap)
    r = run.record
    rooms = ", ".join(f"{room.name} ({room.place_type})" for room in run.apartment.rooms)
    sys.stdout.write(
        f"apartment {args.seed}: {rooms}; {len(run.apartment.objects)} objects, {len(run.apartment.doors)} doors\n"
        f"recorded {r.frames} frames over {r.duration_s:.1f} s ({run.route.trajectory.length_m:.1f} m): "
        f"{r.detections} detections ({r.door_detections} doors, {r.false_positives} false positives, "
        f"{r.confused} confused), {len(r.detected_objects)} of {len(run.apartment.objects)} objects seen; "
        f"real-time factor {r.real_time_factor:.1f}; wrote {args.out}"
        + (f" and {args.truth}" if args.truth else "") + (f" and {rrd}" if rrd else "") + "\n"
    )
    return 0


def run_evaluate_apartment(args: argparse.Namespace) -> int:
    import json

    from ..atomic import atomic_write_text
    from ..progress import Progress
    from ..sim.apartment.evaluate import evaluate_apartment, fleet_totals, format_fleet

    if args.frames is not None and args.frames <= 0:
        raise InputError(f"--frames must be a positive number of frames, got {args.frames}")
    if args.models is None and args.kind.value == "home":
        args.models = "home"
    if args.models is not None:
        from ..concepts.bundle import SHIPPED_MODELS, resolve_model_path

        if args.models not in SHIPPED_MODELS and not Path(args.models).is_file():
            raise InputError(f"--models {args.models!r} is no file; give a model file (train places --out ...) "
                             f"or a shipped model's name ({', '.join(SHIPPED_MODELS)})")
        args.models = resolve_model_path(args.models)
    check_outputs([("--models", args.models)], [("--json", args.json)])
    settings = apartment_settings(args.small, args.kind)
    scores = []
    with Progress(len(args.seeds), "evaluate apartments", unit="apartment", enabled=not args.quiet) as bar:
        for seed in args.seeds:
            scores.append(evaluate_apartment(seed, settings=settings, frames=args.frames, models=args.models))
            bar.update(1, note=f"seed {seed}")
    sys.stdout.write(format_fleet(scores) + "\n")
    if args.json is not None:
        doc = {"seeds": args.seeds, "totals": fleet_totals(scores), "apartments": [s.as_dict() for s in scores]}
        atomic_write_text(args.json, json.dumps(doc, indent=1, default=str) + "\n")
    return 0
