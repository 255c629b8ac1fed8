"""Benchmark of ``semantic_map.ros.replay``: wall time against rosbags' own read + deserialise of the same
bag, and peak memory for two bag lengths.

    .venv/bin/python tools/bench_replay.py [--lengths 60 240] [--repeats 3] [--form mcap] [--keep DIR]
                                           [--detections 3d|2d]

Each bag: detections at 30 Hz with 20 objects a frame, TF at 100 Hz (``odom -> base_link``) and 20 Hz
(``map -> odom``) and a static camera chain. With ``--detections 3d`` (the default) the detections are
``vision_msgs/Detection3DArray`` and a ``sensor_msgs/PointCloud2`` topic (10 Hz, 20 000 points of 16 bytes)
lies beside them; the robot drives back and forth along a row of 120 objects and sees the 20 nearest each
frame. With ``--detections 2d`` they are ``vision_msgs/Detection2DArray`` with a 640x480 ``16UC1`` depth
image (about 18 MB of bag a second) and its ``sensor_msgs/CameraInfo``, all three at 30 Hz: four rows of
objects along the path (beyond both of its ends, so the camera always faces some), and each frame the 20
nearest whose centres project into the image and that are at most 15 % hidden by nearer ones, painted
into the depth image (over a wall 5 m away) as 0.3 m squares sloping from 0.15 m in front of their centre
(bottom rows) to 0.15 m behind it (top rows). (The replay takes a box's depth at the 20th percentile of its
pixels, right while nearer objects cover under a fifth of it; with up to a third hidden, the boxes hidden 20-33 %
took their occluder's depth and each started a map object: 400 map objects for 130 objects seen in 10 s.)

Reported per length (medians over ``--repeats`` interleaved runs, each in a fresh process so peak RSS is
its own; wall time, and CPU time, which a busy machine disturbs less):
- ``raw``: AnyReader over every message, deserialising each (what any replay must at least pay);
- ``replay``: ``semantic_map.ros.replay`` of the same bag (TF buffer, wait queue, SemanticMap);
- ``ratio`` = replay / raw (target <= 1.5 for 3D, <= 2 for 2D + depth), and the peak RSS of each (target:
  independent of length).

Peak RSS is measured with glibc's mmap threshold fixed at 128 KiB (``--mmap-threshold``): with the sliding
default, buffers of a few MB (mcap chunks) freed and reallocated fragment the heap, and RSS creeps up with
bag length by the same amount for rosbags' own reader as for the replay — allocator noise, not data kept.
The ROS 1 reader of rosbags holds an index entry per message (about 0.1 kB), so its RSS does grow with the
number of messages; mcap and sqlite3 read in bounded memory.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROW = 120  # objects on the row
SEEN = 20  # objects detected per frame
LABELS = ("desk", "office_chair", "monitor", "keyboard", "mouse", "bookcase", "cupboard", "stove", "sink",
          "kettle", "dining_table", "chair", "fridge", "plate", "bottle", "mug", "trash_can", "pot_plant")  # fmt: skip


WIDTH, HEIGHT, FX = 640, 480, 320.0  # the 2D bag's depth camera (pixels): 90 degrees across
WALL_M = 5.0  # depth of the 2D bag's background
MAX_HIDDEN = 0.15  # the share of a box nearer objects may hide for it to be detected (under a fifth)


def _objects_2d(rng: np.random.Generator, span_m: float) -> np.ndarray:
    """The 2D bag's objects (map frame): four rows along the path, 5 m past both of its ends."""
    xs = np.arange(-5.0, span_m + 5.0 + 1e-9, 0.5)
    pts = [np.column_stack([xs, np.full(len(xs), y), rng.uniform(0.3, 1.5, len(xs))]) for y in (-0.9, -0.3, 0.3, 0.9)]
    return np.concatenate(pts)


