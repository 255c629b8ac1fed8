"""The default noun detector names an unseen instance on a real robot-regime percept that the prototypes of the
training objects miss: in the first scene of development seed 101 (fresh objects, segmented by the perception
pipeline, generated here) a fully visible cylinder in a percept of its own is a box to the prototype detector
and a cylinder to the discriminative one; the discriminative one names every object in a percept of its own
there. Both are trained on the default training dataset and the robot calibration percepts.
"""

from __future__ import annotations

import pytest

from semantic_map.sim.tabletop.robot_scenes import generate_robot_scenes
from semantic_map.tabletop_data import default_dataset_dir, default_training_dir, load_tabletop_dataset
from semantic_map.web import ConceptDetectors, TabletopWebModel
from semantic_map.web.detector_defaults import FAMILY_DEFAULTS
from semantic_map.web.robot_calibration import CALIBRATION_FILE, load_calibration, refit_on_percepts

TRAIN, CALIBRATION = default_training_dir(), default_dataset_dir() / CALIBRATION_FILE
PROTOTYPE_FAMILIES = {
    **FAMILY_DEFAULTS,
    "nouns": {"normalisation": "two_sigma", "clip": 0.75, "shared_calibration": True},
    "adjectives": {"normalisation": "two_sigma", "clip": 0.75},
}


@pytest.mark.skipif(
    not ((TRAIN / "manifest.json").is_file() and CALIBRATION.is_file()), reason="tabletop datasets not generated"
)
def test_the_classifier_names_a_cylinder_the_prototypes_call_a_box() -> None:
    (scene,), _ = generate_robot_scenes(101, 1, queries_per_scene=0)
    train, percepts = load_tabletop_dataset(TRAIN), load_calibration(CALIBRATION)
    models = {}
    for name, detectors in (("prototypes", ConceptDetectors(families=PROTOTYPE_FAMILIES)), ("logistic", None)):
        models[name] = refit_on_percepts(
            TabletopWebModel.from_dataset(train, detectors=detectors), train.objects, percepts
        )
    hosts = scene.hosts()
    alone = [o for o in scene.truth.objects if hosts[o.id] is not None and scene.represented(hosts[o.id]) == {o.id}]
    names = {k: m.interpret(scene.percepts, use_web=False) for k, m in models.items()}
    missed = [o for o in alone if names["prototypes"].object(hosts[o.id]).noun != o.noun]
    assert [(o.noun, names["prototypes"].object(hosts[o.id]).noun) for o in missed] == [("cylinder", "box")]
    assert scene.visible[missed[0].id] > 0.95
    assert all(names["logistic"].object(hosts[o.id]).noun == o.noun for o in alone)
