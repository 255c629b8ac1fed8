"""``semantic-map replay-batch`` and ``semantic-map evaluate apartments``: many bags or apartments as
Dask tasks, on a local cluster of worker processes or an existing cluster (``--scheduler``).

Exit codes: 0 every bag (seed) succeeded; 1 some failed (the report says which and why); 3 every one
failed; 2 bad input before anything ran (no bags found, a malformed ``--scheduler`` address, an
unreachable scheduler, a bad option or model file) — printed as ``error: ...``; 130 interrupted.
dask and distributed are imported inside the handlers only.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..extras import Extra
from .apartment_sim import add_kind_option, apartment_settings, parse_seeds
from .export import FORMATS
from .paths import check_outputs
from .replay import add_replay_options, replay_inputs, replay_kwargs

__all__ = ["EXIT_ALL_FAILED", "EXIT_OK", "EXIT_SOME_FAILED", "exit_code", "register"]

EXIT_OK = 0
EXIT_SOME_FAILED = 1
EXIT_ALL_FAILED = 3  # 2 is bad input (semantic_map.cli.main)

_EPILOG = """\
exit status: 0 all succeeded, 1 some failed (see the report), 3 all failed, 2 bad input (nothing ran).
An existing cluster: `dask scheduler` prints its address (tcp://HOST:8786); start workers with
`dask worker tcp://HOST:8786 --nworkers N --nthreads 1` where semantic_map is installed and the bags are
readable under the same paths; then pass --scheduler tcp://HOST:8786."""

_BATCH_DESCRIPTION = """\
Replay every bag (a .bag, .mcap or .db3 file or a ROS 2 bag folder; folders are searched for bags) as one
Dask task. Per bag, the files `semantic-map replay` writes go to a subfolder of --out named after the bag
(<stem>_map.json, <stem>_map.png unless --no-png, <stem>_markers.mcap with --markers); the merged report is
--out/report.json and --out/report.csv. A bag that fails is a failed row of the report; the batch goes on."""


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid value {text!r}: expected a positive integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"invalid value {value}: expected a positive integer")
    return value


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid value {text!r}: expected a non-negative integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"invalid value {value}: expected a non-negative integer")
    return value


