"""``train places`` and ``evaluate places``: the office/kitchen models and the seed-001 protocol."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..concepts import ConstraintPositives, OccurrenceMode
from ..errors import InputError
from .paths import check_outputs

DEFAULT_DATA = Path("datasets/places")


def register(top: Any, groups: dict[str, Any]) -> None:
    del top
    t = groups["train"].add_parser("places", help="train the office/kitchen concept and place models")
    t.add_argument("--data", type=Path, default=DEFAULT_DATA, help="folder of place files (default %(default)s)")
    t.add_argument("--out", type=Path, required=True, help="model file to write (JSON, written atomically)")
    t.add_argument("--kappa", type=float, help="distinctiveness threshold of the concept layer")
    t.add_argument("--place-kappa", type=float, help="distinctiveness threshold of the place layer")
    t.add_argument("--occurrence-mode", choices=[m.value for m in OccurrenceMode], help="how k occurrences count")
    t.add_argument("--constraint-positives", choices=[m.value for m in ConstraintPositives],
                   help="positive entries the constrained model keeps: all (default) or only the distinctive ones")
    t.add_argument("--acceptance", type=float, help="posterior at which a concept is accepted")
    t.set_defaults(func=_train)

    e = groups["evaluate"].add_parser("places", help="Tables I-IV of the office/kitchen protocol")
    e.add_argument("--data", type=Path, default=DEFAULT_DATA, help="folder of place files (default %(default)s)")
    e.add_argument("--models", type=Path, help="model file to evaluate without retraining (default: train on --data)")
    e.add_argument("--json", type=Path, help="write the tables as numbers to this file")
    e.add_argument("--figures", type=Path, help="write a top-down PNG per place (like Fig. 3/4) into this folder")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.set_defaults(func=_evaluate)


def _load(data: Path) -> list[Any]:
    from ..places_dataset import load_places

    if not data.is_dir():
        raise InputError(f"--data {str(data)!r} is not a folder of place files; pass the dataset folder")
    places = load_places(data)
    if not places:
        raise InputError(f"--data {str(data)!r} holds no place files (*.json)")
    return places


def _with_truth_groups(places: list[Any], data: Path) -> list[Any]:
    """The places training can learn from: those with true groups (a place without any would teach the
    place layer a room of no concepts); none at all is bad input."""
    from ..evaluation import has_truth_groups

    usable = [p for p in places if has_truth_groups(p)]
    if not usable:
        raise InputError(f"--data {str(data)!r} has no truth groups (every object has \"group\": null), so "
                         "there is nothing to train on; give a model file with --models")  # fmt: skip
    return usable


def _train_params(args: argparse.Namespace) -> Any:
    from ..concepts import TrainParams

    overrides = {
        k: v
        for k, v in {
            "kappa": getattr(args, "kappa", None),
            "place_kappa": getattr(args, "place_kappa", None),
            "occurrence_mode": getattr(args, "occurrence_mode", None),
            "constraint_positives": getattr(args, "constraint_positives", None),
            "acceptance": getattr(args, "acceptance", None),
        }.items()
        if v is not None
    }
    return TrainParams(**overrides)


def _train(args: argparse.Namespace) -> int:
    from ..atomic import check_output
    from ..concepts import train_model_set

    check_outputs([("--data", args.data)], [("--out", args.out)])
    check_output(args.out, "--out")
    places = _with_truth_groups(_load(args.data), args.data)
    command = "semantic-map train places --data " + args.data.as_posix() + " --out " + args.out.as_posix()
    model_set = train_model_set(places, _train_params(args), command=command)
    model_set.save(args.out)
    prov = model_set.provenance["data"]
    print(
        f"trained on {len(prov['places'])} places ({prov['n_group_exemplars']} group exemplars, "
        f"data digest {prov['digest']}); wrote {args.out}"
    )
    return 0


def _evaluate(args: argparse.Namespace) -> int:
    from ..atomic import atomic_write_text, check_output
    from ..concepts import load_model_set, train_model_set
    from ..evaluation import evaluate_places, format_tables

    check_outputs([("--data", args.data), ("--models", args.models)], [("--json", args.json),
                                                                        ("--figures", args.figures)])  # fmt: skip
    if args.json is not None:
        check_output(args.json, "--json")
    if args.figures is not None:
        check_output(args.figures, "--figures", folder=True)
    places = _load(args.data)
    if args.models is not None:
        models = load_model_set(args.models)
        source = f"model file {args.models}"
    else:
        models = train_model_set(_with_truth_groups(places, args.data), _train_params(args))
        source = f"models trained on the train split of {args.data}"
    report = evaluate_places(places, models, progress=not args.quiet)
    n_obj = sum(len(p.objects) for p in places)
    print(f"{len(places)} places, {n_obj} objects; {source}\n")
    print(format_tables(report))
    if args.json is not None:
        atomic_write_text(args.json, report.to_json())
        print(f"wrote {args.json}")
    if args.figures is not None:
        from ..viz.places_figure import write_place_figures

        paths = write_place_figures(report, args.figures)
        print(f"wrote {len(paths)} figures to {args.figures}")
    sys.stdout.flush()
    return 0
