"""Records, loader, writers and the query truth of semantic_map.tabletop_data (pure, no simulator)."""

from __future__ import annotations

import itertools
import json
import pickle
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import DataFormatError, InputError
from semantic_map.tabletop_data import (
    AXIS_RELATIONS,
    NEITHER,
    Axis,
    Formation,
    FrozenMap,
    QueryForm,
    Scene,
    SceneObject,
    ScenePair,
    answer_pattern,
    dump_formations,
    dump_objects,
    dump_queries,
    dump_scenes,
    formations_from_json,
    json_text,
    load_tabletop_dataset,
    objects_from_json,
    parse_query_text,
    queries_from_json,
    query_text,
    relation_axis,
    scenes_from_json,
)
from semantic_map.vocabulary import load_tabletop_vocabulary

VOCAB = load_tabletop_vocabulary()
ADJ = {f"{a}|{b}": a for a, b in VOCAB.adjective_pairs}


def _vec(n: int, v: float) -> np.ndarray:
    a = np.full(n, v)
    a.flags.writeable = False
    return a


def _scene(nouns: list[str], rel: dict[tuple[int, int], dict[Axis, str]]) -> Scene:
    objs = tuple(SceneObject(i, n, FrozenMap(ADJ), (0.5, 0.0, 0.8), _vec(91, i)) for i, n in enumerate(nouns))
    pairs = []
    for i, j in itertools.combinations(range(len(nouns)), 2):
        axes = {a: NEITHER for a in Axis}
        axes.update(rel.get((i, j), {}))
        pairs.append(ScenePair(i, j, FrozenMap(axes), _vec(135, i), _vec(135, j)))
    return Scene("s", True, 7, objs, tuple(pairs))


# the Table V scene: ball 0 on box 1; cup 2 left of the box (and of the ball); cup 3 right of all three
TABLE_V = _scene(
    ["ball", "box", "cup", "cup"],
    {
        (0, 1): {Axis.VERTICAL: "on"},
        (0, 2): {Axis.LATERAL: "right"},
        (0, 3): {Axis.LATERAL: "left"},
        (1, 2): {Axis.LATERAL: "right"},
        (1, 3): {Axis.LATERAL: "left"},
        (2, 3): {Axis.LATERAL: "left"},
    },
)


def test_pair_value_reads_both_directions() -> None:
    p = TABLE_V.pair(0, 1)
    assert p.value(Axis.VERTICAL, 0) == "on"
    assert p.value(Axis.VERTICAL, 1) == "below"
    assert TABLE_V.holds(1, "below", 0) and not TABLE_V.holds(0, "below", 1)
    assert TABLE_V.holds(3, "right", 2) and TABLE_V.holds(2, "left", 3)
    assert np.array_equal(p.features_for(1), p.features_reversed)
    with pytest.raises(InputError, match="not in the pair"):
        p.value(Axis.VERTICAL, 3)


@pytest.mark.parametrize(
    ("text", "answer"),
    [
        ("Object(s) on the right of the box?", {3}),
        ("Object(s) behind the box?", set()),
        ("Box is on the right of what?", {2}),
        ("Box is in front of what?", set()),
        ("Box is below of what?", {0}),
        ("Cup that is on another object?", set()),
        ("Cup that is on the right of another object?", {3}),
        ("Ball that is behind the box?", set()),
    ],
)
def test_table_v_queries(text: str, answer: set[int]) -> None:
    _, first, rel, second, asked = parse_query_text(text)
    assert answer_pattern(TABLE_V.nouns, TABLE_V.holds, first, rel, second, asked) == answer


def _brute(scene: Scene, first: str | None, rel: str, second: str | None, asked: str) -> set[int]:
    out = set()
    for a, b in itertools.permutations([o.id for o in scene.objects], 2):
        nouns_ok = (first is None or scene.nouns[a] == first) and (second is None or scene.nouns[b] == second)
        if nouns_ok and scene.pair(a, b).value(relation_axis(rel), a) == rel:
            out.add(a if asked == "first" else b)
    return out


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.sampled_from(VOCAB.nouns), min_size=2, max_size=5),
    st.data(),
)
def test_answer_pattern_matches_brute_force(nouns: list[str], data: st.DataObject) -> None:
    rel = {}
    for i, j in itertools.combinations(range(len(nouns)), 2):
        axis = data.draw(st.sampled_from(list(Axis)))
        rel[(i, j)] = {axis: data.draw(st.sampled_from([*AXIS_RELATIONS[axis], NEITHER]))}
    scene = _scene(nouns, rel)
    first = data.draw(st.sampled_from([None, *VOCAB.nouns]))
    second = data.draw(st.sampled_from([None, *VOCAB.nouns]))
    r = data.draw(st.sampled_from(VOCAB.spatial_relations))
    asked = data.draw(st.sampled_from(["first", "second"]))
    assert answer_pattern(scene.nouns, scene.holds, first, r, second, asked) == _brute(scene, first, r, second, asked)


def test_query_text_round_trips_every_form() -> None:
    for rel in VOCAB.spatial_relations:
        for a, b in itertools.product(VOCAB.nouns, VOCAB.nouns):
            for form, first, second, asked in [
                (QueryForm.OBJECTS_REL_NOUN, None, b, "first"),
                (QueryForm.NOUN_IS_REL_WHAT, a, None, "second"),
                (QueryForm.NOUN_REL_ANOTHER, a, None, "first"),
                (QueryForm.NOUN_REL_NOUN, a, b, "first"),
            ]:
                assert parse_query_text(query_text(form, first, rel, second)) == (form, first, rel, second, asked)