def _cluster_options(p: argparse.ArgumentParser) -> None:
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_positive_int, metavar="N",
                       help="worker processes of the local cluster (1 thread each; default: one per CPU)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on an existing Dask cluster, e.g. tcp://10.0.0.5:8786, instead of a local one")
    p.add_argument("--retries", type=_count, default=2, metavar="N",
                   help="Dask retries per task: after a lost worker (local cluster; an existing one uses its "
                        "distributed.scheduler.allowed-failures) or an unexpected error (default 2)")  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def register(top: Any, groups: dict[str, Any]) -> None:
    p = top.add_parser("replay-batch", help="replay many rosbags on a Dask cluster into maps and one report",
                       description=_BATCH_DESCRIPTION, epilog=_EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    p.add_argument("bags", nargs="+", metavar="BAG_OR_DIR", help="bags, or folders searched for bags")
    p.add_argument("--out", default=".", metavar="DIR", help="output folder (default: the current folder)")
    p.add_argument("--markers", action="store_true", help="also write each map's MarkerArray bag (.mcap)")
    p.add_argument("--no-png", action="store_true", help="do not draw the top-down PNGs")
    p.add_argument("--graph", choices=FORMATS, metavar="FORMAT",
                   help="also write each map as a graph: spark-dsg (<stem>_graph.dsg.json), graphml or node-link")
    add_replay_options(p)
    _cluster_options(p)
    p.set_defaults(func=run_replay_batch, extras=(Extra.ROS, Extra.FLEET))

    e = groups["evaluate"].add_parser(
        "apartments", help="simulate, replay and score apartments as Dask tasks (one per seed)",
        description="For each seed, as one Dask task: simulate the apartment, replay its bag and score the map "
        "(as `evaluate apartment`, seed for seed); print rooms typed right, fused rooms and group concepts right "
        "per seed and in total.", epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
    )  # fmt: skip
    e.add_argument("--seeds", type=parse_seeds, required=True, help="seeds, e.g. 0-9 or 3,5,11")
    e.add_argument("--frames", type=_positive_int, metavar="K",
                   help="frames per apartment (default: 4 per second of driving)")
    e.add_argument("--small", action="store_true", help="small apartments")
    add_kind_option(e)
    e.add_argument("--models", metavar="NAME|FILE",
                   help="a shipped model's name (office_kitchen, home) or a model file (default: office_kitchen)")
    e.add_argument("--json", type=Path, metavar="OUT", help="write every score as JSON here")
    _cluster_options(e)
    e.set_defaults(func=run_evaluate_apartments, extras=(Extra.SIM, Extra.ROS, Extra.FLEET))


def exit_code(total: int, failed: int) -> int:
    """0 none failed, 1 some, 3 all (2 stays bad input)."""
    if failed == 0:
        return EXIT_OK
    return EXIT_ALL_FAILED if failed >= total else EXIT_SOME_FAILED


def run_replay_batch(args: argparse.Namespace) -> int:
    from ..fleet import find_bags, folder_names, replay_many
    from ..ros.outputs import default_outputs

    out = Path(args.out)
    bags = find_bags(args.bags)
    outputs: list[tuple[str, Path | None]] = [("--out", out / "report.json"), ("--out", out / "report.csv")]
    for bag, folder in zip(bags, folder_names(bags), strict=True):
        outputs += [("--out", p) for p in default_outputs(bag, out / folder, markers=args.markers,
                                                          png=not args.no_png).paths()]  # fmt: skip
    check_outputs(replay_inputs(args, bags), outputs)
    report = replay_many(
        args.bags, workers=args.workers, scheduler=args.scheduler, out_dir=out, png=not args.no_png,
        markers=args.markers, graph=args.graph, retries=args.retries, progress=not args.quiet, **replay_kwargs(args),
    )  # fmt: skip
    lines = []
    for r in report.results:
        if r.ok:
            types = ", ".join(p.type or "?" for p in r.places)
            retried = f", {r.attempts} attempts" if r.attempts > 1 else ""
            lines.append(f"ok      {r.folder}: {r.objects} objects, {r.groups} groups, {len(r.places)} places "
                         f"({types}); {r.messages} messages, {r.detections_used} detections used, "
                         f"{r.detections_dropped} dropped; {r.wall_s:.1f} s on {r.worker}{retried}")  # fmt: skip
        else:
            lines.append(f"FAILED  {r.folder}: {r.error}")
    lines.append(report.summary())
    lines.append(f"wrote {out / 'report.json'}, {out / 'report.csv'} and a folder per bag under {out}")
    sys.stdout.write("\n".join(lines) + "\n")
    return exit_code(len(report.results), len(report.failed))


def run_evaluate_apartments(args: argparse.Namespace) -> int:
    from ..fleet import evaluate_many

    check_outputs([("--models", args.models)], [("--json", args.json)])
    settings = apartment_settings(args.small, args.kind)
    if args.models is None and args.kind.value == "home":
        args.models = "home"
    batch = evaluate_many(args.seeds, workers=args.workers, scheduler=args.scheduler, settings=settings,
                          frames=args.frames, models=args.models, retries=args.retries,
                          progress=not args.quiet)  # fmt: skip
    sys.stdout.write(batch.table() + "\n")
    per_min = 60.0 * len(batch.runs) / batch.wall_s if batch.wall_s > 0 else float("nan")
    sys.stdout.write(f"evaluate apartments: {len(batch.scores)} of {len(batch.runs)} seeds evaluated, "
                     f"{len(batch.failures)} failed; {batch.wall_s:.1f} s on {batch.workers} workers "
                     f"({per_min:.1f} apartments/min)\n")  # fmt: skip
    if args.json is not None:
        import json

        from ..atomic import atomic_write_text

        atomic_write_text(args.json, json.dumps(batch.as_dict(), indent=1, default=str) + "\n")
    return exit_code(len(batch.runs), len(batch.failures))
