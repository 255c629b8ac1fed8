"""A hand-built robot-regime scene for the scoring and calibration tests."""

from __future__ import annotations

import numpy as np

from semantic_map.tabletop_data import Axis, FrozenMap, Scene, SceneObject, ScenePair
from semantic_map.tabletop_data.percepts import PerceivedScene

NEITHER = {a: "neither" for a in Axis}


def _obj(oid: int, noun: str) -> SceneObject:
    return SceneObject(oid, noun, FrozenMap({}), (0.0, 0.0, 0.0), np.zeros(91))


def _pair(a: int, b: int, **axes: str) -> ScenePair:
    return ScenePair(
        a, b, FrozenMap({**NEITHER, **{Axis(k): v for k, v in axes.items()}}), np.zeros(135), np.zeros(135)
    )


def perceived_scene() -> PerceivedScene:
    """Objects 10 (box) and 11 (ball on the box) merged into percept 0; object 12 (cup) split into percepts
    1 (its larger part) and 2; object 13 (plate) seen by no percept."""
    truth = Scene(
        "s",
        False,
        0,
        (_obj(10, "box"), _obj(11, "ball"), _obj(12, "cup"), _obj(13, "plate")),
        (
            _pair(10, 11, vertical="below"),
            _pair(10, 12, lateral="left"),
            _pair(10, 13),
            _pair(11, 12, lateral="left"),
            _pair(11, 13),
            _pair(12, 13, depth="in_front_of"),
        ),
    )
    percepts = Scene("s", False, 0, (_obj(0, "box"), _obj(1, "cup"), _obj(2, "cup")), ())
    owners = FrozenMap({0: FrozenMap({10: 300, 11: 120}), 1: FrozenMap({12: 200}), 2: FrozenMap({12: 80, 11: 5})})
    return PerceivedScene(percepts, truth, owners, FrozenMap({10: 1.0, 11: 0.9, 12: 0.7, 13: 0.0}))
