"""``evaluate tabletop`` (the concept-web protocol) and ``query`` (a question about a tabletop scene)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ..errors import DataFormatError, InputError
from .paths import check_outputs


def register(top: Any, groups: dict[str, Any]) -> None:
    e = groups["evaluate"].add_parser(
        "tabletop", help="noun, relation and query rates of the concept web, with and without the web"
    )
    e.add_argument(
        "--data",
        type=Path,
        help="tabletop dataset folder of the test scenes (default: datasets/tabletop of the source tree)",
    )
    e.add_argument("--seed", type=int, help="generate fresh test scenes and queries through the MuJoCo tabletop world")
    e.add_argument(
        "--scenes", type=int, help="number of scenes: fresh ones with --seed (default 5), else the dataset's first N"
    )
    e.add_argument(
        "--regime",
        choices=("realistic", "clean", "robot"),
        default="realistic",
        help="fresh scenes (with --seed): 'realistic' (default) places objects freely, touching, stacked on any "
        "flat top, offsets near the relation margins kept, Kinect v1 depth noise; 'clean' is the 3 x 3 grid clear "
        "of the margins (the committed dataset's scenes); 'robot' segments the scene by the perception pipeline "
        "itself (merged and split segments scored by point ownership), 6-20 fresh unseen objects, partial "
        "occlusion up to a half, Kinect v1 noise",
    )
    e.add_argument(
        "--robot-scenes",
        type=Path,
        help="score the robot-regime scenes saved in this folder by 'simulate tabletop --regime robot'",
    )
    e.add_argument(
        "--no-robot-calibration",
        action="store_true",
        help="robot regime: keep the detectors trained on the objects alone (default: nouns and adjectives are "
        "refitted with the dataset's robot_calibration.json, training objects seen in robot-regime scenes)",
    )
    e.add_argument(
        "--train",
        type=Path,
        help="training dataset folder (default: --data when given, the paper's protocol of one dataset; else "
        "datasets/tabletop_large, the default model's 50 objects per noun)",
    )
    e.add_argument("--json", type=Path, help="write the rates as numbers to this file")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.set_defaults(func=_evaluate)

    q = top.add_parser(
        "query", help='answer a question about a tabletop scene: "Is the ball on the box?", "What is on the box?"'
    )
    q.add_argument(
        "text",
        help="the question: yes/no ('Is there a cup on the plate?', 'Are there two balls?', 'Are all the balls "
        "soft?'), what/which/show ('What is to the left of the cup?', 'Show me the tall cylinders.', 'What can I "
        "pick up?'), how many ('How many cups are on the box?') or a Table V form ('Object(s) on the right of the "
        "box?')",
    )
    q.add_argument(
        "--scene",
        type=Path,
        required=True,
        help="scene JSON: one scene record, or a list as scenes.json; a robot-regime record (robot_scenes.json of "
        "'simulate tabletop --regime robot') is answered on what the robot perceived",
    )
    q.add_argument("--scene-id", help="the scene to use when --scene holds several")
    q.add_argument(
        "--data", type=Path, help="training dataset folder (default: datasets/tabletop_large of the source tree)"
    )
    q.add_argument("--json", type=Path, help="write the parse and the answer to this file")
    q.add_argument("--png", type=Path, help="write a figure of the scene's web (objects, concepts, relations)")
    q.add_argument("--no-web", action="store_true", help="answer from the prototypes alone")
    q.add_argument(
        "--no-robot-calibration",
        action="store_true",
        help="robot-regime scene: keep the detectors trained on the objects alone (as for evaluate tabletop)",
    )
    q.set_defaults(func=_query)


def _training(train: Path | None, data: Path | None) -> Any:
    """The training dataset: ``train``, else ``data`` (one dataset trains and tests), else the default model's."""
    from ..tabletop_data import default_training_dir

    return _dataset(train if train is not None else data if data is not None else default_training_dir())


def _dataset(data: Path | None) -> Any:
    from ..tabletop_data import default_dataset_dir, load_tabletop_dataset

    d = data if data is not None else default_dataset_dir()
    if not (d / "manifest.json").is_file():
        raise InputError(
            f"no tabletop dataset in {str(d)!r} (manifest.json missing); pass --data DIR or generate it with "
            "'semantic-map simulate tabletop --seed 0 --out datasets/tabletop'"
        )
    return load_tabletop_dataset(d)


def _model(ds: Any) -> Any:
    from ..web import TabletopWebModel

    return TabletopWebModel.from_dataset(ds)