def test_parse_rejects_unknown_wording_and_nouns() -> None:
    with pytest.raises(InputError, match="'Where is the cup\\?' is no Table V pattern"):
        parse_query_text("Where is the cup?")
    with pytest.raises(InputError, match="names no noun"):
        parse_query_text("Objects on another object?")
    with pytest.raises(InputError, match="not a noun"):
        parse_query_text("Spoon that is on the box?")


def test_json_round_trip_and_pickle() -> None:
    doc = dump_scenes([TABLE_V])
    back = scenes_from_json(json.loads(json_text(doc)))
    assert dump_scenes(back) == doc
    assert pickle.loads(pickle.dumps(back[0])).pair(0, 1).axes[Axis.VERTICAL] == "on"
    with pytest.raises(TypeError):
        back[0].pair(0, 1).axes[Axis.VERTICAL] = "below"  # type: ignore[index]


def test_loaders_name_the_bad_field() -> None:
    obj = {
        "id": 0,
        "noun": "box",
        "adjectives": ADJ,
        "split": "train",
        "entity": [0.0] * 91,
        "effects": {v: [0.0] * 66 for v in VOCAB.verbs},
    }
    assert objects_from_json([obj])[0].noun == "box"
    assert dump_objects(objects_from_json([obj]))[0]["entity"] == [0.0] * 91
    with pytest.raises(DataFormatError, match=r"\[0\]\.entity.*91 numbers"):
        objects_from_json([{**obj, "entity": [0.0] * 90}])
    with pytest.raises(DataFormatError, match=r"hard\|soft"):
        objects_from_json([{**obj, "adjectives": {**ADJ, "hard|soft": "squishy"}}])
    stacked = {"vertical": "on", "lateral": "neither", "depth": "neither"}
    with pytest.raises(DataFormatError, match="relation"):
        formations_from_json([{"first": 0, "second": 1, "relation": "inside", **stacked, "features": [0.0] * 135}])
    f = formations_from_json([{"first": 0, "second": 1, "relation": "on", **stacked, "features": [1.0] * 135}])
    assert dump_formations(f)[0]["relation"] == "on"
    with pytest.raises(DataFormatError, match="asked"):
        queries_from_json(
            [
                {
                    "id": "q",
                    "scene": "s",
                    "text": "t",
                    "form": "noun_rel_noun",
                    "first": "box",
                    "relation": "on",
                    "second": "cup",
                    "asked": "both",
                    "answer": [],
                }
            ]
        )
    q = queries_from_json(
        [
            {
                "id": "q",
                "scene": "s",
                "text": "t",
                "form": "noun_rel_noun",
                "first": "box",
                "relation": "on",
                "second": "cup",
                "asked": "first",
                "answer": [3, 1],
            }
        ]
    )
    assert q[0].answer == {1, 3} and q[0].target == "box" and q[0].reference == "cup"
    assert dump_queries(q)[0]["answer"] == [1, 3]


FORMATION = {
    "first": 3,
    "second": 7,
    "relation": "left",
    "vertical": "neither",
    "lateral": "left",
    "depth": "in_front_of",
    "features": [0.5] * 135,
}


def test_formation_axes_round_trip_through_json() -> None:
    f = formations_from_json([FORMATION])[0]
    assert f.relation == "left" and f.value(Axis.DEPTH) == "in_front_of" and f.value("vertical") == NEITHER
    assert f.relations == ("left", "in_front_of")
    dumped = dump_formations([f])[0]
    assert dumped == FORMATION
    again = formations_from_json(json.loads(json_text([dumped])))[0]
    assert dict(again.axes) == dict(f.axes) and np.array_equal(again.features, f.features)


@pytest.mark.parametrize("missing", ["vertical", "lateral", "depth"])
def test_a_formation_without_an_axis_is_a_format_error(missing: str) -> None:
    with pytest.raises(DataFormatError, match=rf"\[0\]\.{missing}.*missing"):
        formations_from_json([{k: v for k, v in FORMATION.items() if k != missing}])


def test_a_formation_must_hold_its_designed_relation_and_valid_states() -> None:
    with pytest.raises(DataFormatError, match=r"\[0\]\.lateral.*labelled 'left'"):
        formations_from_json([{**FORMATION, "lateral": "right"}])
    with pytest.raises(DataFormatError, match=r"\[0\]\.depth.*expected one of"):
        formations_from_json([{**FORMATION, "depth": "left"}])
    with pytest.raises(InputError, match="designed relation"):
        Formation(0, 1, "on", np.zeros(135), {Axis.VERTICAL: NEITHER, Axis.LATERAL: "left", Axis.DEPTH: NEITHER})


def test_an_old_format_dataset_is_refused_with_a_hint(tmp_path: Path) -> None:
    (tmp_path / "manifest.json").write_text(json.dumps({"format": "semantic_map.tabletop_dataset/1"}))
    with pytest.raises(DataFormatError, match=r"tabletop_dataset/2.*regenerate"):
        load_tabletop_dataset(tmp_path)
