"""How many objects each concept-model variant classifies, over datasets of several seeds and thresholds.

    python tools/compare_variants.py --seeds 2007 11 12 13 14 15 --kappa 0.05 0.1 0.2 0.3
    python tools/compare_variants.py --kappa 0.1 --prior 0.5     # a uniform concept prior instead

Per (κ, seed) it generates the 991-object dataset of that seed (seed 2007 is the committed one), trains both
variants on its train split and prints, for each variant, the objects classified (correct + incorrect: a
single accepted concept), not classified and multiple acceptable, the constrained model's correct share of
the classified, and the gap "constrained classified − distinctiveness classified" (the paper's Tables II/III
have it positive, +136). A last line per κ sums the gaps. Nothing is written.
"""

from __future__ import annotations

import argparse

from semantic_map.concepts import TrainParams, train_model_set
from semantic_map.evaluation import evaluate_places
from semantic_map.layout import generate_dataset


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[2007, 11, 12, 13, 14, 15])
    parser.add_argument("--kappa", type=float, nargs="+", default=[TrainParams().kappa])
    parser.add_argument("--prior", type=float, default=None, help="P(c=1) of every concept (default: frequency)")
    parser.add_argument("--acceptance", type=float, default=TrainParams().acceptance)
    args = parser.parse_args()
    datasets = {seed: [room.place for room in generate_dataset(seed)] for seed in args.seeds}
    print(f"{'kappa':>5} {'seed':>5} | {'D classified':>12} {'D not cl.':>9} {'D mult.':>7} | {'C classified':>12} "
          f"{'C not cl.':>9} {'C mult.':>7} {'C correct/cl.':>13} | {'gap C-D':>7}")
    for kappa in args.kappa:
        total = 0
        for seed, places in datasets.items():
            report = evaluate_places(places, train_model_set(places, TrainParams(kappa=kappa, prior=args.prior,
                                                                              acceptance=args.acceptance)))
            d = report.conceptualization["distinctiveness"]
            c = report.conceptualization["constrained"]
            d_cl = d["correct"] + d["incorrect"]
            c_cl = c["correct"] + c["incorrect"]
            share = c["correct"] / c_cl if c_cl else float("nan")
            total += c_cl - d_cl
            print(f"{kappa:5.2f} {seed:5d} | {d_cl:12d} {d['not_classified']:9d} {d['multiple_acceptable']:7d} | "
                  f"{c_cl:12d} {c['not_classified']:9d} {c['multiple_acceptable']:7d} {share:13.1%} | "
                  f"{c_cl - d_cl:+7d}", flush=True)
        print(f"{kappa:5.2f}   all | gap summed over {len(datasets)} seeds: {total:+d}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
