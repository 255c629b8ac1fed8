"""Benchmark of ``semantic_map.fleet.replay_many``: bags per minute on 1 and 2 worker processes, the
speed-up, and the scheduler's overhead per task.

    .venv/bin/python tools/bench_fleet.py [--bags 12] [--repeats 3] [--workers 1 2] [--keep DIR]

The bags are CPU-bound replays: the office + kitchen walk of ``tools/make_example_bags.py`` (69 objects)
driven slowly (0.3 m/s, 150 s) with detections at 30 Hz and TF at 100 Hz — about 20 000 detections and
22 000 messages a bag, about 2 s of CPU per replay on this kind of machine. One bag is written (mcap) and
copied ``--bags`` times into a temporary folder (``--keep DIR`` keeps them there).

Per worker count a LocalCluster (127.0.0.1, one thread per worker process) is started and warmed up (one
replay per worker, so imports are not timed); then, ``--repeats`` rounds, each running one batch per
worker count (``replay_many`` writing each bag's map JSON and PNG, as ``replay-batch`` does) and
measuring what two plain processes get from the machine at that moment (the ceiling: 2.0 on two idle
cores; other processes on a shared machine lower it). Reported are the medians of the batch wall time (first
task submitted to last result in), the bags per minute, the summed wall and CPU time of the tasks (CPU
over ``workers * batch wall`` is the share of the worker slots spent computing: well below 100 % means
the workers waited for a core, i.e. other processes had it), and the cluster start-up. ``speed-up`` =
bags/min on the most workers over bags/min on one (target >= 1.7 on 2 cores). Scheduler overhead per
task: ``--noop`` empty tasks through the same submission loop (start events, progress, as_completed) on
the largest cluster, wall time / tasks; and per bag, ``workers * wall - sum(task wall)`` / bags (time a
worker slot was not replaying). The load average is printed too: other processes lower the speed-up, so
the speed-up is also given over the quiet rounds alone (the two plain processes ran >= 1.8x).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

LABEL_MAP = "vocabulary"
QUIET_CEILING = 1.8  # a round counts as quiet when two plain processes ran at least this much faster than one


def make_bags(folder: Path, n: int, seed: int = 0) -> list[Path]:
    """One CPU-bound walk bag, copied ``n`` times into ``folder``."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from make_example_bags import build_scene

    from semantic_map.sim.walk import WalkParams, write_walk_bag

    folder.mkdir(parents=True, exist_ok=True)
    first = folder / "walk_00.mcap"
    if not first.exists():
        scene, _ = build_scene(seed, 1.0)
        params = WalkParams(seed=seed, detection_hz=30.0, tf_hz=100.0, map_odom_hz=20.0, speed_mps=0.3,
                            yaw_rate_rps=0.4)  # fmt: skip
        write_walk_bag(first, scene, params)
    bags = [first]
    for i in range(1, n):
        p = folder / f"walk_{i:02d}.mcap"
        if not p.exists():
            shutil.copy(first, p)
        bags.append(p)
    return bags


def _noop(item: tuple[str, int]) -> int:
    from semantic_map.fleet.tasks import announce_start

    announce_start(*item)
    return item[1]


def scheduler_overhead_ms(client: Any, n: int) -> float:
    """Wall time per empty task through ``run_tasks`` (submission, start events, results, progress)."""
    from semantic_map.fleet.progress import BatchProgress
    from semantic_map.fleet.runner import new_batch_id, run_tasks

    batch = new_batch_id()
    items = [(batch, i) for i in range(n)]
    start = time.perf_counter()
    with BatchProgress(n, "noop", enabled=False) as bar:
        run_tasks(client, _noop, items, batch=batch, names=[str(i) for i in range(n)], bar=bar,
                  on_result=lambda i, v: v == i, on_error=lambda i, e: None, retries=0)  # fmt: skip
        assert bar.done == n, "every empty task succeeds"
    return 1000.0 * (time.perf_counter() - start) / n


def _burn(n: int) -> int:
    total = 0
    for i in range(n):
        total += i * i
    return total


def parallel_ceiling(n: int = 4_000_000) -> float:
    """What this machine gives two plain processes right now: time of two pure-Python loops one after the
    other in this process over their time in two processes at once (2.0 on two idle cores)."""
    import multiprocessing as mp

    start = time.perf_counter()
    _burn(n)
    _burn(n)
    sequential = time.perf_counter() - start
    with mp.get_context("spawn").Pool(2) as pool:
        pool.map(_burn, [10, 10])  # start both processes first
        start = time.perf_counter()
        pool.map(_burn, [n, n], chunksize=1)
        parallel = time.perf_counter() - start
    return sequential / parallel


def _batch(client: Any, bags: list[Path], out: Path) -> dict[str, float]:
    from semantic_map.fleet import replay_many

    report = replay_many(bags, client, out_dir=out, label_map=LABEL_MAP)
    assert not report.failed, [r.error for r in report.failed]
    assert len({r.map_sha256 for r in report.results}) == 1, "copies of one bag give one map"
    shutil.rmtree(out)
    return {"wall": report.wall_s, "task": sum(r.wall_s or 0.0 for r in report.results),
            "cpu": sum(r.cpu_s or 0.0 for r in report.results)}  # fmt: skip


