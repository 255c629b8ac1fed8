"""Benchmark of the MuJoCo apartment: rendered frames per second and the real-time factor.

    .venv/bin/python tools/bench_sim.py [--seed 0] [--frames 120] [--small]

Prints medians over ``--frames`` frames taken at evenly spaced times of the exploration route:

- render: one depth + segmentation render at 640x480 (CPU, EGL), after moving the robot and updating
  MuJoCo's kinematics (the target is >= 10 frames/s);
- render + detect: plus the detector (back-projection, noise, confusions);
- whole recording: ``record_run`` writing an mcap bag with those frames (TF at 30 Hz, detections) — its
  frames/s over the camera rate (4 Hz) is the real-time factor: simulated seconds per wall second.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--small", action="store_true", help="a small apartment")
    args = parser.parse_args(argv)

    import numpy as np

    from semantic_map.sim.apartment import RecordParams, generate_apartment, small_apartment
    from semantic_map.sim.apartment.camera import RgbdCamera
    from semantic_map.sim.apartment.path import plan_route
    from semantic_map.sim.apartment.record import record_run
    from semantic_map.sim.apartment.sensing import Detector
    from semantic_map.sim.apartment.world import ApartmentWorld

    t0 = time.perf_counter()
    apartment = generate_apartment(args.seed, small_apartment() if args.small else None)
    route = plan_route(apartment)
    world = ApartmentWorld(apartment)
    build_s = time.perf_counter() - t0
    traj = route.trajectory
    times = np.linspace(0.0, traj.duration_s, args.frames)
    detector = Detector(world.targets, seed=args.seed, doors={world.n_objects + d.id: d for d in apartment.doors})
    render_ms: list[float] = []
    detect_ms: list[float] = []
    with RgbdCamera(world) as cam:
        for k, t in enumerate(times):
            x, y, yaw = traj.at(float(t))
            a = time.perf_counter()
            world.set_pose(x, y, yaw)
            world.open_doors_near(x, y, world.drive.door_open_radius_m)
            world.forward()
            frame = cam.render()
            b = time.perf_counter()
            detector.detect(frame)
            c = time.perf_counter()
            if k >= 3:  # warm-up
                render_ms.append(1e3 * (b - a))
                detect_ms.append(1e3 * (c - a))
        rgb_ms = []
        for _ in range(5):
            a = time.perf_counter()
            cam.render_rgb()
            rgb_ms.append(1e3 * (time.perf_counter() - a))
    rp = RecordParams()
    with tempfile.TemporaryDirectory() as tmp:
        a = time.perf_counter()
        rec = record_run(Path(tmp) / "bench.mcap", apartment, route, frames=args.frames)
        record_s = time.perf_counter() - a
    r_med, d_med = statistics.median(render_ms), statistics.median(detect_ms)
    fps_record = rec.frames / record_s
    print(f"apartment seed {args.seed}: {len(apartment.objects)} objects, {world.model.ngeom} geoms, "
          f"built (layout + route + MJCF compile) in {build_s:.2f} s; route {traj.length_m:.0f} m, "
          f"{traj.duration_s:.0f} s")  # fmt: skip
    print(f"render depth + segmentation 640x480: median {r_med:.1f} ms -> {1e3 / r_med:.1f} frames/s "
          f"(target >= 10; p90 {np.percentile(render_ms, 90):.1f} ms)")  # fmt: skip
    print(f"render + detect:                     median {d_med:.1f} ms -> {1e3 / d_med:.1f} frames/s")
    print(f"RGB render (only on request):        median {statistics.median(rgb_ms):.1f} ms")
    print(f"whole recording ({rec.frames} frames into mcap): {record_s:.1f} s -> {fps_record:.1f} frames/s; "
          f"real-time factor at {rp.camera_hz:g} Hz: {fps_record / rp.camera_hz:.2f} "
          f"(robot seconds per wall second)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
