"""Benchmarks of the tabletop world (targets: features of one object from one depth frame <= 50 ms; the whole
dataset <= 10 minutes on 2 cores).

    .venv/bin/python tools/bench_tabletop.py            # perception and per-task timings
    .venv/bin/python tools/bench_tabletop.py --full     # also regenerate the whole dataset (workers=2) into a temp dir
    .venv/bin/python tools/bench_tabletop.py --robot 101 102 103   # robot-regime scenes with and without the cuts

For ``--robot`` set ``OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1``: the normals (open3d) and the fits run on threads,
and on a shared machine their CPU time then varies with the other jobs by more than the cuts cost.

Prints medians; nothing here is a test.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections.abc import Callable

import numpy as np

from semantic_map.perception.visual import perceive_frame
from semantic_map.sim.tabletop.camera import DepthCamera, DepthFrame
from semantic_map.sim.tabletop.dataset import DatasetSpec, generate_dataset
from semantic_map.sim.tabletop.formations import run_formation_attempt
from semantic_map.sim.tabletop.generate import canonical_scenes
from semantic_map.sim.tabletop.objects import build_catalogue
from semantic_map.sim.tabletop.trials import TrialConfig, home_placement, measure_object
from semantic_map.sim.tabletop.world import TabletopWorld
from semantic_map.vocabulary import load_tabletop_vocabulary

CPU_MS: list[float] = []  # process CPU time of the last _median_ms call (all threads), for loaded machines


def _median_ms(fn: Callable[[], object], repeats: int) -> float:
    """Median wall time (ms); the median process CPU time goes to CPU_MS (other jobs inflate wall time)."""
    fn()  # warm up
    times, cpu = [], []
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        fn()
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    CPU_MS.append(1000 * statistics.median(cpu))
    return 1000 * statistics.median(times)


def bench_perception(repeats: int) -> None:
    cfg = TrialConfig()
    cat = build_catalogue(0)
    print("features of one object from one depth frame (depth -> points -> plane -> DBSCAN -> normals -> 66)")
    all_ms: list[float] = []
    all_cpu: list[float] = []
    render_ms = 0.0
    for noun in load_tabletop_vocabulary().nouns:
        per: list[float] = []
        per_cpu: list[float] = []
        for spec in [s for s in cat if s.noun == noun][:3]:
            world = TabletopWorld([home_placement(spec, cfg)], cfg.world)
            world.settle(0.3)
            with DepthCamera(world, cfg.noise) as cam:
                frame = cam.render(np.random.default_rng(0))

                def render(cam: DepthCamera = cam) -> object:
                    return cam.render(np.random.default_rng(0))

                render_ms = _median_ms(render, repeats)

            def features(f: DepthFrame = frame) -> object:
                return perceive_frame(f.depth_m, f.intrinsics, f.T_robot_from_optical, None, cfg.perception)

            ms = _median_ms(features, repeats)
            per.append(ms)
            per_cpu.append(CPU_MS[-1])
        all_ms += per
        all_cpu += per_cpu
        print(
            f"  {noun:9s} wall median {statistics.median(per):6.1f} ms (max {max(per):6.1f})   "
            f"cpu median {statistics.median(per_cpu):6.1f} ms (max {max(per_cpu):6.1f})"
        )
    print(
        f"  all       wall median {statistics.median(all_ms):6.1f} ms (max {max(all_ms):6.1f})   "
        f"cpu median {statistics.median(all_cpu):6.1f} ms (max {max(all_cpu):6.1f});  target <= 50 ms -> "
        f"ratio of the median {statistics.median(all_ms) / 50:.2f}, of the worst {max(all_ms) / 50:.2f}"
    )
    print(f"  render (depth + segmentation, 640x480): median {render_ms:.1f} ms")


def bench_tasks() -> None:
    cat = build_catalogue(0)
    train = [s for s in cat if s.split == "train"]
    measure_object(cat[0], 0)  # warm up
    t = time.perf_counter()
    for s in cat[:6]:
        measure_object(s, 0)
    print(f"object trials (look, grasp, shake, 13 behaviours): {(time.perf_counter() - t) / 6:.2f} s per object")
    t = time.perf_counter()
    n = 0
    for rel in load_tabletop_vocabulary().spatial_relations:
        for j in range(4):
            run_formation_attempt(rel, j, train, 0)
            n += 1
    print(f"formation attempt (place, settle, judge, photograph if kept): {(time.perf_counter() - t) / n:.2f} s")
    t = time.perf_counter()
    scenes, queries = canonical_scenes(0)
    print(f"canonical scenes: {time.perf_counter() - t:.1f} s for {len(scenes)} scenes, {len(queries)} queries")


def bench_full(workers: int) -> None:
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        m = generate_dataset(DatasetSpec(seed=0), d, workers=workers, progress=True)
        s = time.perf_counter() - t
    c = m["counts"]
    print(
        f"whole dataset (workers={workers}): {s:.1f} s (target <= 600 s -> ratio {s / 600:.2f}); "
        f"{c['objects']} objects, {c['formations']['kept']} formations of {c['formations']['attempts']} attempts, "
        f"{c['scenes']} scenes, {c['queries']} queries"
    )


def bench_robot(seeds: list[int]) -> None:
    """One robot-regime scene per seed (layout, physics, render, perception, interaction), with the segmentation's
    steps added one by one (the rim cut, then the plate cut, last), and the cylinder cut with its later rules
    switched off (the ledge; the small-ball allowance, extra places and tube guard; the cylinder cut's handle lift,
    lean allowance, facing walls and bend test); median seconds per scene, median segmentation CPU per frame
    (``perceive_frame``, every layout tried), and the ratios to DBSCAN with the stack and concave splits and the
    join, all in one run."""
    from dataclasses import replace

    from semantic_map.sim.tabletop import robot_scenes
    from semantic_map.sim.tabletop.robot_scenes import generate_robot_scenes, robot_regime

    full = robot_regime()
    assert full.stacks is not None and full.spheres is not None and full.cylinders is not None
    before = replace(
        full,
        rims=None,
        plates=None,
        seams=None,
        stacks=replace(full.stacks, ledge_tilt_rad=None),
        spheres=replace(full.spheres, normal_patch_m=0.0, places=0, rod_axis_step_deg=0.0),
        cylinders=replace(
            full.cylinders,
            min_radius_m=0.009,
            normal_patch_m=0.0,
            skip_facing_walls=False,
            min_bend_share=0.0,
            handle_lift_m=0.0,
        ),
    )
    variants = [
        (
            "stack + concave split + join",
            replace(full, spheres=None, cylinders=None, rims=None, plates=None, seams=None),
        ),
        ("+ ball cut", replace(full, cylinders=None, rims=None, plates=None, seams=None)),
        ("+ cylinder cut, later rules off", before),
        ("+ cylinder cut", replace(full, rims=None, plates=None, seams=None)),
        ("+ rim cut", replace(full, plates=None, seams=None)),
        ("+ plate cut", replace(full, seams=None)),
        ("+ seam cut (default)", full),
    ]
    segmenting: list[float] = []
    perceive = robot_scenes.perceive_frame

    def timed(*args: object, **kwargs: object) -> object:
        t = time.process_time()
        out = perceive(*args, **kwargs)  # type: ignore[arg-type]
        segmenting.append(time.process_time() - t)
        return out

    print(f"robot-regime scene generation, one scene per seed of {seeds} (median of the seeds)")
    # seed by seed, every variant in turn: a shared machine's load drifts, and the variants of one seed are then
    # measured within seconds of one another
    wall: dict[str, list[float]] = {name: [] for name, _ in variants}
    cpu: dict[str, list[float]] = {name: [] for name, _ in variants}
    seg: dict[str, list[float]] = {name: [] for name, _ in variants}
    robot_scenes.perceive_frame = timed  # type: ignore[assignment]
    try:
        for seed in seeds:
            for name, regime in variants:
                segmenting.clear()
                t, c = time.perf_counter(), time.process_time()
                generate_robot_scenes(seed, 1, queries_per_scene=0, regime=regime)
                wall[name].append(time.perf_counter() - t)
                cpu[name].append(time.process_time() - c)
                seg[name] += segmenting
        base, seg_base = statistics.median(cpu[variants[0][0]]), statistics.median(seg[variants[0][0]])
        for name, _ in variants:
            w, c_med, s_med = statistics.median(wall[name]), statistics.median(cpu[name]), statistics.median(seg[name])
            print(
                f"  {name:34s} {w:6.2f} s wall  {c_med:6.2f} s CPU  CPU ratio {c_med / base:.2f}   "
                f"segmentation {s_med:5.3f} s CPU per frame ({len(seg[name])} frames)  ratio {s_med / seg_base:.2f}"
            )
    finally:
        robot_scenes.perceive_frame = perceive


def _load() -> str:
    try:
        with open("/proc/loadavg", encoding="ascii") as f:
            return f.read().split()[0]
    except OSError:
        return "?"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--full", action="store_true", help="also time the whole dataset generation")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--robot", type=int, nargs="+", metavar="SEED", help="only time robot-regime scenes of these seeds")
    a = p.parse_args()
    print(f"load average at start: {_load()} (wall times grow with other jobs; CPU times much less)")
    if a.robot:
        bench_robot(a.robot)
        return 0
    bench_perception(a.repeats)
    bench_tasks()
    if a.full:
        bench_full(a.workers)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
