"""Benchmark of the tabletop concept web: scene interpretation time over the number of objects, LBP speed.

Scenes of n = 3..30 objects are assembled from the committed dataset's test-scene measurements (object
entity vectors and pair spatial vectors drawn with a seed), interpreted with the model trained on the
dataset. Without a dataset, synthetic unaries and a web from random labels are used (flagged in the output).

Targets (issue 6): <= 20 ms for 6 objects and <= 1 s for 30 objects (full interpretation: unaries, graph
construction, loopy BP to convergence, decoding).

Then the loopy-BP engine alone on a fixed graph shape — per object a 6-state noun and 5 binary adjectives,
per unordered pair 3 ternary axis variables, the noun-adjective factors and both directed clique factors
(first noun, relation) and (relation, second noun), random tables, exactly 50 sweeps — against the targets
of issue 15 (<= 6 ms for 6 objects, <= 140 ms for 30: within 2x of PGMax 0.6.1 jitted, 2.7 / 69 ms measured
on that graph). ``--reference`` also times the engine before the state-major rewrite (the tests' oracle,
``tests/web/lbp_reference.py``) in the same run, in a block of its own after the new engine's, and prints
old / new. Last, a 20-object scene's interpretation plus ten queries, as patterns and as sentences of the
grammar (target <= 1 s).

    .venv/bin/python tools/bench_web.py [--repeats 7] [--sizes 3,6,10,20,30] [--seed 0] [--reference]
"""

from __future__ import annotations

import argparse
import importlib.util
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
from semantic_map.web.ask import answer_question
from semantic_map.web.factor_graph import CompiledGraph, FactorGraph
from semantic_map.web.grammar import parse_question
from semantic_map.web.lbp import LoopyBP
from semantic_map.web.queries import QueryEngine, WebQuery

#: the sentences of the interpretation-plus-queries benchmark: every kind of question of the grammar
QUESTIONS = (
    "Is the ball on the box?",
    "Is there a cup on the plate?",
    "Are there two balls?",
    "What is on the box?",
    "What is to the left of the cup?",
    "Show me the tall cylinders.",
    "the soft ball behind the plate",
    "Which objects can be knocked down?",
    "What is next to the box?",
    "Box is on the right of what?",
)

#: issue 15: objects -> (target ms, PGMax 0.6.1 jitted ms) for 50 sweeps on the benchmark graph
LBP_TARGETS = {6: (6.0, 2.7), 30: (140.0, 69.0)}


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


def lbp_graph(n: int, rng: np.random.Generator) -> CompiledGraph:
    """The fixed LBP benchmark graph of ``n`` objects (see the module docstring), random unaries and tables."""
    g = FactorGraph()
    nouns = g.add_variables([f"N{i}" for i in range(n)], 6, np.log(rng.dirichlet(np.ones(6), size=n)))
    names = [f"A{i}.{k}" for i in range(n) for k in range(5)]
    adjectives = g.add_variables(names, 2, np.log(rng.dirichlet(np.ones(2), size=5 * n))).reshape(n, 5)
    iu = np.triu_indices(n, 1)
    m = len(iu[0])
    for k in range(5):
        g.add_factors(np.stack([nouns, adjectives[:, k]], axis=1), rng.normal(size=(6, 2)))
    for axis in AXES:
        rel = g.add_variables(
            [f"R{i},{j}.{axis}" for i, j in zip(*iu, strict=True)], 3, np.log(rng.dirichlet(np.ones(3), size=m))
        )
        g.add_factors(np.stack([nouns[iu[0]], rel], axis=1), rng.normal(size=(6, 3)))
        g.add_factors(np.stack([rel, nouns[iu[1]]], axis=1), rng.normal(size=(3, 6)))
    return g.compile()


