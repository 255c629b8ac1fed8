"""The robot regime's scoring rule: percepts matched to true objects by point-ownership majority."""

from __future__ import annotations

import pytest
from percept_fixtures import perceived_scene

from semantic_map.errors import InputError
from semantic_map.tabletop_data import FrozenMap
from semantic_map.tabletop_data.percepts import PerceivedScene
from semantic_map.web.percept_scoring import answer_as_objects, score_perceived_scene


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
    s = perceived_scene()
    assert s.hosts() == {10: 0, 11: 0, 12: 1, 13: None}  # 11's 5 pixels in percept 2 do not make it the host
    assert s.represented(0) == {10, 11} and s.represented(2) == frozenset()
    assert (s.merged, s.fragments, s.unmatched) == (1, 1, 1)


def test_merged_split_and_unmatched_objects_are_scored_by_the_rule() -> None:
    s = perceived_scene()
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
    s = perceived_scene()
    assert answer_as_objects(s, [1]) == {12}
    assert answer_as_objects(s, [0]) == {10, 11}  # a merged percept stands for both of its objects
    assert answer_as_objects(s, [2]) == {-3}  # a fragment: a spurious object, never equal to a true answer set


def test_owners_must_name_the_percepts_and_true_objects() -> None:
    s = perceived_scene()
    with pytest.raises(InputError, match="owners name objects"):
        PerceivedScene(s.percepts, s.truth, FrozenMap({0: {99: 1}, 1: {}, 2: {}}), s.visible)
    with pytest.raises(InputError, match="owners name percepts"):
        PerceivedScene(s.percepts, s.truth, FrozenMap({0: {10: 1}}), s.visible)
