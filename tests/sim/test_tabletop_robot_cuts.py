"""The ball cut, the cylinder cut and the plate cut on real robot-regime frames: in the third scene of development
seed 104 (fresh objects, segmented by the perception pipeline, generated here) a small ball touching a thin cylinder
and a box touching another cylinder share one percept each without the cuts; with them (the default regime) every
one of those four objects has a percept of its own, no object is split, and each is named right by the default model
(the CLI's: trained on the default training dataset, refitted on the robot calibration percepts). In the first scene
of development seed 124 a thin tool lying against a plate shares the plate's percept without the plate cut; with it
both have percepts of their own, named right. In the first scene of development seed 154 a square cup standing on a
box shares the box's percept without the seam cut; with it both have percepts of their own, named right.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from semantic_map.sim.tabletop.robot_scenes import generate_robot_scenes, robot_regime
from semantic_map.tabletop_data import default_dataset_dir, default_training_dir, load_tabletop_dataset
from semantic_map.tabletop_data.percepts import PerceivedScene
from semantic_map.web import TabletopWebModel
from semantic_map.web.robot_calibration import CALIBRATION_FILE, load_calibration, refit_on_percepts

TRAIN, CALIBRATION = default_training_dir(), default_dataset_dir() / CALIBRATION_FILE


def _scene(cuts: bool) -> PerceivedScene:
    regime = robot_regime() if cuts else replace(robot_regime(), spheres=None, cylinders=None)
    scenes, _ = generate_robot_scenes(104, 3, queries_per_scene=0, regime=regime)
    return scenes[2]


def _shared(scene: PerceivedScene) -> list[tuple[str, ...]]:
    """The nouns of the objects of each percept holding more than one (sorted)."""
    nouns = {o.id: o.noun for o in scene.truth.objects}
    groups = [sorted(nouns[t] for t in scene.represented(p.id)) for p in scene.percepts.objects]
    return sorted(tuple(g) for g in groups if len(g) > 1)


@pytest.mark.skipif(
    not ((TRAIN / "manifest.json").is_file() and CALIBRATION.is_file()), reason="tabletop datasets not generated"
)
def test_the_cuts_give_a_ball_and_a_cylinder_percepts_of_their_own() -> None:
    before, after = _scene(cuts=False), _scene(cuts=True)
    assert _shared(before) == [("ball", "cylinder"), ("box", "cylinder")]
    assert _shared(after) == []
    assert after.fragments == 0 and after.unmatched == 0
    interp = _model().interpret(after.percepts)
    hosts = after.hosts()
    freed = [o for o in after.truth.objects if before.represented(before.hosts()[o.id]) != {o.id}]
    assert sorted(o.noun for o in freed) == ["ball", "box", "cylinder", "cylinder"]
    assert all(interp.object(hosts[o.id]).noun == o.noun for o in freed)


def _model() -> TabletopWebModel:
    train = load_tabletop_dataset(TRAIN)
    return refit_on_percepts(TabletopWebModel.from_dataset(train), train.objects, load_calibration(CALIBRATION))


@pytest.mark.skipif(
    not ((TRAIN / "manifest.json").is_file() and CALIBRATION.is_file()), reason="tabletop datasets not generated"
)
@pytest.mark.parametrize(
    "cut, seed, pair",
    [("plates", 124, ("plate", "tool")), ("seams", 154, ("box", "cup"))],
    ids=["plate cut: a tool against a plate", "seam cut: a square cup on a box"],
)
def test_a_later_cut_gives_two_objects_sharing_a_percept_one_each(cut: str, seed: int, pair: tuple[str, str]) -> None:
    def scene(with_cut: bool) -> PerceivedScene:
        regime = robot_regime() if with_cut else replace(robot_regime(), **{cut: None})
        return generate_robot_scenes(seed, 1, queries_per_scene=0, regime=regime)[0][0]

    before, after = scene(with_cut=False), scene(with_cut=True)
    assert _shared(before) == [pair]
    assert _shared(after) == []
    assert after.fragments == 0 and after.unmatched == 0
    interp = _model().interpret(after.percepts)
    hosts = after.hosts()
    freed = [o for o in after.truth.objects if before.represented(before.hosts()[o.id]) != {o.id}]
    assert sorted(o.noun for o in freed) == list(pair)
    assert all(interp.object(hosts[o.id]).noun == o.noun for o in freed)
