"""Robot-regime scenes: fresh unseen objects, segments of the perception pipeline itself (a stack merges into
one percept and is scored so), occlusion measured against each object's own silhouette."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.sim.tabletop.generate import default_test_objects
from semantic_map.sim.tabletop.layout import Slot
from semantic_map.sim.tabletop.objects import build_catalogue
from semantic_map.sim.tabletop.robot_scenes import RobotRegime, build_robot_scene, fresh_objects
from semantic_map.tabletop_data import Axis

REGIME = RobotRegime()


def _geometry(s: object) -> tuple[float, ...]:
    return (s.length_m, s.width_m, s.height_m, s.stiffness_n_per_m)  # type: ignore[attr-defined]


def test_fresh_objects_are_new_instances_of_every_noun() -> None:
    a, b = fresh_objects(7), fresh_objects(8)
    assert a == fresh_objects(7)  # same seed, same objects
    seen = {_geometry(s) for s in build_catalogue(0)}  # the training catalogue
    assert not seen & {_geometry(s) for s in a}
    assert {_geometry(s) for s in a} != {_geometry(s) for s in b}
    nouns = [s.noun for s in a]
    assert all(nouns.count(n) == 10 for n in set(nouns)) and len(set(nouns)) == 6


def test_regime_parameters_are_checked() -> None:
    with pytest.raises(InputError, match="min"):
        RobotRegime(min_objects=9, max_objects=6)
    with pytest.raises(InputError, match="max_hidden_fraction"):
        RobotRegime(max_hidden_fraction=1.0)


def _stack_layout() -> tuple[list, list[Slot]]:  # type: ignore[type-arg]
    objs = default_test_objects(0) + fresh_objects(3)
    box = next(s for s in objs if s.noun == "box" and min(s.length_m, s.width_m) >= 0.06 and s.height_m < 0.09)
    ball = next(s for s in objs if s.noun == "ball" and s.width_m < 0.06)
    cup = next(s for s in objs if s.noun == "cup")
    tool = next(s for s in objs if s.noun == "tool")
    return [box, ball, cup, tool], [
        Slot("box", free=True),
        Slot("ball", on=0),
        Slot("cup", free=True),
        Slot("tool", free=True),
    ]


def _build(regime: RobotRegime) -> object:
    specs, slots = _stack_layout()
    for attempt in range(6):
        scene = build_robot_scene("stack", specs, slots, 5, attempt, regime)
        if scene is not None:
            return scene
    pytest.fail("no acceptable layout of the stack in 6 attempts")


def test_a_stack_is_one_dbscan_percept_unless_split() -> None:
    specs, _ = _stack_layout()
    box, ball, cup, tool = (s.id for s in specs)
    # DBSCAN alone (the ball cut would part this small ball from the box's top by itself)
    merged = _build(RobotRegime(stacks=None, convexity=None, amodal=None, spheres=None, cylinders=None))
    assert merged.truth.pair(ball, box).value(Axis.VERTICAL, ball) == "on"  # type: ignore[attr-defined]
    hosts = merged.hosts()  # type: ignore[attr-defined]
    assert hosts[ball] == hosts[box] is not None  # the ball touches the box's top: DBSCAN joins them
    assert merged.represented(hosts[box]) == {box, ball} and merged.merged == 1  # type: ignore[attr-defined]
    assert len({hosts[box], hosts[cup], hosts[tool]}) == 3  # the free-standing objects stay apart
    assert all(0.5 <= merged.visible[o] <= 1.0 + 1e-9 for o in (box, cup, tool))  # type: ignore[attr-defined]
    for p in merged.percepts.objects:  # type: ignore[attr-defined]
        assert p.entity.shape == (91,) and np.all(np.isfinite(p.entity))
    stack = merged.percepts.object(hosts[box])  # type: ignore[attr-defined]
    assert stack.position[2] > merged.truth.object(box).position[2]  # type: ignore[attr-defined]
    split = _build(RobotRegime())  # the default: a stack split off its support's top
    hosts = split.hosts()  # type: ignore[attr-defined]
    assert len({hosts[box], hosts[ball], hosts[cup], hosts[tool]}) == 4 and split.merged == 0  # type: ignore[attr-defined]
    top = split.owners[hosts[ball]]  # type: ignore[attr-defined]
    assert top[ball] > 0.9 * sum(top.values())
