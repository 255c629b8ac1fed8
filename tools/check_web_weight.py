"""Do the web's noun-adjective cliques help name objects the classifiers have not seen? The committed
robot-regime calibration percepts, read out of fold by object (as the temperatures are fitted) and tempered;
per weight w of the cliques, each percept's exact noun posterior under its noun unary and the five
noun-adjective cliques (the object's own sub-web, semantic_map.web.clique_weight), its log loss and accuracy,
and the weight of least log loss that the calibration fits and sets.

.venv/bin/python tools/check_web_weight.py [--weights 0 0.25 0.5 0.75 1 1.5]
"""

from __future__ import annotations

import argparse
import sys


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--weights", type=float, nargs="+", default=[0.0, 0.25, 0.5, 0.75, 1.0, 1.5])
    args = parser.parse_args(argv)
    import numpy as np

    from semantic_map.tabletop_data import default_dataset_dir, default_training_dir, load_tabletop_dataset
    from semantic_map.web import LogisticDetector, TabletopWebModel
    from semantic_map.web.clique_weight import clique_log_loss, fit_clique_weight, sub_web_noun_log_posterior
    from semantic_map.web.robot_calibration import (
        CALIBRATION_FILE,
        held_out_readings,
        load_calibration,
        refit_on_percepts,
    )

    train = load_tabletop_dataset(default_training_dir())
    model = TabletopWebModel.from_dataset(train)
    percepts = load_calibration(default_dataset_dir() / CALIBRATION_FILE)
    refit_on_percepts(model, train.objects, percepts)
    objects = [o for o in train.objects if o.split == "train"]
    r = held_out_readings(model, objects, percepts)
    if r is None:
        print("error: the calibration percepts carry no object ids; regenerate them", file=sys.stderr)
        return 2
    noun_det, adjective_det = model.detectors.nouns_, model.detectors.adjectives_
    assert isinstance(noun_det, LogisticDetector) and isinstance(adjective_det, LogisticDetector)
    nouns, adjectives = noun_det.temper(r.nouns), adjective_det.temper(r.adjectives)
    tables = np.stack([model.web.noun_adjective_table(k) for k in range(r.adjective_labels.shape[1])])
    n_objects = len({p.object_id for p in percepts})
    print(f"{len(r.noun_labels)} calibration percepts of {n_objects} training objects, read out of fold")
    print("weight  log loss  right")
    for w in args.weights:
        post = sub_web_noun_log_posterior(nouns, adjectives, tables, w)
        loss = clique_log_loss(nouns, adjectives, tables, r.noun_labels, w)
        right = float(np.mean(post.argmax(axis=1) == r.noun_labels))
        print(f"{w:6.2f}  {loss:8.4f}  {100 * right:.2f} %")
    fitted = fit_clique_weight(nouns, adjectives, tables, r.noun_labels)
    print(f"least log loss on these readings: weight {fitted:.3f}; the calibration's fit on its three pooled fold")
    set_weight = getattr(model, "calibration_clique_weight_", float("nan"))
    print(f"assignments, set on the model's MRF: {set_weight:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