def run(worker_counts: list[int], bags: list[Path], repeats: int, out_root: Path, noop: int) -> list[dict[str, Any]]:
    """Round-robin: in each round one batch per worker count, then the machine's ceiling, so every
    configuration sees the same background load; medians over the rounds."""
    from contextlib import ExitStack

    from semantic_map.fleet import batch_client, replay_many

    with ExitStack() as stack:
        clients, startup = {}, {}
        for w in worker_counts:
            t0 = time.perf_counter()
            clients[w] = stack.enter_context(batch_client(workers=w))
            startup[w] = time.perf_counter() - t0
            replay_many(bags[:w], clients[w], label_map=LABEL_MAP)  # warm-up: imports, model load
        runs: dict[int, list[dict[str, float]]] = {w: [] for w in worker_counts}
        ceilings = []
        for k in range(repeats):
            for w in worker_counts:
                runs[w].append(_batch(clients[w], bags, out_root / f"w{w}_r{k}"))
            ceilings.append(parallel_ceiling())
            print(f"  round {k + 1}: " + ", ".join(f"{w} worker(s) {runs[w][-1]['wall']:.1f} s" for w in worker_counts)
                  + f"; two plain processes {ceilings[-1]:.2f}x; load {os.getloadavg()[0]:.1f}")  # fmt: skip
        most = max(worker_counts)
        overhead_ms = scheduler_overhead_ms(clients[most], noop) if noop else float("nan")
    rows = []
    for w in worker_counts:
        wall = statistics.median(x["wall"] for x in runs[w])
        task_s = statistics.median(x["task"] for x in runs[w])
        cpu_s = statistics.median(x["cpu"] for x in runs[w])
        rows.append({
            "workers": w, "wall_s": wall, "walls": [x["wall"] for x in runs[w]], "bags_per_min": 60 * len(bags) / wall,
            "task_s": task_s, "cpu_s": cpu_s, "cpu_share": cpu_s / (w * wall),
            "idle_per_bag_s": (w * wall - task_s) / len(bags), "startup_s": startup[w],
            "noop_ms": overhead_ms if w == most else float("nan"), "ceiling": statistics.median(ceilings),
            "ceilings": ceilings,
            "speedups": [runs[1][k]["wall"] / runs[w][k]["wall"] for k in range(repeats)] if 1 in runs else [],
        })  # fmt: skip
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bags", type=int, default=12, help="bags per batch (default 12)")
    ap.add_argument("--repeats", type=int, default=3, help="rounds: timed batches per worker count (default 3)")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="worker counts (default 1 2)")
    ap.add_argument("--noop", type=int, default=200, help="empty tasks for the overhead figure (0: skip)")
    ap.add_argument("--keep", type=Path, metavar="DIR", help="write (or reuse) the bags here")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench_fleet_") as tmp:
        folder = args.keep if args.keep is not None else Path(tmp) / "bags"
        t = time.perf_counter()
        bags = make_bags(folder, args.bags)
        size_mb = bags[0].stat().st_size / 1e6
        print(f"{len(bags)} bags of {size_mb:.1f} MB in {folder} ({time.perf_counter() - t:.1f} s to write)")
        print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}; CPUs: {os.cpu_count()}")
        rows = run(sorted(set(args.workers)), bags, args.repeats, Path(tmp) / "out", args.noop)
        for row in rows:
            print(f"workers {row['workers']}: {row['bags_per_min']:6.1f} bags/min (batch wall {row['wall_s']:.2f} s, "
                  f"median of {', '.join(f'{x:.2f}' for x in row['walls'])}); replay wall {row['task_s']:.1f} s, "
                  f"CPU {row['cpu_s']:.1f} s ({100 * row['cpu_share']:.0f} % of the worker slots); idle per bag "
                  f"{1000 * row['idle_per_bag_s']:.0f} ms; cluster start {row['startup_s']:.1f} s")  # fmt: skip
        print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        one = next((r for r in rows if r["workers"] == 1), None)
        most = rows[-1]
        if one is not None and most is not one:
            speedup = most["bags_per_min"] / one["bags_per_min"]
            print(f"speed-up {most['workers']} workers / 1: {speedup:.2f} (target >= 1.7; per round "
                  f"{', '.join(f'{x:.2f}' for x in most['speedups'])}); two plain processes got "
                  f"{most['ceiling']:.2f}x meanwhile, so the fleet reached {100 * speedup / most['ceiling']:.0f} % "
                  "of what the machine gave")  # fmt: skip
            quiet = [x for x, c in zip(most["speedups"], most["ceilings"], strict=True) if c >= QUIET_CEILING]
            if quiet:
                print(f"speed-up in the {len(quiet)} quiet round(s) (two plain processes >= {QUIET_CEILING}x): "
                      f"median {statistics.median(quiet):.2f} ({', '.join(f'{x:.2f}' for x in quiet)})")  # fmt: skip
            else:
                print(f"no quiet round (two plain processes >= {QUIET_CEILING}x): the machine was busy throughout")
        if args.noop:
            print(f"scheduler overhead: {most['noop_ms']:.1f} ms per empty task ({args.noop} tasks on "
                  f"{most['workers']} workers)")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
