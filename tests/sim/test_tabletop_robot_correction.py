"""The web corrects a noun on real robot-regime percepts: a box seen carrying another object, which the
prototypes alone call a cup, is a box with the web ("a box supports": the training formations' counts).

The scene is the first of seed 40009 in the robot regime (8 fresh objects, segmented by DBSCAN with the stack
split), generated here; the model is the committed dataset's, without the robot calibration percepts, with the
prototype noun and adjective detectors (the discriminative default names this box right alone).
"""

from __future__ import annotations

import pytest

from semantic_map.sim.tabletop.robot_scenes import generate_robot_scenes
from semantic_map.tabletop_data import default_dataset_dir, load_tabletop_dataset
from semantic_map.web import ConceptDetectors, TabletopWebModel
from semantic_map.web.detector_defaults import FAMILY_DEFAULTS

#: the prototype detectors for nouns (one shared calibration law) and adjectives
PROTOTYPE_FAMILIES = {
    **FAMILY_DEFAULTS,
    "nouns": {"normalisation": "two_sigma", "clip": 0.75, "shared_calibration": True},
    "adjectives": {"normalisation": "two_sigma", "clip": 0.75},
}

DATA = default_dataset_dir()


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")
def test_the_web_names_a_supporting_box_the_prototypes_call_a_cup() -> None:
    (scene,), _ = generate_robot_scenes(40009, 1, queries_per_scene=0)
    detectors = ConceptDetectors(families=PROTOTYPE_FAMILIES)
    model = TabletopWebModel.from_dataset(load_tabletop_dataset(DATA), detectors=detectors)
    web, alone = model.interpret(scene.percepts, use_web=True), model.interpret(scene.percepts, use_web=False)
    hosts = scene.hosts()
    fixed = [
        o for o in scene.truth.objects
        if hosts[o.id] is not None
        and web.object(hosts[o.id]).noun == o.noun != alone.object(hosts[o.id]).noun
    ]  # fmt: skip
    assert [o.noun for o in fixed] == ["box"]
    box = hosts[fixed[0].id]
    assert box is not None and alone.object(box).noun == "cup"
    # the context: another percept stands on it, in both readings
    on_it = [p.id for p in scene.percepts.objects if p.id != box and web.value(p.id, "vertical", box) == "on"]
    assert on_it and all(alone.value(p, "vertical", box) == "on" for p in on_it)
    wrong_web = sum(
        int(h is not None and web.object(h).noun != o.noun) for o in scene.truth.objects for h in [hosts[o.id]]
    )
    wrong_alone = sum(
        int(h is not None and alone.object(h).noun != o.noun) for o in scene.truth.objects for h in [hosts[o.id]]
    )
    assert wrong_web < wrong_alone  # and it renames nothing else wrongly
