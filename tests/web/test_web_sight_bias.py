"""The line-of-sight bias of percept centres: the correction, its fit, and the relation unaries that read it."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from percept_fixtures import perceived_scene

from semantic_map.errors import InputError
from semantic_map.tabletop_data import FrozenMap, default_dataset_dir, load_tabletop_dataset
from semantic_map.web import TabletopWebModel
from semantic_map.web.robot_calibration import CalibrationPercept, calibration_percepts, refit_on_percepts
from semantic_map.web.scene_evidence import SceneEvidence
from semantic_map.web.sight_bias import SightBias, fit_sight_bias, sight_directions

DATA = default_dataset_dir()
NOUNS = ("box", "ball", "cylinder", "cup", "plate", "tool")


def _relative(centres: np.ndarray) -> np.ndarray:
    return centres[:, None, :] - centres[None, :, :]


def test_a_ball_seen_in_front_is_moved_back_along_its_line_of_sight() -> None:
    # a ball straight ahead at 0.8 m, a box at 0.9 m; the ball's centre reads 5 mm near, the box's true
    centres = np.array([[0.8, 0.0, 0.85], [0.9, 0.0, 0.85]])
    bias = SightBias(NOUNS, (0.0, -0.005, 0.0, 0.0, 0.0, 0.0))
    p = np.zeros((2, 6))
    p[0, 1], p[1, 0] = 1.0, 1.0
    got = bias.corrected_relative_xyz(_relative(centres), centres, p)
    assert got[0, 1] == pytest.approx([-0.095, 0.0, 0.0])  # the ball was 10 cm in front, it is 9.5 cm
    assert got[1, 0] == pytest.approx([0.095, 0.0, 0.0])
    # off to the side the pull follows the ray: a ball at 45 degrees moves back along (1, 1) / sqrt 2
    centres[0, :2] = [0.6, 0.6]
    got = bias.corrected_relative_xyz(_relative(centres), centres, p)
    assert got[0, 1, :2] - _relative(centres)[0, 1, :2] == pytest.approx([0.005 / np.sqrt(2)] * 2)
    # under an uncertain noun the pull is the expected one: half ball, half box -> 2.5 mm
    p[0] = [0.5, 0.5, 0, 0, 0, 0]
    centres[0, :2] = [0.8, 0.0]
    got = bias.corrected_relative_xyz(_relative(centres), centres, p)
    assert got[0, 1, 0] == pytest.approx(-0.1 + 0.0025)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0.4, 1.2), st.floats(-0.5, 0.5), st.floats(0.7, 1.0)), min_size=2, max_size=6),
    st.lists(st.floats(-0.01, 0.01), min_size=6, max_size=6),
    st.integers(0, 2**31 - 1),
)
def test_the_correction_keeps_pairs_antisymmetric_and_heights_alone(
    xyz: list[tuple[float, float, float]], bias_m: list[float], seed: int
) -> None:
    centres = np.asarray(xyz)
    n = len(centres)
    p = np.random.default_rng(seed).dirichlet(np.ones(6), size=n)
    got = SightBias(NOUNS, tuple(bias_m)).corrected_relative_xyz(_relative(centres), centres, p)
    assert np.allclose(got, -got.transpose(1, 0, 2))
    assert np.allclose(got[:, :, 2], _relative(centres)[:, :, 2])  # "on" is contact, not centres: z untouched
    # it is the difference of corrected centres
    pull = (p @ np.asarray(bias_m))[:, None] * sight_directions(centres)
    moved = centres.copy()
    moved[:, :2] -= pull
    assert np.allclose(got, _relative(moved))


def test_the_fit_is_the_median_pull_along_the_sight_line_per_noun() -> None:
    rng = np.random.default_rng(3)
    n = 41
    centres = np.column_stack([rng.uniform(0.5, 1.1, n), rng.uniform(-0.4, 0.4, n), np.full(n, 0.85)])
    u = sight_directions(centres)
    pull = np.where(np.arange(n) < 21, -0.005, -0.001)  # balls 5 mm near, boxes 1 mm
    pull[0] = 0.2  # one badly segmented ball: the median ignores it
    across = rng.normal(0, 0.003, n)[:, None] * np.column_stack([-u[:, 1], u[:, 0]])  # across the ray: not a pull
    offsets = np.column_stack([pull[:, None] * u + across, rng.normal(0.005, 0.001, n)])
    nouns = ["ball"] * 21 + ["box"] * 20
    got = fit_sight_bias(nouns, centres, offsets, NOUNS).as_dict()
    assert got["ball"] == pytest.approx(-0.005) and got["box"] == pytest.approx(-0.001)
    assert got["cup"] == 0.0  # no percepts: no correction


def test_a_size_dependent_pull_is_linear_in_the_dimensions_and_clipped() -> None:
    # a ball pulls 1 mm plus a tenth of its height; a box a constant 2 mm; the ball's pull never passes 8 mm
    slopes = ((0.0, 0.0, 0.0), (0.0, -0.1, 0.0)) + ((0.0, 0.0, 0.0),) * 4
    bounds = ((-1.0, 1.0), (-0.008, 0.0)) + ((-1.0, 1.0),) * 4
    bias = SightBias(NOUNS, (-0.002, -0.001, 0.0, 0.0, 0.0, 0.0), slopes, bounds)
    dims = np.array([[0.05, 0.04, 0.05], [0.1, 0.1, 0.1]])  # a 4 cm ball, a 10 cm one
    got = bias.pulls_m(dims, 2)
    assert got[:, 0] == pytest.approx([-0.002, -0.002])
    assert got[:, 1] == pytest.approx([-0.001 - 0.004, -0.008])  # 11 mm clipped to 8
    # the correction reads them under the noun probabilities, along each percept's line of sight
    centres = np.array([[0.8, 0.0, 0.85], [1.0, 0.0, 0.85]])
    p = np.array([[0.0, 1.0, 0, 0, 0, 0], [0.5, 0.5, 0, 0, 0, 0]])
    rel = bias.corrected_relative_xyz(_relative(centres), centres, p, dims)
    assert rel[0, 1, 0] == pytest.approx(-0.2 - (-0.005 - 0.5 * (-0.002 - 0.008)))
    with pytest.raises(InputError, match="pass the percepts' dimensions_whd"):
        bias.corrected_relative_xyz(_relative(centres), centres, p)


def test_the_size_fit_recovers_a_linear_pull_and_shrugs_off_outliers() -> None:
    rng = np.random.default_rng(5)
    n = 120
    centres = np.column_stack([rng.uniform(0.5, 1.1, n), rng.uniform(-0.4, 0.4, n), np.full(n, 0.85)])
    u = sight_directions(centres)
    size = rng.uniform(0.02, 0.1, n)
    dims = np.column_stack([size, size, size]) + rng.normal(0, 0.001, (n, 3))
    pull = -0.001 - 0.1 * size + rng.normal(0, 0.0003, n)  # balls: a tenth of their size
    pull[:5] = 0.05  # five badly segmented ones
    offsets = np.column_stack([pull[:, None] * u, np.zeros(n)])
    nouns = ["ball"] * 100 + ["box"] * 20
    pull[100:] = -0.002  # boxes: constant
    offsets[100:, :2] = -0.002 * u[100:]
    bias = fit_sight_bias(nouns, centres, offsets, NOUNS, dims)
    pred = bias.pulls_m(np.array([[0.05, 0.05, 0.05]]), 1)[0]
    assert pred[NOUNS.index("ball")] == pytest.approx(-0.006, abs=3e-4)
    assert pred[NOUNS.index("box")] == pytest.approx(-0.002, abs=2e-4)
    assert pred[NOUNS.index("cup")] == 0.0  # no percepts, no pull
    # clipped to the noun's percentiles: a 30 cm ball is not pulled 3 cm
    assert bias.pulls_m(np.full((1, 3), 0.3), 1)[0, 1] >= np.percentile(pull[5:100], 1) - 1e-12
    # 19 percepts of a noun, under min_percepts = 20: their median pull, no size term
    few = ["ball"] * 100 + ["cup"] * 19
    median_only = fit_sight_bias(few, centres[:119], offsets[:119], NOUNS, dims[:119], min_percepts=20)
    assert median_only.per_dimension[NOUNS.index("cup")] == (0.0, 0.0, 0.0)
    assert median_only.bias_m[NOUNS.index("cup")] == pytest.approx(-0.002)


def test_bad_inputs_are_named() -> None:
    with pytest.raises(InputError, match="one finite bias per noun"):
        SightBias(NOUNS, (0.0,))
    with pytest.raises(InputError, match="camera's foot"):
        sight_directions(np.array([[0.0, 0.0, 0.8]]))
    bias = SightBias(NOUNS, (0.0,) * 6)
    with pytest.raises(InputError, match=r"noun probabilities \(2, 6\)"):
        bias.corrected_relative_xyz(np.zeros((2, 2, 3)), np.ones((2, 3)), np.ones((2, 5)) / 5)
    with pytest.raises(InputError, match=r"3 finite slopes \(width, height, depth\) per noun \(6\)"):
        SightBias(NOUNS, (0.0,) * 6, ((0.0, 0.0),) * 6)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"one \(low, high\) pair with low <= high"):
        SightBias(NOUNS, (0.0,) * 6, (), ((0.01, -0.01),) * 6)
    with pytest.raises(InputError, match=r"dimensions_whd must be \(2, 3\) metres"):
        SightBias(NOUNS, (0.0,) * 6, ((0.0, 0.0, 0.0),) * 6).pulls_m(np.zeros((3, 3)), 2)
    with pytest.raises(InputError, match=r"\(n, 3\) dimensions for 2 percepts"):
        fit_sight_bias(["ball", "box"], np.ones((2, 3)), np.ones((2, 3)), NOUNS, np.ones((2, 2)))
    with pytest.raises(InputError, match=r"\(n, 3\) centres and offsets for 2 percepts"):
        fit_sight_bias(["ball", "box"], np.ones((2, 3)), np.ones((3, 3)), NOUNS)


def test_calibration_percepts_record_their_centre_offset() -> None:
    s = perceived_scene()  # percept 1 is all of the cup, object 12
    entity = np.zeros(91)
    entity[:3] = [0.71, -0.02, 0.88]
    seen = tuple(replace(o, entity=entity) if o.id == 1 else o for o in s.percepts.objects)
    truth = tuple(replace(o, position=(0.7, 0.0, 0.86)) if o.id == 12 else o for o in s.truth.objects)
    s = replace(s, percepts=replace(s.percepts, objects=seen), truth=replace(s.truth, objects=truth))
    (cup,) = calibration_percepts([s])
    assert cup.centre_offset_m == pytest.approx([0.01, -0.02, 0.02])


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")
def test_the_relation_unaries_read_the_corrected_centres() -> None:
    ds = load_tabletop_dataset(DATA)
    model = TabletopWebModel.from_dataset(ds)
    scene = next(s for s in ds.scenes if len(s.objects) >= 4)
    ev = SceneEvidence.from_scene(scene)
    plain = model.detectors.unaries(ev)
    # percepts of one made-up object per noun, each centre read 8 mm nearer than it is (along its sight line)
    train = [o for o in ds.objects if o.split == "train"]
    fake = []
    for k, o in enumerate(train[:30]):
        c = np.array([0.8, 0.1 * (k % 5 - 2), 0.85])
        entity = np.asarray(o.entity, dtype=np.float64).copy()
        entity[:3] = c
        fake.append(
            CalibrationPercept(
                o.noun, FrozenMap(dict(o.adjectives)), entity, k, np.r_[-0.008 * sight_directions(c[None])[0], 0.0]
            )
        )
    refit_on_percepts(model, ds.objects, fake, temperature_folds=0)
    bias = model.detectors.sight_bias_
    assert bias is not None and all(
        b == pytest.approx(-0.008) for n, b in bias.as_dict().items() if n in {o.noun for o in train[:30]}
    )
    got = model.detectors.unaries(ev)
    # the oracle: the same detectors on pair features whose relative xyz was corrected by hand
    noun_p = np.exp(got.noun - got.noun.max(axis=1, keepdims=True))
    noun_p /= noun_p.sum(axis=1, keepdims=True)
    pf = np.array(ev.pair_features)
    pf[:, :, 0:3] = bias.corrected_relative_xyz(pf[:, :, 0:3], ev.entity[:, 0:3], noun_p, ev.entity[:, 3:6])
    model.detectors.sight_bias_ = None
    oracle = model.detectors.unaries(SceneEvidence(ev.object_ids, ev.entity, pf, ev.effects))
    for axis in got.relation:
        assert np.allclose(got.relation[axis], oracle.relation[axis])
    assert any(not np.allclose(got.relation[a], plain.relation[a]) for a in got.relation)
    # percepts without offsets (an older file) leave the centres as they are
    refit_on_percepts(
        model,
        ds.objects,
        [CalibrationPercept(p.noun, p.adjectives, p.entity, p.object_id) for p in fake],
        temperature_folds=0,
    )
    assert model.detectors.sight_bias_ is None
