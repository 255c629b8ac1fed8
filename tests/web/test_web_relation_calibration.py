"""Calibration pairs (which pairs, their truth, the file) and the horizontal relation laws refitted on them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from semantic_map.errors import DataFormatError, InputError, ModelError
from semantic_map.tabletop_data import (
    Axis,
    FrozenMap,
    Scene,
    SceneObject,
    ScenePair,
    default_dataset_dir,
    load_tabletop_dataset,
    spatial_vector,
)
from semantic_map.tabletop_data.percepts import PerceivedScene
from semantic_map.web import LogisticCalibrator, TabletopWebModel
from semantic_map.web.calibration_file import (
    CalibrationPair,
    CalibrationPercept,
    calibration_pairs,
    calibration_percepts,
    dump_calibration,
    load_calibration_file,
)
from semantic_map.web.relation_calibration import calibration_pair_features, refit_relation_laws
from semantic_map.web.sight_bias import SightBias

DATA = default_dataset_dir()
NEITHER = {a: "neither" for a in Axis}


def _obj(oid: int, noun: str, y_m: float = 0.0) -> SceneObject:
    entity = np.zeros(91)
    entity[:3] = (0.7, y_m, 0.78)
    return SceneObject(oid, noun, FrozenMap({}), (0.7, y_m, 0.78), entity)


def _scene() -> PerceivedScene:
    """Three objects each in a percept of its own (percept ids 0-2 show objects 20, 21, 22; the truth stores the
    pair of 22 and 20 with 22 first), and percept 3 a fragment of object 21."""
    truth = Scene(
        "t",
        False,
        0,
        (_obj(20, "box", 0.1), _obj(21, "cup"), _obj(22, "ball", -0.1)),
        (
            ScenePair(20, 21, FrozenMap({**NEITHER, Axis.LATERAL: "left"}), np.zeros(135), np.zeros(135)),
            ScenePair(21, 22, FrozenMap({**NEITHER, Axis.LATERAL: "left"}), np.zeros(135), np.zeros(135)),
            ScenePair(22, 20, FrozenMap({**NEITHER, Axis.LATERAL: "right"}), np.zeros(135), np.zeros(135)),
        ),
    )
    percepts = Scene("t", False, 0, (_obj(0, "box", 0.1), _obj(1, "cup"), _obj(2, "ball", -0.1), _obj(3, "cup")), ())
    owners = FrozenMap(
        {0: FrozenMap({20: 400}), 1: FrozenMap({21: 300}), 2: FrozenMap({22: 90}), 3: FrozenMap({21: 20})}
    )
    return PerceivedScene(percepts, truth, owners, FrozenMap({20: 1.0, 21: 1.0, 22: 1.0}))


def test_pairs_are_the_one_object_percepts_of_a_scene_with_their_truth_first_to_second() -> None:
    s = _scene()
    percepts = calibration_percepts([s, s])
    pairs = calibration_pairs([s, s])
    assert [p.object_id for p in percepts] == [20, 21, 22, 20, 21, 22]  # the fragment (percept 3) is not one
    assert [(q.first, q.second) for q in pairs] == [(0, 1), (0, 2), (1, 2), (3, 4), (3, 5), (4, 5)]
    assert pairs[0].axes["lateral"] == "left" and pairs[1].axes["lateral"] == "left"  # 20 left of 22: read back
    assert pairs[2].axes == {"vertical": "neither", "lateral": "left", "depth": "neither"}
    assert [(q.first, q.second) for q in calibration_pairs([s], start=10)] == [(10, 11), (10, 12), (11, 12)]
    with pytest.raises(InputError, match="start must be >= 0"):
        calibration_pairs([s], start=-1)


def test_the_file_carries_the_pairs_and_names_a_bad_one(tmp_path: Path) -> None:
    s = _scene()
    percepts, pairs = calibration_percepts([s]), calibration_pairs([s])
    path = tmp_path / "robot_calibration.json"
    path.write_text(json.dumps(dump_calibration(percepts, [5001], pairs)))
    back = load_calibration_file(path)
    assert back.seeds == (5001,) and len(back.percepts) == 3
    assert [(q.first, q.second, dict(q.axes)) for q in back.pairs] == [(q.first, q.second, dict(q.axes)) for q in pairs]
    old = dump_calibration(percepts, [5001], pairs)
    old["format"] = "semantic_map.tabletop_robot_calibration/3"  # before pairs: read, none taken
    path.write_text(json.dumps(old))
    assert load_calibration_file(path).pairs == ()
    for row, message in (
        ([0, 3, "neither", "left", "neither"], r"pairs\[0\].*indices in 0..2"),
        ([1, 1, "neither", "left", "neither"], r"pairs\[0\].*two distinct"),
        ([0, 1, "neither", "behind", "neither"], r"pairs\[0\].*lateral 'behind' is not one of"),
        ([0, 1, "left"], r"pairs\[0\].*expected \[first, second, vertical, lateral, depth\]"),
    ):
        doc = dump_calibration(percepts, [5001], pairs)
        doc["pairs"] = [row]
        path.write_text(json.dumps(doc))
        with pytest.raises(DataFormatError, match=message):
            load_calibration_file(path)


def test_refit_concept_finds_the_law_of_its_instances() -> None:
    rng = np.random.default_rng(3)
    cal = LogisticCalibrator(l2=1e-6).fit(rng.normal(size=(40, 2)), rng.random((40, 2)) < 0.5)
    d = rng.uniform(0.0, 4.0, 4000)
    y = rng.random(4000) < 1.0 / (1.0 + np.exp(-(6.0 - 3.0 * d)))  # P = 0.5 at d = 2, slope -3
    before = cal.coef_[0]
    cal.refit_concept(1, d, y)
    assert cal.coef_[0] == before  # the other concept keeps its law
    assert cal.coef_[1] == pytest.approx(-3.0, rel=0.15)
    assert -cal.intercept_[1] / cal.coef_[1] == pytest.approx(2.0, abs=0.05)
    with pytest.raises(InputError, match="members and non-members"):
        cal.refit_concept(1, d, np.ones(4000, dtype=bool))
    with pytest.raises(InputError, match="concept column 2"):
        cal.refit_concept(2, d, y)
    shared = LogisticCalibrator(shared=True).fit(rng.normal(size=(40, 2)), rng.random((40, 2)) < 0.5)
    with pytest.raises(ModelError, match="shared law"):
        shared.refit_concept(0, d, y)


def test_shifts_are_what_the_correction_takes_back() -> None:
    bias = SightBias(("ball", "box"), (0.006, 0.001), ((0.0, 0.05, 0.0), (0.0, 0.0, 0.0)))
    centres = np.array([[0.8, 0.2, 0.8], [0.6, -0.1, 0.8], [0.9, 0.0, 0.8]])
    p = np.array([[1.0, 0.0], [0.3, 0.7], [0.0, 1.0]])
    dims = np.array([[0.06, 0.06, 0.06], [0.1, 0.1, 0.1], [0.1, 0.2, 0.1]])
    shift = bias.shifts_m(centres, p, dims)
    for i in range(3):  # by hand: the expected pull along the unit horizontal sight direction
        pull = p[i, 0] * (0.006 + 0.05 * dims[i, 1]) + p[i, 1] * 0.001
        assert np.allclose(shift[i], pull * centres[i, :2] / np.linalg.norm(centres[i, :2]))
    rel = centres[:, None, :] - centres[None, :, :]
    got = bias.corrected_relative_xyz(rel, centres, p, dims)
    assert np.allclose(got[:, :, :2], rel[:, :, :2] - (shift[:, None, :] - shift[None, :, :]))
    assert np.allclose(got[:, :, 2], rel[:, :, 2])


def _percepts_in_a_row(rng: np.random.Generator, n: int, template: np.ndarray) -> list[CalibrationPercept]:
    out = []
    for k in range(n):
        entity = template.copy()
        entity[:3] = (0.7, rng.uniform(-0.25, 0.25), 0.78)
        out.append(CalibrationPercept("box", FrozenMap({}), entity, k, np.zeros(3)))
    return out


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")
def test_the_lateral_laws_learn_the_margin_of_the_pairs_truth() -> None:
    ds = load_tabletop_dataset(DATA)
    model = TabletopWebModel.from_dataset(ds)
    det, voc = model.detectors, model.detectors.vocabulary
    rel = det.relations_
    left, front = voc.spatial_relations.index("left"), voc.spatial_relations.index("in_front_of")

    def p_left(dy_m: float) -> float:
        x = np.zeros((1, voc.spatial_length))
        x[0, 1] = dy_m
        return float(np.exp(rel.log_proba(x[:, det.spatial_columns_])[0][0, left]))

    percepts = _percepts_in_a_row(np.random.default_rng(7), 60, np.asarray(ds.objects[0].entity, dtype=np.float64))
    margin = 0.06  # not the formations' 4 cm: the laws must come from the pairs
    pairs = []
    for a in range(len(percepts)):
        for b in range(a + 1, len(percepts)):
            dy = percepts[a].entity[1] - percepts[b].entity[1]
            lateral = "left" if dy > margin else "right" if dy < -margin else "neither"
            axes = {"vertical": "neither", "lateral": lateral, "depth": "neither"}
            pairs.append(CalibrationPair(a, b, FrozenMap(axes)))
    front_law = (rel.calibrator_.intercept_[front], rel.calibrator_.coef_[front])
    assert p_left(0.05) > 0.8  # the formations' law: 5 cm is left
    laws = refit_relation_laws(model, percepts, pairs)
    assert sorted(laws) == ["left", "right"]  # no pair stands in front of another: the depth laws stay
    assert (rel.calibrator_.intercept_[front], rel.calibrator_.coef_[front]) == front_law
    assert p_left(0.05) < 0.2 and p_left(0.07) > 0.8  # the pairs' margin, 6 cm
    # the features are the pairs' spatial vectors, both orders
    feats, axes = calibration_pair_features(model, percepts, pairs[:1])
    assert np.allclose(feats[0], spatial_vector(percepts[0].entity[:66], percepts[1].entity[:66]))
    assert np.allclose(feats[1], spatial_vector(percepts[1].entity[:66], percepts[0].entity[:66]))
    assert axes[1]["lateral"] == {"left": "right", "right": "left", "neither": "neither"}[axes[0]["lateral"]]
    with pytest.raises(InputError, match=r"outside 0\.\.59"):
        refit_relation_laws(model, percepts, [CalibrationPair(0, 60, FrozenMap(pairs[0].axes))])
