"""``train places`` and ``evaluate places``: the office/kitchen models and the seed-001 protocol."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..concepts.likelihood import OccurrenceMode
from ..concepts.selection import ConstraintPositives
from ..errors import InputError
from ..vocabulary import VOCABULARY_NAMES
from .paths import check_outputs

DEFAULT_DATA = Path("datasets/places")
# The home model's floor on a concept's rate in a room type in the unknown test (a share of its highest
# rate in a known type): one stray group of another room's concept (a kitchen's lone sink) leaves a room
# typed, a concept no known type holds (a bed when no bedroom trained) still makes it unknown. Typing keeps
# the plain rates: floored, they favour the types of few groups (a real office of cabinets became a
# corridor). See concepts/place_rule.py.
HOME_UNKNOWN_STRAY_SHARE = 0.2


def register(top: Any, groups: dict[str, Any]) -> None:
    del top
    t = groups["train"].add_parser(
        "places", help="train the concept and place models (office/kitchen, or homes)",
        description="Train both model variants on the train split of a place dataset. The vocabulary is the "
        "one the files use (--vocabulary auto): datasets/places the paper's office/kitchen one, datasets/homes "
        "the home one.",
    )
    t.add_argument("--data", type=Path, default=DEFAULT_DATA, help="folder of place files (default %(default)s)")
    t.add_argument("--vocabulary", choices=["auto", *VOCABULARY_NAMES], default="auto",
                   help="vocabulary of the files: auto (default) picks the first of places, home that holds "
                   "every label and place type of the files")
    t.add_argument("--place-types", nargs="+", metavar="T",
                   help="train the place layer on rooms of these types only; the model then types rooms as "
                   "one of them or leaves them untyped. Rooms of the other types train no place type (they are "
                   "neither positive nor negative exemplars), but their groups still train the concept layer")
    t.add_argument("--out", type=Path, required=True, help="model file to write (JSON, written atomically)")
    t.add_argument("--kappa", type=float, help="distinctiveness threshold of the concept layer")
    t.add_argument("--place-kappa", type=float, help="distinctiveness threshold of the place layer")
    t.add_argument("--occurrence-mode", choices=[m.value for m in OccurrenceMode], help="how k occurrences count")
    t.add_argument("--constraint-positives", choices=[m.value for m in ConstraintPositives],
                   help="positive entries the constrained model keeps: all (default) or only the distinctive ones")
    t.add_argument("--acceptance", type=float, help="posterior at which a concept is accepted")
    t.add_argument("--place-evidence", choices=["true", "clustered"],
                   help="place layer features: the true groups' concepts (true; default for the office/kitchen "
                   "vocabulary) or those of the groups the clusterer makes (clustered; default for home)")
    t.add_argument("--place-rule", choices=["one_vs_rest", "typical"],
                   help="how a room gets its type: exactly one one-vs-rest place model accepts it (one_vs_rest; "
                   "default for the office/kitchen vocabulary) or its most likely type unless the room is typical "
                   "of none (typical; default for home): an untyped room is 'unknown'")
    t.set_defaults(func=_train)

    e = groups["evaluate"].add_parser(
        "places", help="Tables I-IV of the office/kitchen protocol, and the place confusion matrix",
        description="Tables I-IV, then the confusion matrix of true × typed place type (an 'unknown' column "
        "for rooms given no single type) with per-type accuracy, of the constrained model.",
    )
    e.add_argument("--data", type=Path, default=DEFAULT_DATA, help="folder of place files (default %(default)s)")
    e.add_argument("--models", help="a shipped model's name (office_kitchen, home) or a model file, evaluated "
                   "without retraining (default: train on --data)")
    e.add_argument("--split", choices=["all", "train", "test"], default="all",
                   help="evaluate the places of this split only (default all)")
    e.add_argument("--json", type=Path, help="write the tables as numbers to this file")
    e.add_argument("--figures", type=Path, help="write a top-down PNG per place (like Fig. 3/4) into this folder")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.set_defaults(func=_evaluate)


def _vocabulary_of(data: Path) -> Any:
    """The first shipped vocabulary (places, then home) that holds every label and place type of the files."""
    from ..errors import SemanticMapError
    from ..jsonio import load_json_file
    from ..vocabulary import load_vocabulary

    labels: set[str] = set()
    types: set[str] = set()
    for path in sorted(data.glob("*.json")):
        try:  # read as the loader reads (regular files only: a FIFO is never opened)
            doc = load_json_file(path, what="place file")
            types.add(str(doc["place_type"]))
            labels.update(str(o["label"]) for o in doc["objects"])
        except (SemanticMapError, ValueError, KeyError, TypeError, OSError):
            continue  # the loader reports what is wrong with the file
    for name in VOCABULARY_NAMES:
        vocab = load_vocabulary(name)
        if types <= set(vocab.place_types) and labels <= set(vocab.object_types):
            return vocab
    return load_vocabulary(VOCABULARY_NAMES[0])


def _load(data: Path, vocabulary: Any = None) -> list[Any]:
    from ..places_dataset import load_places

    if not data.is_dir():
        raise InputError(f"--data {str(data)!r} is not a folder of place files; pass the dataset folder")
    places = load_places(data, vocabulary if vocabulary is not None else _vocabulary_of(data))
    if not places:
        raise InputError(f"--data {str(data)!r} holds no place files (*.json)")
    return places


def _with_truth_groups(places: list[Any], data: Path) -> list[Any]:
    """The places training learns from. A dataset some of whose places carry true groups is annotated, and
    every place counts — a place without groups is a room of free-standing objects (a home's corridor); a
    dataset with no group at all cannot train the concept layer and is bad input."""
    from ..evaluation import has_truth_groups

    if not any(has_truth_groups(p) for p in places):
        raise InputError(f"--data {str(data)!r} has no truth groups (every object has \"group\": null), so "
                         "there is nothing to train on; give a model file with --models")  # fmt: skip
    return places


def _train_params(args: argparse.Namespace) -> Any:
    from ..concepts import TrainParams

    overrides: dict[str, Any] = {
        k: v
        for k, v in {
            "kappa": getattr(args, "kappa", None),
            "place_kappa": getattr(args, "place_kappa", None),
            "occurrence_mode": getattr(args, "occurrence_mode", None),
            "constraint_positives": getattr(args, "constraint_positives", None),
            "acceptance": getattr(args, "acceptance", None),
            "place_types": tuple(args.place_types) if getattr(args, "place_types", None) else None,
            "place_evidence": getattr(args, "place_evidence", None),
        }.items()
        if v is not None
    }
    return TrainParams(**overrides)


def _train(args: argparse.Namespace) -> int:
    from ..atomic import check_output
    from ..concepts import train_model_set
    from ..vocabulary import load_vocabulary

    check_outputs([("--data", args.data)], [("--out", args.out)])
    check_output(args.out, "--out")
    vocab = _vocabulary_of(args.data) if args.vocabulary == "auto" else load_vocabulary(args.vocabulary)
    places = _with_truth_groups(_load(args.data, vocab), args.data)
    command = "semantic-map train places --data " + args.data.as_posix() + " --out " + args.out.as_posix()
    if args.place_types:
        command += " --place-types " + " ".join(args.place_types)
    params = _train_params(args)
    if vocab.name == "home":
        # many room types: the evidence the place layer meets, and the typical-room rule (unknown rooms)
        # with its floors for stray groups of known concepts (a kitchen's lone sink, a living room's wardrobe)
        params = replace(params, place_evidence=args.place_evidence or "clustered",
                         place_rule=args.place_rule or "typical", place_telling_evidence=True)
        if params.place_rule == "typical":
            params = replace(params, typical_unknown_stray_share=HOME_UNKNOWN_STRAY_SHARE)
    elif args.place_rule is not None:
        params = replace(params, place_rule=args.place_rule)
    # home: the distinctiveness-only concept layer is the default (the constraint's extra positive entries
    # make a sofa with cushions an acceptable sleeping-space)
    default = "distinctiveness" if vocab.name == "home" else "constrained"
    model_set = train_model_set(places, params, vocab=vocab, command=command, default_variant=default)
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
    from ..concepts.bundle import resolve_model_path
    from ..evaluation import evaluate_places, format_confusion, format_tables

    check_outputs([("--data", args.data), ("--models", args.models)], [("--json", args.json),
                                                                        ("--figures", args.figures)])  # fmt: skip
    if args.json is not None:
        check_output(args.json, "--json")
    if args.figures is not None:
        check_output(args.figures, "--figures", folder=True)
    if args.models is not None:
        path = resolve_model_path(args.models)
        models = load_model_set(path)
        places = _load(args.data, models.vocabulary)
        source = f"model file {path}" if str(path) == args.models else f"model {args.models} ({path.name})"
    else:
        vocab = _vocabulary_of(args.data)
        places = _load(args.data, vocab)
        # as trained with the defaults
        models = train_model_set(_with_truth_groups(places, args.data), _train_params(args), vocab=vocab)
        source = f"models trained on the train split of {args.data}"
    if args.split != "all":
        places = [p for p in places if p.split == args.split]
        if not places:
            raise InputError(f"--data {str(args.data)!r} holds no places of split {args.split!r}")
    report = evaluate_places(places, models, progress=not args.quiet)
    n_obj = sum(len(p.objects) for p in places)
    split = "" if args.split == "all" else f" (split {args.split})"
    print(f"{len(places)} places{split}, {n_obj} objects; {source}\n")
    print(format_tables(report))
    title = f"PLACES  true type x typed type ({report.cluster_variant} model, the file's default)"
    print(format_confusion(report.confusion, title))
    if args.json is not None:
        atomic_write_text(args.json, report.to_json())
        print(f"wrote {args.json}")
    if args.figures is not None:
        from ..viz.places_figure import write_place_figures

        paths = write_place_figures(report, args.figures)
        print(f"wrote {len(paths)} figures to {args.figures}")
    sys.stdout.flush()
    return 0