def reference_engine() -> Any:
    """The pre-rewrite engine of the tests (``tests/web/lbp_reference.py``), or None outside a source tree."""
    path = Path(__file__).resolve().parent.parent / "tests" / "web" / "lbp_reference.py"
    if not path.is_file():
        return None
    spec = importlib.util.spec_from_file_location("lbp_reference", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["lbp_reference"] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module.ReferenceLoopyBP(tol=1e-300, max_iter=50)


def bench_lbp(repeats: int, rng: np.random.Generator, reference: bool) -> None:
    engine = LoopyBP(tol=1e-300, max_iter=50)  # tol below any change: exactly 50 sweeps
    old = reference_engine() if reference else None
    if reference and old is None:
        print("(no tests/web/lbp_reference.py: the reference engine is not timed)")
    print(f"\nloopy BP alone, 50 sweeps, median of {repeats} runs (process CPU time and wall time)")
    head = f"{'objects':>7} {'vars':>6} {'edges':>6} {'cpu ms':>8} {'wall ms':>8} {'target':>7} {'/target':>8}"
    head += f" {'/PGMax':>7}"
    print(head + (f" {'old cpu ms':>10} {'old/new':>8}" if old is not None else ""))
    for n, (target, pgmax) in LBP_TARGETS.items():
        graph = lbp_graph(n, rng)
        cpu, wall, old_cpu = [], [], []
        # The engines are timed in separate blocks, not alternated: the reference engine's dense matrix
        # product leaves the BLAS worker threads spinning on the other core for a while after each call,
        # which slowed the engine timed right after it by about 1.8x (6.96 against 3.71 ms for 6 objects).
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            res = engine.run(graph)
            cpu.append(time.process_time() - c0)
            wall.append(time.perf_counter() - t0)
            assert res.iterations == 50
        if old is not None:
            for _ in range(repeats):
                c0 = time.process_time()
                old.run(graph)
                old_cpu.append(time.process_time() - c0)
        med_cpu, med_wall = 1e3 * statistics.median(cpu), 1e3 * statistics.median(wall)
        line = (
            f"{n:7d} {graph.n_variables:6d} {graph.n_edges:6d} {med_cpu:8.2f} {med_wall:8.2f} {target:7.0f} "
            f"{med_cpu / target:8.2f} {med_cpu / pgmax:7.2f}"
        )
        if old_cpu:
            med_old = 1e3 * statistics.median(old_cpu)
            line += f" {med_old:10.2f} {med_old / med_cpu:8.2f}"
        print(line + ("" if med_cpu <= target else "  MISSED"))


def bench_queries(repeats: int, ds: Any, model: TabletopWebModel | None, rng: np.random.Generator) -> None:
    if ds is None or model is None:
        print("\n(no dataset: the 20-object interpretation-plus-queries benchmark needs it)")
        return
    voc = load_tabletop_vocabulary()
    queries = [
        WebQuery(
            str(rng.choice(voc.nouns)) if k % 3 else None,
            str(rng.choice(voc.spatial_relations)),
            str(rng.choice(voc.nouns)) if k % 2 else None,
            "first" if k % 4 else "second",
        )
        for k in range(10)
    ]
    engine = QueryEngine()
    totals = []
    for _ in range(repeats):
        ev = real_evidence(ds, 20, rng)
        t0 = time.perf_counter()
        interp = model.interpret(ev)
        for q in queries:
            engine.answer(interp, q, model.mrf)
        totals.append(time.perf_counter() - t0)
    med = statistics.median(totals)
    print(
        f"\n20 objects, interpretation + 10 queries: {1e3 * med:.1f} ms (median of {repeats}) vs 1000 ms "
        f"(ratio {med:.2f}; {'met' if med <= 1.0 else 'MISSED'})"
    )
    # the same with ten sentences of the grammar, parsed and answered (yes/no, counts, next to, filters)
    totals = []
    for _ in range(repeats):
        ev = real_evidence(ds, 20, rng)
        t0 = time.perf_counter()
        interp = model.interpret(ev)
        for text in QUESTIONS:
            answer_question(interp, parse_question(text), model)
        totals.append(time.perf_counter() - t0)
    med = statistics.median(totals)
    print(
        f"20 objects, interpretation + 10 sentences parsed and answered: {1e3 * med:.1f} ms (median of {repeats}) "
        f"vs 1000 ms (ratio {med:.2f}; {'met' if med <= 1.0 else 'MISSED'})"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--sizes", default="3,4,5,6,8,10,15,20,25,30")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--data", type=Path, help="dataset folder (default: datasets/tabletop)")
    ap.add_argument("--reference", action="store_true", help="also time the pre-rewrite LBP engine (old / new)")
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
    bench_lbp(args.repeats, rng, args.reference)
    bench_queries(args.repeats, ds, model, rng)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