def _frame_2d(p_opt: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(indices of the boxes' objects, boxes (N, 4) centre u, v, width, height in pixels, depth image m).

    Nearest first, an object is detected when its centre projects into the image and at most ``MAX_HIDDEN``
    of its box is hidden behind the nearer ones already detected (a detector misses what it cannot see)."""
    z = p_opt[:, 2]
    front = z > 0.4
    u = np.where(front, FX * p_opt[:, 0] / np.maximum(z, 1e-3) + (WIDTH / 2 - 0.5), -1.0)
    v = np.where(front, FX * p_opt[:, 1] / np.maximum(z, 1e-3) + (HEIGHT / 2 - 0.5), -1.0)
    cand = np.flatnonzero(front & (u >= 0) & (u <= WIDTH - 1) & (v >= 0) & (v <= HEIGHT - 1))
    cand = cand[np.argsort(z[cand], kind="stable")]
    depth = np.full((HEIGHT, WIDTH), WALL_M)
    taken = np.zeros((HEIGHT, WIDTH), dtype=bool)
    seen: list[int] = []
    rows: list[tuple[float, float, float, float]] = []
    for i in cand:
        side = FX * 0.3 / z[i]
        uc, vc = u[i] + rng.normal(0, 1.0), v[i] + rng.normal(0, 1.0)
        u0, u1 = max(int(uc - side / 2), 0), min(int(uc + side / 2) + 1, WIDTH)
        v0, v1 = max(int(vc - side / 2), 0), min(int(vc + side / 2) + 1, HEIGHT)
        region = taken[v0:v1, u0:u1]
        if region.size == 0 or region.mean() > MAX_HIDDEN:
            continue
        # a 0.3 m object's visible surface: its front edge (bottom rows) to its back (top rows)
        surface = z[i] + np.linspace(-0.15, 0.15, v1 - v0)[::-1, None]
        depth[v0:v1, u0:u1] = np.where(region, depth[v0:v1, u0:u1], surface)
        region[:] = True
        seen.append(int(i))
        rows.append((uc, vc, side, side))
        if len(seen) == SEEN:
            break
    return np.array(seen, dtype=int), np.array(rows).reshape(-1, 4), depth


def make_bag(path: Path, length_s: float, seed: int = 0, detections: str = "3d") -> int:
    """Write the benchmark bag (``detections``: ``"3d"`` or ``"2d"``, see the module doc); returns its
    message count."""
    from semantic_map.ros.depth import CameraIntrinsics
    from semantic_map.ros.label_map import vocabulary_ids
    from semantic_map.ros.msgdefs import (
        CAMERA_INFO,
        DETECTION2D_ARRAY,
        DETECTION3D_ARRAY,
        IMAGE,
        POINTCLOUD2,
        TF_MESSAGE,
    )
    from semantic_map.ros.msgs2d import DepthEncoding, camera_info_msg, depth_msg, detection2d_array_msg
    from semantic_map.ros.msgs3d import detection3d_msg
    from semantic_map.ros.writer import BagWriter, make_header, make_message, make_tf_message, make_transform
    from semantic_map.sim.mobile_base import planar_transform
    from semantic_map.sim.walk import CameraModel, WalkParams, camera_transform, odom_drift
    from semantic_map.sim.walk.bag import _pointcloud

    rng = np.random.default_rng(seed)
    ids = vocabulary_ids()
    objects = np.column_stack([np.arange(ROW) * 0.5, np.full(ROW, 1.5), rng.uniform(0.3, 1.5, ROW)])
    span = (ROW - 1) * 0.5
    if detections == "2d":
        objects = _objects_2d(rng, span)
    labels = [LABELS[i % len(LABELS)] for i in range(len(objects))]
    cam = CameraIntrinsics(WIDTH, HEIGHT, FX, FX, WIDTH / 2 - 0.5, HEIGHT / 2 - 0.5)
    wp = WalkParams(seed=seed)
    T_base_link, T_link_opt = camera_transform(CameraModel())
    T_base_opt = T_base_link.compose(T_link_opt)
    t0 = 1_700_000_000 * 10**9
    events: list[tuple[int, int, int]] = []
    rates = ((0, 100.0, 500_000), (1, 20.0, 2_000_000), (2, 30.0, 40_000_000), (3, 10.0, 30_000_000))
    for kind, hz, lat in rates if detections == "3d" else rates[:3]:
        for k in range(int(length_s * hz) + 1):
            stamp = t0 + round(k * 1e9 / hz)
            events.append((stamp + lat + kind, kind, stamp))
    events.sort()
    speed = 1.0  # m/s: the whole row is seen in the first minute, so the map stops growing
    n = 0
    with BagWriter(path) as w:
        st = w.store
        c_static = w.add_topic("/tf_static", TF_MESSAGE, latched=True)
        c_tf = w.add_topic("/tf", TF_MESSAGE)
        if detections == "3d":
            c_det = w.add_topic("/detections", DETECTION3D_ARRAY)
            c_pc = w.add_topic("/camera/depth/points", POINTCLOUD2)
        else:
            c_det = w.add_topic("/detections", DETECTION2D_ARRAY)
            c_depth = w.add_topic("/camera/depth/image_raw", IMAGE)
            c_info = w.add_topic("/camera/depth/camera_info", CAMERA_INFO)
        static = [make_transform(st, "base_link", "camera_link", t0, T_base_link),
                  make_transform(st, "camera_link", "camera_optical_frame", t0, T_link_opt)]  # fmt: skip
        w.write(c_static, t0 - 1_000_000, make_tf_message(st, static))
        for log_ns, kind, stamp in events:
            t = (stamp - t0) / 1e9
            phase = (t * speed) % (2 * span)
            x = phase if phase <= span else 2 * span - phase
            yaw = 0.0 if phase <= span else math.pi
            T_map_base = planar_transform(x, 0.0, yaw)
            T_map_odom = odom_drift(t, wp)
            if kind == 0:
                tr = make_transform(st, "odom", "base_link", stamp, T_map_odom.inverse().compose(T_map_base))
                w.write(c_tf, log_ns, make_tf_message(st, [tr]))
            elif kind == 1:
                tr = make_transform(st, "map", "odom", stamp, T_map_odom)
                w.write(c_tf, log_ns, make_tf_message(st, [tr]))
            elif kind == 2 and detections == "2d":
                p_all = T_map_base.compose(T_base_opt).inverse().apply(objects)
                seen, boxes, depth = _frame_2d(p_all, rng)
                frame = "camera_optical_frame"
                w.write(c_depth, log_ns - 2000, depth_msg(st, stamp, frame, depth, DepthEncoding.MM16))
                w.write(c_info, log_ns - 1000, camera_info_msg(st, stamp, frame, cam))
                rows: list[tuple[str | int, float, float, float, float, float]] = [
                    (ids[labels[i]] if w.ros_version == 1 else labels[i], 0.9, float(b[0]), float(b[1]), float(b[2]),
                     float(b[3])) for i, b in zip(seen, boxes, strict=True)]  # fmt: skip
                w.write(c_det, log_ns, detection2d_array_msg(st, stamp, frame, rows))
                n += 2
            elif kind == 2:
                T_map_opt = T_map_base.compose(T_base_opt)
                near = np.argsort(np.abs(objects[:, 0] - x), kind="stable")[:SEEN]
                p_opt = T_map_opt.inverse().apply(objects[near]) + rng.normal(0, 0.02, (SEEN, 3))
                cids = [ids[labels[i]] if w.ros_version == 1 else labels[i] for i in near]
                dets = [detection3d_msg(st, stamp, "camera_optical_frame", c, 0.9, p, (0.3, 0.3, 0.3))
                        for c, p in zip(cids, p_opt, strict=True)]  # fmt: skip
                arr = make_message(st, DETECTION3D_ARRAY, header=make_header(st, stamp, "camera_optical_frame"),
                                   detections=dets)  # fmt: skip
                w.write(c_det, log_ns, arr)
            else:
                w.write(c_pc, log_ns, _pointcloud(st, stamp, "camera_optical_frame", 20_000, rng))
            n += 1
    return n + 1


def _models_arg() -> str | None:
    """The shipped models if present, else a model file trained from datasets/places into a temp file."""
    from semantic_map.concepts.bundle import shipped_models_path

    if shipped_models_path().is_file():
        return None
    from semantic_map.concepts import train_model_set
    from semantic_map.places_dataset import load_places

    out = Path(tempfile.gettempdir()) / "bench_replay_models.json"
    if not out.is_file():
        root = Path(__file__).resolve().parents[1] / "datasets" / "places"
        train_model_set(load_places(root)).save(out)
    return str(out)


def child(mode: str, bag: str, models: str | None) -> dict[str, Any]:
    """Run one measurement in this process; returns seconds and peak RSS (MiB)."""
    import resource

    def cpu_now() -> float:
        u = resource.getrusage(resource.RUSAGE_SELF)
        return float(u.ru_utime + u.ru_stime)

    if mode == "raw":
        from rosbags.highlevel import AnyReader

        from semantic_map.ros.msgdefs import shipped_typestore

        cpu0 = cpu_now()
        t = time.perf_counter()
        n = 0
        with AnyReader([Path(bag)], default_typestore=shipped_typestore(2)) as reader:
            for conn, _t, raw in reader.messages():
                reader.deserialize(raw, conn.msgtype)
                n += 1
        secs = time.perf_counter() - t
        extra: dict[str, Any] = {"messages": n}
    else:
        from semantic_map.ros import ReplayStats, replay

        st = ReplayStats()
        cpu0 = cpu_now()
        t = time.perf_counter()
        smap = replay(bag, models=models, stats=st, label_map="vocabulary")
        secs = time.perf_counter() - t
        extra = {"objects": len(smap.objects), "used": st.detections_used, "dropped": st.dropped_total}
    usage = resource.getrusage(resource.RUSAGE_SELF)
    cpu = usage.ru_utime + usage.ru_stime - cpu0
    return {"seconds": secs, "cpu_s": cpu, "rss_mib": usage.ru_maxrss / 1024.0, **extra}


def measure(mode: str, bag: Path, models: str | None, mmap_threshold: int) -> dict[str, Any]:
    cmd = [sys.executable, __file__, "--child", mode, str(bag), "--models", models or ""]
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    if mmap_threshold > 0:
        env["MALLOC_MMAP_THRESHOLD_"] = str(mmap_threshold)
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, env=env)
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lengths", type=float, nargs="+", default=[60.0, 240.0], help="bag lengths (s)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--form", default="mcap", choices=["mcap", "bag", "db3"], help="bag form")
    ap.add_argument("--detections", default="3d", choices=["3d", "2d"],
                    help="3d: Detection3DArray + PointCloud2; 2d: Detection2DArray + 640x480 16UC1 depth "
                         "+ CameraInfo")  # fmt: skip
    ap.add_argument("--keep", help="write the bags into this folder (kept) instead of a temporary one")
    ap.add_argument("--mmap-threshold", type=int, default=131072,
                    help="glibc MALLOC_MMAP_THRESHOLD_ of the measured processes (0: glibc's sliding default, under "
                         "which freed MB-sized chunk buffers fragment the heap and RSS creeps up with bag length "
                         "for rosbags' own reader as much as for the replay)")  # fmt: skip
    ap.add_argument("--child", nargs=2, metavar=("MODE", "BAG"), help=argparse.SUPPRESS)
    ap.add_argument("--models", default="", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(args.child[0], args.child[1], args.models or None)))
        return 0
    models = _models_arg()
    folder = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="bench_replay_"))
    folder.mkdir(parents=True, exist_ok=True)
    rows = []
    for length in args.lengths:
        bag = folder / f"bench_{'2d_' if args.detections == '2d' else ''}{int(length)}s.{args.form}"
        if not bag.exists():
            t = time.perf_counter()
            n = make_bag(bag, length, detections=args.detections)
            size = bag.stat().st_size / 2**20
            print(f"wrote {bag} ({n} messages, {size:.0f} MiB) in {time.perf_counter() - t:.0f} s", flush=True)
        raw, rep = [], []
        for _ in range(args.repeats):  # interleaved, so both see the same machine load
            raw.append(measure("raw", bag, models, args.mmap_threshold))
            rep.append(measure("replay", bag, models, args.mmap_threshold))
        r_s = statistics.median(x["seconds"] for x in raw)
        p_s = statistics.median(x["seconds"] for x in rep)
        r_cpu = statistics.median(x["cpu_s"] for x in raw)
        p_cpu = statistics.median(x["cpu_s"] for x in rep)
        row = {"length_s": length, "size_mib": bag.stat().st_size / 2**20, "messages": raw[0]["messages"],
               "raw_s": r_s, "replay_s": p_s, "ratio": p_s / r_s, "raw_cpu_s": r_cpu, "replay_cpu_s": p_cpu,
               "cpu_ratio": p_cpu / r_cpu,
               "raw_rss_mib": statistics.median(x["rss_mib"] for x in raw),
               "replay_rss_mib": statistics.median(x["rss_mib"] for x in rep),
               "objects": rep[0]["objects"], "used": rep[0]["used"], "dropped": rep[0]["dropped"]}  # fmt: skip
        rows.append(row)
        target = "1.5" if args.detections == "3d" else "2"
        print(f"{length:6.0f} s bag ({row['size_mib']:.0f} MiB, {row['messages']} msgs): raw read+deserialise "
              f"{r_s:.2f} s, replay {p_s:.2f} s, ratio {row['ratio']:.2f} (target <= {target}; CPU time "
              f"{r_cpu:.2f} s vs {p_cpu:.2f} s, ratio {row['cpu_ratio']:.2f}); peak RSS raw "
              f"{row['raw_rss_mib']:.0f} MiB, replay {row['replay_rss_mib']:.0f} MiB; {row['objects']} objects, "
              f"{row['used']} detections used, {row['dropped']} dropped", flush=True)  # fmt: skip
    if len(rows) >= 2:
        a, b = rows[0], rows[-1]
        print(f"replay peak RSS {a['replay_rss_mib']:.0f} MiB at {a['length_s']:.0f} s vs "
              f"{b['replay_rss_mib']:.0f} MiB at {b['length_s']:.0f} s ({b['length_s'] / a['length_s']:.0f}x longer): "
              f"{b['replay_rss_mib'] / a['replay_rss_mib']:.2f}x")  # fmt: skip
    if not args.keep:
        import shutil

        shutil.rmtree(folder)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
