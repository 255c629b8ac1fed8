"""Benchmark of the tabletop concept web: scene interpretation time over the number of objects, LBP speed.

Scenes of n = 3..30 objects are assembled from the committed dataset's test-scene measurements (object
entity vectors and pair spatial vectors drawn with a seed), interpreted with the model trained on the
dataset. Without a dataset, synthetic unaries and a web from random labels are used (flagged in the output).

Targets (issue 6): <= 20 ms for 6 objects and <= 1 s for 30 objects (full interpretation: unaries, graph
construction, loopy BP to convergence, decoding).

    .venv/bin/python tools/bench_web.py [--repeats 7] [--sizes 3,6,10,20,30] [--seed 0]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web import (
    AXES,
    ConceptWeb,
    HybridMRF,
    SceneEvidence,
    SceneUnaries,
    TabletopWebModel,
    TrainingFormation,
    TrainingObject,
    read_interpretation,
)


def real_evidence(ds: Any, n: int, rng: np.random.Generator) -> SceneEvidence:
    objs = [o for s in ds.scenes for o in s.objects]
    pairs = [p for s in ds.scenes for p in s.pairs]
    pick = rng.integers(0, len(objs), size=n)
    entity = np.stack([objs[k].entity for k in pick])
    d = load_tabletop_vocabulary().spatial_length
    pf = np.zeros((n, n, d))
    for i in range(n):
        for j in range(i + 1, n):
            p = pairs[int(rng.integers(0, len(pairs)))]
            pf[i, j], pf[j, i] = p.features, p.features_reversed
    return SceneEvidence(tuple(range(n)), entity, pf)


def synthetic(n: int, rng: np.random.Generator) -> SceneUnaries:
    voc = load_tabletop_vocabulary()
    rel = {axis: np.log(rng.dirichlet(np.ones(3), size=(n, n))) for axis in AXES}
    return SceneUnaries(
        tuple(range(n)),
        np.log(rng.dirichlet(np.ones(len(voc.nouns)), size=n)),
        np.log(rng.dirichlet(np.ones(2), size=(n, len(voc.adjective_pairs)))),
        rel,
    )


def synthetic_web(rng: np.random.Generator) -> ConceptWeb:
    voc = load_tabletop_vocabulary()
    objects = [
        TrainingObject(str(rng.choice(voc.nouns)), tuple(str(p[int(rng.integers(0, 2))]) for p in voc.adjective_pairs))
        for _ in range(45)
    ]
    forms = [
        TrainingFormation(
            str(rng.choice(voc.nouns)), str(rng.choice(voc.spatial_relations)), str(rng.choice(voc.nouns))
        )
        for _ in range(600)
    ]
    return ConceptWeb().fit(objects, forms)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--sizes", default="3,4,5,6,8,10,15,20,25,30")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--data", type=Path, help="dataset folder (default: datasets/tabletop)")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    sizes = [int(s) for s in args.sizes.split(",")]
    try:
        from semantic_map.tabletop_data import load_tabletop_dataset

        ds = load_tabletop_dataset(args.data)
        model: TabletopWebModel | None = TabletopWebModel.from_dataset(ds)
        source = "dataset measurements, trained model"
    except (FileNotFoundError, OSError):
        ds, model = None, None
        source = "SYNTHETIC unaries and web (no dataset found)"
    mrf = model.mrf if model is not None else HybridMRF()
    web = model.web if model is not None else synthetic_web(rng)
    print(f"concept-web benchmark ({source}); median of {args.repeats} runs")
    print(
        f"{'objects':>7} {'vars':>6} {'factors':>7} {'iters':>5} {'conv':>5} {'unary ms':>9} {'build ms':>9} "
        f"{'lbp ms':>8} {'total ms':>9} {'msg upd/s':>11}"
    )
    results = {}
    for n in sizes:
        totals, lbps, unas, builds, upd, iters, conv = [], [], [], [], [], [], []
        for _ in range(args.repeats):
            ev = real_evidence(ds, n, rng) if ds is not None else None
            t0 = time.perf_counter()
            u = model.detectors.unaries(ev) if model is not None and ev is not None else synthetic(n, rng)
            t1 = time.perf_counter()
            sg = mrf.build(u, web)
            t2 = time.perf_counter()
            res = mrf.run(sg)
            t3 = time.perf_counter()
            read_interpretation(sg, res)
            t4 = time.perf_counter()
            unas.append(t1 - t0)
            builds.append(t2 - t1)
            lbps.append(t3 - t2)
            totals.append(t4 - t0)
            upd.append(res.message_updates / max(t3 - t2, 1e-9))
            iters.append(res.iterations)
            conv.append(res.converged)
        med = statistics.median
        results[n] = med(totals)
        g = sg.graph
        print(
            f"{n:7d} {g.n_variables:6d} {sum(gr.n_factors for gr in g.groups):7d} {med(iters):5.0f} "
            f"{sum(conv):2d}/{len(conv):<2d} {1e3 * med(unas):9.2f} {1e3 * med(builds):9.2f} {1e3 * med(lbps):8.2f} "
            f"{1e3 * med(totals):9.2f} {med(upd):11.3g}"
        )
    for n, target in ((6, 0.020), (30, 1.0)):
        if n in results:
            print(
                f"target {n} objects: {1e3 * results[n]:.1f} ms vs {1e3 * target:.0f} ms "
                f"(ratio {results[n] / target:.2f}; {'met' if results[n] <= target else 'MISSED'})"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
