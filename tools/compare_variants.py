"""How many objects each concept-model variant classifies, over datasets of several seeds and thresholds.

    python tools/compare_variants.py --seeds 2007 11 12 13 14 15 --kappa 0.05 0.1 0.2 0.3
    python tools/compare_variants.py --kappa 0.1 --prior 0.5     # a uniform concept prior instead
    python tools/compare_variants.py --kappa 0.1 --constraint-positives distinctive   # the earlier reading

Per (κ, seed) it generates the 991-object dataset of that seed (seed 2007 is the committed one), trains both
variants on its train split and prints, for each variant, the objects classified (correct + incorrect: a
single accepted concept), not classified and multiple acceptable, the constrained model's correct share of
the classified, and the gap "constrained classified − distinctiveness classified" (the paper's Tables II/III
have it positive, +136). A last line per κ sums the gaps. Nothing is written.

    python tools/compare_variants.py --fused-pairs           # where the constraint would help

``--fused-pairs`` adds, per (κ, seed), the mechanism behind the gap: of the predicted groups, how many one
variant classifies (a single accepted concept) and the other does not; and the same over the union of every
pair of true groups of different concepts in one place — the fused groups a clusterer would make if it merged
two neighbouring groups. Under ``--constraint-positives distinctive`` the constraint only drops negative entries
of the sparse concepts, so it can turn a "no" into a "yes" only where such an object is present.
"""

from __future__ import annotations

import argparse
import itertools
from collections.abc import Iterable, Iterator, Sequence

from semantic_map.concepts import ConstraintPositives, Decision, ModelSet, TrainParams, group_exemplars, train_model_set
from semantic_map.evaluation import PlacesReport, evaluate_places
from semantic_map.layout import generate_dataset
from semantic_map.records import LabelledPlace, Outcome
from semantic_map.vocabulary import load_places_vocabulary


def one_sided(pairs: Iterable[tuple[Decision, Decision]]) -> tuple[int, int, int]:
    """Over (constrained, distinctiveness-only) decisions of the same groups: (groups, C-only, D-only classified)."""
    n = c_only = d_only = 0
    for dec_c, dec_d in pairs:
        c_yes = dec_c.outcome is Outcome.CLASSIFIED
        d_yes = dec_d.outcome is Outcome.CLASSIFIED
        n += 1
        c_only += c_yes and not d_yes
        d_only += d_yes and not c_yes
    return n, c_only, d_only


def predicted_groups(report: PlacesReport) -> Iterator[tuple[Decision, Decision]]:
    """Both variants' decisions on every predicted group."""
    for result in report.results:
        for g, dec_c in result.group_decisions["constrained"].items():
            yield dec_c, result.group_decisions["distinctiveness"][g]


def fused_pairs(places: Sequence[LabelledPlace], models: ModelSet) -> Iterator[tuple[Decision, Decision]]:
    """Both variants' decisions on the union of every two true groups of different concepts in one place."""
    c_model = models.bundle("constrained").concepts
    d_model = models.bundle("distinctiveness").concepts
    vocab = load_places_vocabulary()
    for place in places:
        counts, concepts = group_exemplars([place], vocab, free_standing=False)
        for a, b in itertools.combinations(range(len(concepts)), 2):
            if concepts[a] != concepts[b]:
                union = counts[a] + counts[b]
                yield c_model.decide(union), d_model.decide(union)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[2007, 11, 12, 13, 14, 15])
    parser.add_argument("--kappa", type=float, nargs="+", default=[TrainParams().kappa])
    parser.add_argument("--prior", type=float, default=None, help="P(c=1) of every concept (default: frequency)")
    parser.add_argument("--acceptance", type=float, default=TrainParams().acceptance)
    parser.add_argument("--constraint-positives", choices=[m.value for m in ConstraintPositives],
                        default=TrainParams().constraint_positives,
                        help="positive entries the constrained model keeps (default %(default)s)")
    parser.add_argument("--fused-pairs", action="store_true",
                        help="also count the groups only one variant classifies, predicted and fused pairs")
    args = parser.parse_args()
    datasets = {seed: [room.place for room in generate_dataset(seed)] for seed in args.seeds}
    print(f"{'kappa':>5} {'seed':>5} | {'D classified':>12} {'D not cl.':>9} {'D mult.':>7} | {'C classified':>12} "
          f"{'C not cl.':>9} {'C mult.':>7} {'C correct/cl.':>13} | {'gap C-D':>7}")
    for kappa in args.kappa:
        total = 0
        for seed, places in datasets.items():
            params = TrainParams(kappa=kappa, prior=args.prior, acceptance=args.acceptance,
                                 constraint_positives=args.constraint_positives)
            models = train_model_set(places, params)
            report = evaluate_places(places, models)
            d = report.conceptualization["distinctiveness"]
            c = report.conceptualization["constrained"]
            d_cl = d["correct"] + d["incorrect"]
            c_cl = c["correct"] + c["incorrect"]
            share = c["correct"] / c_cl if c_cl else float("nan")
            total += c_cl - d_cl
            print(f"{kappa:5.2f} {seed:5d} | {d_cl:12d} {d['not_classified']:9d} {d['multiple_acceptable']:7d} | "
                  f"{c_cl:12d} {c['not_classified']:9d} {c['multiple_acceptable']:7d} {share:13.1%} | "
                  f"{c_cl - d_cl:+7d}", flush=True)
            if args.fused_pairs:
                _, c_only, d_only = one_sided(predicted_groups(report))
                pairs, fc_only, fd_only = one_sided(fused_pairs(places, models))
                print(f"{'':11} predicted groups classified by C only {c_only}, by D only {d_only}; "
                      f"fused pairs of true groups ({pairs}): by C only {fc_only}, by D only {fd_only}", flush=True)
        print(f"{kappa:5.2f}   all | gap summed over {len(datasets)} seeds: {total:+d}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