def _evaluate(args: argparse.Namespace) -> int:
    from ..atomic import atomic_write_text
    from ..web import evaluate_tabletop

    if args.scenes is not None and args.scenes < 1:
        raise InputError(f"--scenes must be >= 1, got {args.scenes}")
    if args.robot_scenes is not None and args.seed is not None:
        raise InputError("--robot-scenes scores saved scenes; --seed generates fresh ones: give one of them")
    if args.regime == "robot" and args.seed is None and args.robot_scenes is None:
        raise InputError(
            "--regime robot generates fresh scenes: give --seed S (the committed dataset's scenes are clean)"
        )
    check_outputs(
        [("--data", args.data), ("--train", args.train), ("--robot-scenes", args.robot_scenes)], [("--json", args.json)]
    )
    ds = _dataset(args.data)
    train = _training(args.train, args.data)
    model = _model(train)
    robot_regime = args.regime == "robot" or args.robot_scenes is not None
    calibrated = _robot_calibration(model, train, args) if robot_regime else 0
    if args.robot_scenes is not None:
        scenes, queries = _robot_scenes(args.robot_scenes)
        scenes = scenes[: args.scenes] if args.scenes else scenes
        ids = {s.id for s in scenes}
        queries = tuple(q for q in queries if q.scene in ids)
        source = f"saved robot scenes in {args.robot_scenes}"
    elif args.seed is not None:
        import importlib

        sim = importlib.import_module("semantic_map.sim.tabletop")  # mujoco: imported only here
        scenes_mod = importlib.import_module("semantic_map.sim.tabletop.scenes")
        if args.regime == "robot":
            robot_scenes = importlib.import_module("semantic_map.sim.tabletop.robot_scenes")
            scenes, queries = robot_scenes.generate_robot_scenes(args.seed, args.scenes or 5)
        else:
            config = scenes_mod.realistic_scene_config() if args.regime == "realistic" else scenes_mod.SceneConfig()
            scenes, queries = sim.generate_scenes(seed=args.seed, n_scenes=args.scenes or 5, config=config)
        source = f"fresh {args.regime} scenes from seed {args.seed}"
    else:
        scenes = ds.scenes[: args.scenes] if args.scenes else ds.scenes
        ids = {s.id for s in scenes}
        queries = tuple(q for q in ds.queries if q.scene in ids)
        source = "the committed dataset"
    report = evaluate_tabletop(model, scenes, queries, show_progress=not args.quiet)
    note = _calibration_note(calibrated)
    print(f"{report.format_table()}\n(scenes: {source}{note})")
    if args.json is not None:
        doc = report.to_json_dict()
        doc["source"] = {
            "seed": args.seed,
            "regime": "robot" if robot_regime else args.regime if args.seed is not None else None,
            "data": str(args.data) if args.data else None,
            "train": str(args.train) if args.train else None,
        }
        if robot_regime:
            doc["calibration_percepts"] = calibrated
            doc["calibration_temperatures"] = dict(getattr(model, "calibration_temperatures_", {}))
            doc["calibration_clique_weight"] = getattr(model, "calibration_clique_weight_", None)
            doc["calibration_relation_pairs"] = getattr(model, "n_calibration_pairs_", 0)
            doc["calibration_relation_laws"] = sorted(getattr(model, "calibration_relation_laws_", {}))
            doc["segmentation"] = {
                "percepts": sum(len(s.percepts.objects) for s in scenes),
                "merged": sum(s.merged for s in scenes),
                "fragments": sum(s.fragments for s in scenes),
                "unmatched": sum(s.unmatched for s in scenes),
            }
        atomic_write_text(args.json, json.dumps(doc, indent=2, sort_keys=True) + "\n")
    return 0


def _robot_calibration(model: Any, train: Any, args: argparse.Namespace) -> int:
    """Refit the noun and adjective detectors on the training objects of ``train`` and the dataset's robot-regime
    calibration percepts, when the dataset folder holds them (and ``--no-robot-calibration`` is not given);
    returns how many percepts were used."""
    from ..tabletop_data import default_dataset_dir
    from ..web.robot_calibration import CALIBRATION_FILE, load_calibration_file, refit_on_percepts

    path = (args.data if args.data is not None else default_dataset_dir()) / CALIBRATION_FILE
    if args.no_robot_calibration or not path.is_file():
        return 0
    calibration = load_calibration_file(path)
    refit_on_percepts(model, train.objects, calibration.percepts, pairs=calibration.pairs)
    return len(calibration.percepts)


def _calibration_note(calibrated: int) -> str:
    """What the output says of the robot-regime calibration (empty when none was made)."""
    return f"; nouns and adjectives calibrated on {calibrated} robot-regime training percepts" if calibrated else ""


