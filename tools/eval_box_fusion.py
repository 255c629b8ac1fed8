"""Box fusion on a synthetic recording of same-type neighbours: map objects per physical object, position
error — and a sweep of the two box parameters (``box_iou_threshold``, ``box_position_tolerance_m``).

The recording: ``--rows`` rows (shelves, desks, table sides) of 3–8 same-type objects each, the type drawn
from small and mid-size vocabulary objects with their true sizes; neighbours in a row stand a centre
distance drawn from [0.15, 0.4] m apart, always more than their box width (their boxes never overlap).
Each object is seen ``--sightings`` times (Poisson mean) from anywhere, the sightings of all objects
shuffled in time; each sighting's box centre has Gaussian noise ``--noise`` m per axis, each box edge a
uniform ±``--size-jitter`` relative error, and the orientation a yaw error N(0, ``--yaw-deg``) and
roll/pitch errors N(0, yaw/3). Rows cover the yaw of the scene (0–180°). Also the three fixed cases of
the tests: 6 touching chairs (0.5 m boxes, 0.5 m apart), 6 bottles (0.08 m boxes, 0.2 m apart), one
monitor seen from 40 poses.

Per case: map objects / physical objects, the share of physical objects with exactly one map object
(a map object belongs to the physical object of its label nearest to it), and the p90 distance from each
physical object to its nearest map object of the same label.

    PYTHONPATH=. .venv/bin/python tools/eval_box_fusion.py [--seed 0] [--sweep]
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from semantic_map.mapping.fusion import InstanceFuser
from semantic_map.mapping.params import MapParams
from semantic_map.records import Box3D

# true sizes (w, d, h) m of the neighbour types: small things on shelves and tables, and chairs
SIZES_M = {
    "bottle": (0.08, 0.08, 0.25), "mug": (0.1, 0.08, 0.1), "drinking_glass": (0.07, 0.07, 0.12),
    "book": (0.04, 0.2, 0.25), "binder": (0.07, 0.3, 0.32), "plate": (0.25, 0.25, 0.03),
    "pot_plant": (0.2, 0.2, 0.35), "storage_box": (0.3, 0.25, 0.2), "chair": (0.35, 0.45, 0.86),
    "desk_lamp": (0.15, 0.15, 0.45), "vase": (0.12, 0.12, 0.3), "kettle": (0.2, 0.15, 0.25),
}  # fmt: skip


@dataclass(frozen=True)
class Obj:
    label: str
    centre: tuple[float, float, float]
    size: tuple[float, float, float]
    yaw: float


@dataclass(frozen=True)
class Noise:
    position_m: float = 0.03
    size_jitter: float = 0.10
    yaw_deg: float = 5.0


def shelf_scene(rng: np.random.Generator, rows: int) -> list[Obj]:
    """Rows of same-type neighbours 0.15–0.4 m apart (centre to centre), boxes never overlapping."""
    out: list[Obj] = []
    labels = sorted(SIZES_M)
    for r in range(rows):
        label = labels[int(rng.integers(len(labels)))]
        w, d, h = SIZES_M[label]
        yaw = float(rng.uniform(0.0, math.pi))
        ux, uy = math.cos(yaw), math.sin(yaw)
        ox, oy = (r % 10) * 3.0, (r // 10) * 3.0
        z = float(rng.choice([0.0, 0.75, 1.2, 1.6])) + h / 2
        s = ox
        t = 0.0
        n = int(rng.integers(3, 9))
        for _ in range(n):
            out.append(Obj(label, (s + t * ux, oy + t * uy, z), (w, d, h), yaw))
            t += float(rng.uniform(max(0.15, w + 0.005), 0.4)) if w + 0.005 < 0.4 else w + 0.05
    return out


def chairs() -> list[Obj]:
    return [Obj("chair", (0.5 * k, 0.0, 0.43), (0.5, 0.5, 0.86), 0.0) for k in range(6)]


def bottles() -> list[Obj]:
    return [Obj("bottle", (0.2 * k, 0.0, 1.0), (0.08, 0.08, 0.25), 0.0) for k in range(6)]


def monitor() -> list[Obj]:
    return [Obj("monitor", (1.0, 2.0, 0.97), (0.56, 0.2, 0.45), 0.3)]


def sightings(objs: list[Obj], n_mean: float, noise: Noise, rng: np.random.Generator, *, fixed: bool = False
              ) -> list[tuple[int, Box3D]]:  # fmt: skip
    """(object index, noisy box) per sighting, shuffled; ``fixed``: exactly ``n_mean`` sightings each."""
    idx = [i for i in range(len(objs)) for _ in range(int(n_mean) if fixed else max(1, int(rng.poisson(n_mean))))]
    order = rng.permutation(len(idx))
    out = []
    for j in order:
        i = idx[int(j)]
        o = objs[i]
        c = np.asarray(o.centre) + rng.normal(0.0, noise.position_m, 3)
        size = np.asarray(o.size) * (1.0 + rng.uniform(-noise.size_jitter, noise.size_jitter, 3))
        yaw_sd = math.radians(noise.yaw_deg)
        angles = (rng.normal(0, yaw_sd / 3), rng.normal(0, yaw_sd / 3), o.yaw + rng.normal(0, yaw_sd))
        q = Rotation.from_euler("xyz", angles).as_quat()
        if rng.random() < 0.5:  # half the detectors report the box turned by a half turn (the same box)
            q = (Rotation.from_quat(q) * Rotation.from_euler("z", math.pi)).as_quat()
        out.append((i, Box3D(tuple(c), tuple(size), tuple(q))))
    return out


def evaluate(objs: list[Obj], seen: list[tuple[int, Box3D]], params: MapParams) -> dict[str, float]:
    fuser = InstanceFuser(params)
    for k, (i, box) in enumerate(seen):
        x, y, z = box.center_xyz
        fuser.fuse(objs[i].label, x, y, z, 0.9, float(k), None, box)
    tracks = list(fuser.tracks.values())
    by_label: dict[str, list[int]] = {}
    for i, o in enumerate(objs):
        by_label.setdefault(o.label, []).append(i)
    owners = np.zeros(len(objs), dtype=int)
    for t in tracks:
        cand = by_label.get(t.label, [])
        if not cand:
            continue
        d = [math.dist(t.position, objs[i].centre) for i in cand]
        owners[cand[int(np.argmin(d))]] += 1
    errs = []
    for o in objs:
        ds = [math.dist(t.position, o.centre) for t in tracks if t.label == o.label]
        errs.append(min(ds) if ds else math.inf)
    return {
        "physical": float(len(objs)),
        "map": float(len(tracks)),
        "ratio": len(tracks) / len(objs),
        "exactly_one": float(np.mean(owners == 1)),
        "p90_m": float(np.percentile(errs, 90)),
    }


def cases(seed: int, rows: int, n_mean: float, noise: Noise) -> dict[str, tuple[list[Obj], list[tuple[int, Box3D]]]]:
    rng = np.random.default_rng(seed)
    out = {}
    for name, objs, fixed in (("chairs", chairs(), True), ("bottles", bottles(), True), ("monitor", monitor(), True),
                              ("shelves", shelf_scene(rng, rows), False)):  # fmt: skip
        out[name] = (objs, sightings(objs, 40 if fixed else n_mean, noise, rng, fixed=fixed))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--rows", type=int, default=60)
    ap.add_argument("--sightings", type=float, default=30.0)
    ap.add_argument("--noise", type=float, default=0.03, help="position noise per axis (m)")
    ap.add_argument("--size-jitter", type=float, default=0.10)
    ap.add_argument("--yaw-deg", type=float, default=5.0)
    ap.add_argument("--sweep", action="store_true", help="sweep box_iou_threshold x box_position_tolerance_m")
    args = ap.parse_args(argv)
    noise = Noise(args.noise, args.size_jitter, args.yaw_deg)
    cs = cases(args.seed, args.rows, args.sightings, noise)
    print(f"seed {args.seed}; noise {noise}; shelves: {len(cs['shelves'][0])} objects in {args.rows} rows, "
          f"{len(cs['shelves'][1])} sightings")  # fmt: skip
    if args.sweep:
        print("iou_min  tol_m | " + " | ".join(f"{n:>22}" for n in cs) + "   (map/physical, exactly one)")
        for iou in (0.1, 0.15, 0.2, 0.25, 0.3):
            for tol in (0.0, 0.04, 0.06, 0.08, 0.1, 0.12):
                p = MapParams(box_iou_threshold=iou, box_position_tolerance_m=tol)
                res = [evaluate(objs, seen, p) for objs, seen in cs.values()]
                print(f"{iou:7.2f} {tol:6.2f} | " + " | ".join(
                    f"{r['ratio']:6.3f} {r['exactly_one']:6.3f} {r['p90_m']:.3f}" for r in res))  # fmt: skip
        return 0
    p = MapParams()
    print(f"box_iou_threshold {p.box_iou_threshold}, box_position_tolerance_m {p.box_position_tolerance_m}")
    for name, (objs, seen) in cs.items():
        r = evaluate(objs, seen, p)
        print(f"{name:>8}: {int(r['physical'])} physical -> {int(r['map'])} map objects (ratio {r['ratio']:.3f}, "
              f"exactly one {100 * r['exactly_one']:.1f} %), p90 position error {100 * r['p90_m']:.1f} cm")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
