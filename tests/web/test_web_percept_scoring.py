"""The robot regime's scoring rule: percepts matched to true objects by point-ownership majority."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.tabletop_data import Axis, FrozenMap, Scene, SceneObject, ScenePair
from semantic_map.tabletop_data.percepts import PerceivedScene
from semantic_map.web.percept_scoring import answer_as_objects, score_perceived_scene

NEITHER = {a: "neither" for a in Axis}


def _obj(oid: int, noun: str) -> SceneObject:
    return SceneObject(oid, noun, FrozenMap({}), (0.0, 0.0, 0.0), np.zeros(91))


def _pair(a: int, b: int, **axes: str) -> ScenePair:
    return ScenePair(
        a, b, FrozenMap({**NEITHER, **{Axis(k): v for k, v in axes.items()}}), np.zeros(135), np.zeros(135)
    )


def _scene() -> PerceivedScene:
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


class _Reading:
    def __init__(self, noun: str) -> None:
        self.noun = noun


class _Interp:
    """A stand-in interpretation: decided nouns per percept and "a REL b" values."""

    def __init__(self, nouns: dict[int, str], values: dict[tuple[int, str, int], str]) -> None:
        self.nouns, self.values = nouns, values

    def object(self, pid: int) -> _Reading:
        return _Reading(self.nouns[pid])

    def value(self, a: int, axis: str, b: int) -> str:
        return self.values.get((a, axis, b), "neither")


def test_hosts_follow_the_majority_of_an_objects_pixels() -> None:
    s = _scene()
    assert s.hosts() == {10: 0, 11: 0, 12: 1, 13: None}  # 11's 5 pixels in percept 2 do not make it the host
    assert s.represented(0) == {10, 11} and s.represented(2) == frozenset()
    assert (s.merged, s.fragments, s.unmatched) == (1, 1, 1)


def test_merged_split_and_unmatched_objects_are_scored_by_the_rule() -> None:
    s = _scene()
    interp = _Interp({0: "box", 1: "cup", 2: "ball"}, {(0, "lateral", 1): "left"})
    nouns, rel_ok, rel_n, q_ok, wrong = score_perceived_scene(interp, s, [], None, None, True)  # type: ignore[arg-type]
    # box right (host 0 is a box), ball wrong (its host is the box), cup right (fragment 2 is not scored), plate
    # unmatched: 2 of 4
    assert nouns == 2
    assert rel_n == 18
    # (10, 11) share percept 0: neither on every axis -> vertical wrong, lateral and depth right (2);
    # (10, 12) and (11, 12) read percepts 0 and 1: "left" and neither elsewhere, all right (6);
    # the three pairs with the unmatched plate: 0 of 9
    assert rel_ok == 8
    assert (q_ok, wrong) == (0, [])


def test_an_answer_naming_a_fragment_is_not_the_object() -> None:
    s = _scene()
    assert answer_as_objects(s, [1]) == {12}
    assert answer_as_objects(s, [0]) == {10, 11}  # a merged percept stands for both of its objects
    assert answer_as_objects(s, [2]) == {-3}  # a fragment: a spurious object, never equal to a true answer set


def test_owners_must_name_the_percepts_and_true_objects() -> None:
    s = _scene()
    with pytest.raises(InputError, match="owners name objects"):
        PerceivedScene(s.percepts, s.truth, FrozenMap({0: {99: 1}, 1: {}, 2: {}}), s.visible)
    with pytest.raises(InputError, match="owners name percepts"):
        PerceivedScene(s.percepts, s.truth, FrozenMap({0: {10: 1}}), s.visible)