def _robot_scenes(folder: Path) -> tuple[Any, Any]:
    from ..jsonio import load_json_file
    from ..tabletop_data import queries_from_json
    from ..tabletop_data.percepts import perceived_scenes_from_json

    files = [folder / "robot_scenes.json", folder / "robot_queries.json"]
    if not all(f.is_file() for f in files):
        raise InputError(
            f"no robot-regime scenes in {str(folder)!r} (robot_scenes.json and robot_queries.json); write them with "
            "'semantic-map simulate tabletop --regime robot --seed S --out DIR'"
        )
    scenes = perceived_scenes_from_json(load_json_file(files[0], what="robot scenes"), str(files[0]))
    queries = queries_from_json(load_json_file(files[1], what="robot queries"), str(files[1]))
    return scenes, queries


def _read_scene(path: Path, scene_id: str | None) -> dict[str, Any]:
    from ..jsonio import load_json_file

    doc = load_json_file(path, what="scene file")
    if isinstance(doc, dict):
        return doc
    if not isinstance(doc, list) or not doc:
        raise DataFormatError(str(path), "<document>", "expected a scene object or a non-empty list of scenes")
    if scene_id is None:
        if len(doc) == 1 and isinstance(doc[0], dict):
            return doc[0]
        if len(doc) == 1:
            raise DataFormatError(str(path), "[0]", "expected a scene object")
        ids = [s.get("id") for s in doc if isinstance(s, dict)]
        raise InputError(f"{path} holds {len(doc)} scenes; pick one with --scene-id (ids: {', '.join(map(str, ids))})")
    for s in doc:
        if isinstance(s, dict) and str(s.get("id")) == scene_id:
            return s
    raise InputError(f"no scene {scene_id!r} in {path}")


def _robot_record(scene: dict[str, Any], path: Path) -> dict[str, Any] | None:
    """The perceived scene of a robot-regime record (``{"percepts": scene, "truth": scene, ...}``, one entry of
    robot_scenes.json), or None for a plain scene record."""
    if "percepts" not in scene:
        return None
    percepts = scene["percepts"]
    if not isinstance(percepts, dict):
        raise DataFormatError(str(path), "percepts", "expected the perceived scene (an object with objects and pairs)")
    return percepts


def _describe(question: Any) -> str:
    def side(d: Any) -> str:
        words = [*d.adjectives, *d.verbs, d.noun or "any"]
        return " ".join(words)

    out = f"{question.kind.value}: {'every ' if question.every else ''}{side(question.subject)}"
    if question.relation is not None:
        out += f" {question.relation.value} {side(question.reference)}, asked {question.asked.value}"
    return out + (f", count {question.count}" if question.count is not None else "")


def _query(args: argparse.Namespace) -> int:
    from ..atomic import atomic_write_text
    from ..web import answer_question, evidence_from_json, parse_question
    from ..web.scene_json import scene_positions

    question = parse_question(args.text)  # fail fast on a bad sentence, before training
    check_outputs([("--scene", args.scene), ("--data", args.data)], [("--png", args.png), ("--json", args.json)])
    record = _read_scene(args.scene, args.scene_id)
    perceived = _robot_record(record, args.scene)
    scene = perceived if perceived is not None else record
    evidence = evidence_from_json(scene, str(args.scene))
    positions = scene_positions(scene, str(args.scene))
    train = _training(None, args.data)
    model = _model(train)
    if perceived is not None:  # the robot's percepts: detectors calibrated on them, as evaluate --regime robot does
        calibrated = _robot_calibration(model, train, args)
        note = _calibration_note(calibrated)
        print(f"robot-regime scene {record.get('id')}: {len(evidence.object_ids)} percepts{note}")
    use_web = not args.no_web
    interp = model.interpret(evidence, use_web=use_web)
    answer = answer_question(interp, question, model)
    nouns = interp.nouns
    print(f"query: {args.text}  ->  {_describe(question)}")
    print(
        "scene:",
        ", ".join(
            f"{oid} {o.noun} ({o.noun_beliefs[o.noun]:.2f})"
            for oid, o in zip(interp.object_ids, interp.objects, strict=True)
        ),
    )
    print("answer:", answer.describe(nouns))
    if args.json is not None:
        doc = {
            "format": "semantic_map.tabletop_answer/1",
            "query": question.to_json_dict(),
            "answer": answer.to_json_dict(),
            "scene": {
                "id": record.get("id"),
                "objects": [
                    {"id": o.id, "noun": o.noun, "belief": o.noun_beliefs[o.noun], "adjectives": list(o.adjectives)}
                    for o in interp.objects
                ],
            },
            "web": use_web,
        }
        atomic_write_text(args.json, json.dumps(doc, indent=2, sort_keys=True) + "\n")
        print(f"wrote {args.json}")
    if args.png is not None:
        from ..viz.web_figure import draw_scene_web

        draw_scene_web(interp, positions, args.png, answer=answer, title=args.text)
        print(f"wrote {args.png}")
    return 0
