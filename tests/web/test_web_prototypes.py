"""Prototypes ({+,-,*,0} per dimension, normalised distances) and the logistic calibration of distances."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError, ModelError
from semantic_map.web.calibration import ConceptDetector, LogisticCalibrator
from semantic_map.web.prototypes import FeatureScaler, PrototypeSet


def test_symbols_follow_the_thresholds() -> None:
    # four dimensions: high mean, low mean, near-zero mean (all tight), and a wide one
    x = np.array([[0.5, -0.5, 0.02, -1.0], [0.6, -0.4, -0.02, 1.0], [0.55, -0.45, 0.0, 0.0]])
    ps = PrototypeSet().fit(x, np.ones((3, 1), dtype=bool), ["c"])
    assert ps.prototype("c").symbols == "+-0*"
    np.testing.assert_array_equal(ps.prototype("c").relevant, [True, True, True, False])


def test_thresholds_are_parameters() -> None:
    x = np.array([[0.5, 0.0], [0.7, 0.0]])  # variance 0.01 on dim 0
    ps = PrototypeSet(mu_high=0.8, sigma2_high=0.005).fit(x, np.ones((2, 1), dtype=bool), ["c"])
    assert ps.prototype("c").symbols == "*0"


def test_distance_is_normalised_euclidean_over_relevant_dims() -> None:
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.normal(0.3, 0.05, size=(20, 3)), rng.normal(0, 2.0, size=(20, 2))], axis=1)
    ps = PrototypeSet().fit(x, np.ones((20, 1), dtype=bool), ["c"])
    p = ps.prototype("c")
    q = np.array([0.0, 1.0, 0.5, 100.0, -100.0])
    expected = np.sqrt(((q[:3] - x[:, :3].mean(axis=0)) ** 2).sum() / 3)
    assert p.distance(q)[0] == pytest.approx(expected)
    assert ps.distances(q[None])[0, 0] == pytest.approx(expected)
    q2 = q.copy()
    q2[3:] = 0.0  # irrelevant dimensions do not count
    assert ps.distances(q2[None])[0, 0] == pytest.approx(expected)


def test_fallback_keeps_least_variable_dims() -> None:
    rng = np.random.default_rng(1)
    x = rng.normal(0, [1.0, 3.0, 0.5], size=(50, 3))
    ps = PrototypeSet(min_relevant=1).fit(x, np.ones((50, 1), dtype=bool), ["c"])
    np.testing.assert_array_equal(ps.prototype("c").relevant, [False, False, True])


def test_scaler_minmax_maps_training_range_to_unit_interval() -> None:
    x = np.array([[0.0, 5.0, 1.0], [2.0, 7.0, 1.0], [1.0, 6.0, 1.0]])
    s = FeatureScaler("minmax").fit(x)
    z = s.transform(x)
    np.testing.assert_allclose(z.min(axis=0)[:2], [-1, -1])
    np.testing.assert_allclose(z.max(axis=0)[:2], [1, 1])
    np.testing.assert_allclose(z[:, 2], 0.0)  # constant dimension: only centred
    zs = FeatureScaler("zscore").fit(x).transform(x)
    np.testing.assert_allclose(zs[:, :2].std(axis=0), 1.0)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_distance_nonnegative_and_zero_at_mean(seed: int) -> None:
    rng = np.random.default_rng(seed)
    x = rng.normal(0, rng.uniform(0.01, 0.5, size=6), size=(15, 6))
    ps = PrototypeSet().fit(x, np.ones((15, 1), dtype=bool), ["c"])
    assert (ps.distances(rng.normal(size=(5, 6))) >= 0).all()
    assert ps.distances(ps.means_)[0, 0] == pytest.approx(0.0, abs=1e-12)


def test_calibrator_recovers_a_logistic_law() -> None:
    rng = np.random.default_rng(2)
    d = rng.uniform(0, 2, size=4000)
    p = 1 / (1 + np.exp(-(3.0 - 4.0 * d)))
    y = rng.random(4000) < p
    cal = LogisticCalibrator(l2=0.0).fit(d[:, None], y[:, None])
    assert cal.coef_[0] == pytest.approx(-4.0, rel=0.15)
    assert cal.intercept_[0] == pytest.approx(3.0, rel=0.15)
    lp, lq = cal.log_proba(np.array([[0.1], [1.9]]))
    np.testing.assert_allclose(np.exp(lp) + np.exp(lq), 1.0)
    assert np.exp(lp[0, 0]) > 0.9 > 0.1 > np.exp(lp[1, 0])


def test_calibrator_finite_on_separable_data() -> None:
    d = np.array([[0.1], [0.2], [0.3], [1.0], [1.1], [1.2]])
    y = np.array([[1], [1], [1], [0], [0], [0]], dtype=bool)
    cal = LogisticCalibrator(l2=0.01).fit(d, y)
    assert np.isfinite(cal.coef_).all() and cal.coef_[0] < 0
    pr = cal.proba(d)[:, 0]
    assert (pr[:3] > 0.5).all() and (pr[3:] < 0.5).all()


def test_detector_classifies_held_out_clusters() -> None:
    rng = np.random.default_rng(3)
    centres = np.array([[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]])
    labels = rng.integers(0, 3, size=90)
    x = centres[labels] + rng.normal(0, 0.2, size=(90, 3))
    member = np.eye(3, dtype=bool)[labels]
    det = ConceptDetector(calibration_folds=5).fit(x[:60], member[:60], ["a", "b", "c"])
    logp, _ = det.log_proba(x[60:])
    assert (logp.argmax(axis=1) == labels[60:]).mean() > 0.95


def test_out_of_fold_calibration_is_less_confident_than_in_sample() -> None:
    rng = np.random.default_rng(4)
    labels = rng.integers(0, 2, size=40)
    x = np.array([[0.0, 0.0], [1.0, 1.0]])[labels] + rng.normal(0, 0.45, size=(40, 2))
    member = np.eye(2, dtype=bool)[labels]
    ins = ConceptDetector(calibration_folds=0).fit(x, member, ["a", "b"])
    oof = ConceptDetector(calibration_folds=5).fit(x, member, ["a", "b"])
    assert abs(oof.calibrator_.coef_[0]) < abs(ins.calibrator_.coef_[0])


def test_bad_inputs_named() -> None:
    with pytest.raises(InputError, match="membership"):
        PrototypeSet().fit(np.zeros((3, 2)), np.ones((2, 1), dtype=bool), ["c"])
    with pytest.raises(ModelError, match="'b' has no training instance"):
        PrototypeSet().fit(np.zeros((3, 2)), np.array([[1, 0]] * 3, dtype=bool), ["a", "b"])
    with pytest.raises(ModelError, match="not fitted"):
        PrototypeSet().distances(np.zeros((1, 2)))
    with pytest.raises(InputError, match="NaN"):
        PrototypeSet().fit(np.array([[np.nan, 0.0]]), np.ones((1, 1), dtype=bool), ["c"])
    with pytest.raises(ModelError, match="all known training instances are members"):
        LogisticCalibrator().fit(np.zeros((3, 1)), np.ones((3, 1), dtype=bool))
    with pytest.raises(InputError, match="dimensions"):
        FeatureScaler().fit(np.zeros((2, 3))).transform(np.zeros((1, 2)))


def test_one_sided_distance_does_not_penalise_beyond_the_mean() -> None:
    x = np.array([[0.5, -0.5, 0.0], [0.6, -0.4, 0.02], [0.55, -0.45, -0.02]])  # symbols "+-0"
    member = np.ones((3, 1), dtype=bool)
    two = PrototypeSet().fit(x, member, ["c"])
    one = PrototypeSet(one_sided=True).fit(x, member, ["c"])
    beyond = np.array([[2.0, -2.0, 0.0]])  # further on the prototype's side of '+' and '-'
    short = np.array([[0.0, 0.0, 0.0]])  # short of both
    assert one.distances(beyond)[0, 0] == pytest.approx(0.0)
    assert two.distances(beyond)[0, 0] > 1.0
    assert one.distances(short)[0, 0] == pytest.approx(two.distances(short)[0, 0])
    off = np.array([[0.55, -0.45, 0.5]])  # '0' dimensions stay two-sided
    assert one.distances(off)[0, 0] == pytest.approx(two.distances(off)[0, 0]) and one.distances(off)[0, 0] > 0.2


def test_two_sigma_normalisation_and_clipping() -> None:
    rng = np.random.default_rng(5)
    x = rng.normal(3.0, 0.5, size=(400, 2))
    s = FeatureScaler("two_sigma", clip=1.0).fit(x)
    np.testing.assert_allclose(s.centre_, x.mean(axis=0))
    np.testing.assert_allclose(s.scale_, 2 * x.std(axis=0))
    z = s.transform(np.array([[x[:, 0].mean() + 2 * x[:, 0].std(), 100.0]]))
    np.testing.assert_allclose(z, [[1.0, 1.0]], atol=1e-12)  # +2 sigma -> 1; far outliers clipped at 1
    assert np.abs(FeatureScaler("two_sigma", clip=None).fit(x).transform([[100.0, 3.0]])[0, 0]) > 50


def test_sigma2_zero_tightens_only_the_zero_symbol() -> None:
    rng = np.random.default_rng(6)
    x = np.stack([rng.uniform(-0.35, 0.35, 2000), 0.6 + rng.uniform(-0.35, 0.35, 2000)], axis=1)  # var ~0.04
    member = np.ones((2000, 1), dtype=bool)
    assert PrototypeSet().fit(x, member, ["c"]).prototype("c").symbols == "0+"
    assert PrototypeSet(sigma2_zero=0.03).fit(x, member, ["c"]).prototype("c").symbols == "*+"


def test_block_balanced_distance() -> None:
    x = np.zeros((3, 4))  # prototype mean 0, every dimension relevant
    ps = PrototypeSet(blocks=[[0], [1, 2, 3]]).fit(x, np.ones((3, 1), dtype=bool), ["c"])
    q = np.array([[1.0, 2.0, 2.0, 2.0]])
    # block means of squares: 1 and 4; their mean 2.5 (not (1 + 12) / 4 as one block)
    assert ps.distances(q)[0, 0] == pytest.approx(np.sqrt(2.5))
    assert PrototypeSet().fit(x, np.ones((3, 1), dtype=bool), ["c"]).distances(q)[0, 0] == pytest.approx(
        np.sqrt(13 / 4)
    )


def test_calibration_ignores_unknown_memberships() -> None:
    rng = np.random.default_rng(7)
    d = rng.uniform(0, 1, size=(200, 1))
    y = d < 0.4
    known = np.ones_like(y)
    known[150:] = False
    noisy = y.copy()
    noisy[150:] = ~noisy[150:]  # wrong labels, but marked unknown
    a = LogisticCalibrator().fit(d, noisy, known)
    b = LogisticCalibrator().fit(d[:150], y[:150])
    assert a.coef_[0] == pytest.approx(b.coef_[0]) and a.intercept_[0] == pytest.approx(b.intercept_[0])


def test_shared_calibration_keeps_the_order_of_distances() -> None:
    rng = np.random.default_rng(8)
    d = rng.uniform(0, 1, size=(300, 3))
    y = d < np.array([0.2, 0.5, 0.8])
    cal = LogisticCalibrator(shared=True).fit(d, y)
    assert np.ptp(cal.coef_) == 0 and np.ptp(cal.intercept_) == 0
    q = rng.uniform(0, 1, size=(20, 3))
    np.testing.assert_array_equal(cal.proba(q).argmax(axis=1), q.argmin(axis=1))


def test_standardised_distance_weighs_a_departure_by_the_concepts_own_spread() -> None:
    sign = np.tile([1.0, -1.0], 100)
    x = np.stack([0.01 * sign, 0.2 * np.roll(sign, 1)], axis=1)  # mean 0; sd 0.01 on dim 0, 0.2 on dim 1
    member = np.ones((200, 1), dtype=bool)
    plain = PrototypeSet(sigma2_high=1.0, sigma2_zero=1.0).fit(x, member, ["c"])
    std = PrototypeSet(sigma2_high=1.0, sigma2_zero=1.0, standardise=True, min_sd=1e-3).fit(x, member, ["c"])
    off_tight, off_loose = np.array([[0.2, 0.0]]), np.array([[0.0, 0.2]])
    assert np.isclose(plain.distances(off_tight)[0, 0], plain.distances(off_loose)[0, 0])
    assert np.isclose(std.distances(off_tight)[0, 0], np.sqrt((0.2 / 0.01) ** 2 / 2))
    assert np.isclose(std.distances(off_loose)[0, 0], np.sqrt((0.2 / 0.2) ** 2 / 2))
    floored = PrototypeSet(sigma2_high=1.0, sigma2_zero=1.0, standardise=True, min_sd=0.5).fit(x, member, ["c"])
    assert np.isclose(floored.distances(off_tight)[0, 0] * 0.5, plain.distances(off_tight)[0, 0])
    with pytest.raises(InputError, match="min_sd"):
        PrototypeSet(min_sd=0.0)


def _penalised_log_loss_minimum(d: np.ndarray, y: np.ndarray, l2: float) -> tuple[float, float]:
    """Independent oracle: scipy minimises sum(log loss) + l2 n w1^2 / 2 over the standardised distance."""
    from scipy.optimize import minimize

    mu, sd = d.mean(), d.std()
    z = (d - mu) / sd

    def objective(w: np.ndarray) -> tuple[float, np.ndarray]:
        t = w[0] + w[1] * z
        p = 1 / (1 + np.exp(-t))
        loss = np.sum(np.logaddexp(0, t) - y * t) + 0.5 * l2 * len(z) * w[1] ** 2
        grad = np.array([np.sum(p - y), np.sum((p - y) * z) + l2 * len(z) * w[1]])
        return float(loss), grad

    w = minimize(objective, np.zeros(2), jac=True, method="BFGS", options={"gtol": 1e-10, "maxiter": 10_000}).x
    return w[1] / sd, w[0] - w[1] * mu / sd


@pytest.mark.parametrize("l2", [0.01, 1e-3, 1e-6])
def test_calibrator_minimises_the_documented_penalised_log_loss(l2: float) -> None:
    rng = np.random.default_rng(7)
    # overlapping members and non-members, and a separable pair of clusters (the relations' case)
    overlapping = np.concatenate([rng.normal(0.4, 0.2, 60), rng.normal(0.9, 0.25, 90)])
    separable = np.concatenate([rng.uniform(0.0, 0.3, 40), rng.uniform(0.5, 1.2, 110)])
    y = np.concatenate([np.ones(60), np.zeros(90)])
    ys = np.concatenate([np.ones(40), np.zeros(110)])
    cal = LogisticCalibrator(l2=l2).fit(np.stack([overlapping, separable], 1), np.stack([y, ys], 1).astype(bool))
    for c, (d, yc) in enumerate(((overlapping, y), (separable, ys))):
        coef, intercept = _penalised_log_loss_minimum(d, yc, l2)
        assert cal.coef_[c] == pytest.approx(coef, rel=1e-4)
        assert cal.intercept_[c] == pytest.approx(intercept, rel=1e-4, abs=1e-6)


def test_out_of_fold_distances_use_kfold_splits_held_out_once() -> None:
    from sklearn.model_selection import KFold

    rng = np.random.default_rng(4)
    x = np.concatenate([rng.normal(0, 0.3, (20, 3)), rng.normal(2, 0.3, (20, 3))])
    member = np.zeros((40, 2), dtype=bool)
    member[:20, 0] = member[20:, 1] = True
    det = ConceptDetector(calibration_folds=4, seed=9, clip=None).fit(x, member, ["a", "b"])
    oof = det._out_of_fold(x, member, np.full((40, 2), np.nan))
    expected = np.empty((40, 2))
    for train, test in KFold(n_splits=4, shuffle=True, random_state=9).split(x):
        held = ConceptDetector(calibration_folds=0, clip=None).fit(x[train], member[train], ["a", "b"])
        expected[test] = held.distances(x[test])
    np.testing.assert_allclose(oof, expected)


def test_scaler_matches_sklearn_standard_and_minmax_statistics() -> None:
    from sklearn.preprocessing import MinMaxScaler, StandardScaler

    rng = np.random.default_rng(5)
    x = rng.normal(3.0, 2.0, (50, 4))
    x[:, 3] = 1.5  # a constant dimension is centred (0), where MinMaxScaler would send it to -1
    z = FeatureScaler("zscore", clip=None).fit(x).transform(x)
    np.testing.assert_allclose(z[:, :3], StandardScaler().fit_transform(x)[:, :3])
    two = FeatureScaler("two_sigma", clip=None).fit(x).transform(x)
    np.testing.assert_allclose(two, z / 2.0)
    mm = FeatureScaler("minmax", clip=None).fit(x).transform(x)
    np.testing.assert_allclose(mm[:, :3], MinMaxScaler((-1, 1)).fit_transform(x)[:, :3])
    np.testing.assert_array_equal(mm[:, 3], 0.0)
    np.testing.assert_array_equal(z[:, 3], 0.0)
