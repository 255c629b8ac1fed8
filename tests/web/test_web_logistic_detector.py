"""The discriminative noun and adjective detector: calibrated probabilities per exclusive group, clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.errors import InputError, ModelError
from semantic_map.web import ConceptDetectors
from semantic_map.web.logistic_detector import LogisticDetector, fit_temperature


def _blobs(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Three classes around (0, 0), (3, 0) and (0, 3), 40 each."""
    rng = np.random.default_rng(seed)
    centres = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]])
    x = np.concatenate([c + rng.normal(0.0, 0.6, (40, 2)) for c in centres])
    member = np.repeat(np.eye(3, dtype=bool), 40, axis=0)
    return x, member


def test_probabilities_sum_to_one_and_name_the_nearest_class() -> None:
    x, member = _blobs()
    det = LogisticDetector().fit(x, member, ["a", "b", "c"])
    lp, lq = det.log_proba(np.array([[0.1, -0.2], [2.9, 0.3], [-0.1, 3.2]]))
    p = np.exp(lp)
    assert np.allclose(p.sum(axis=1), 1.0)
    assert p.argmax(axis=1).tolist() == [0, 1, 2]
    assert np.allclose(np.exp(lq), 1.0 - p)
    assert p.max(axis=1).min() > 0.9


def test_groups_are_fitted_apart() -> None:
    x, _ = _blobs()
    # two antonym pairs: "left of 1.5 or not" and "below 1.5 or not"
    left = x[:, 0] < 1.5
    low = x[:, 1] < 1.5
    labels = np.stack([left, ~left, low, ~low], axis=1)
    det = LogisticDetector(groups=[[0, 1], [2, 3]]).fit(x, labels, ["l", "r", "lo", "hi"])
    p = det.proba(np.array([[0.0, 3.0]]))[0]
    assert np.allclose([p[0] + p[1], p[2] + p[3]], 1.0)
    assert p[0] > 0.9 and p[3] > 0.9  # left, and high


def test_bad_input_is_named() -> None:
    x, member = _blobs()
    with pytest.raises(InputError, match="C must be positive"):
        LogisticDetector(C=0.0)
    both = member.copy()
    both[0, 1] = True
    with pytest.raises(InputError, match="training instance 0 is a member of 2 of the exclusive concepts"):
        LogisticDetector().fit(x, both, ["a", "b", "c"])
    with pytest.raises(InputError, match="groups must partition the 3 concept columns"):
        LogisticDetector(groups=[[0, 1]]).fit(x, member, ["a", "b", "c"])
    with pytest.raises(ModelError, match="not fitted"):
        LogisticDetector().log_proba(x)
    none_c = np.zeros((len(x), 4), dtype=bool)
    none_c[:, :3] = member
    with pytest.raises(ModelError, match=r"concepts \['d'\] have no training instance"):
        LogisticDetector().fit(x, none_c, ["a", "b", "c", "d"])


def test_the_classifier_option_is_checked() -> None:
    with pytest.raises(InputError, match="classifier must be 'prototypes' or 'logistic', got 'forest'"):
        ConceptDetectors(families={"nouns": {"classifier": "forest"}})._entity_detector("nouns", [])
    with pytest.raises(InputError, match="'relations' has only the prototype detector"):
        ConceptDetectors(families={"relations": {"classifier": "logistic"}})._detector("relations", [])


def test_a_temperature_divides_the_logits_and_keeps_the_decision() -> None:
    x, member = _blobs()
    det = LogisticDetector().fit(x, member, ["a", "b", "c"])
    probe = np.array([[0.8, 0.9], [1.4, 0.2], [0.3, 2.0]])
    logits = det.models_[0].decision_function(det.scaler_.transform(probe))
    lp1, _ = det.log_proba(probe)
    det.set_temperatures([2.5])
    lp2, lq2 = det.log_proba(probe)
    # softmax(logits / T), written out independently of the module
    z = logits / 2.5
    want = z - np.log(np.exp(z).sum(axis=1, keepdims=True))
    assert np.allclose(lp2, want)
    assert np.array_equal(lp1.argmax(axis=1), lp2.argmax(axis=1))
    assert np.all(np.exp(lp2).max(axis=1) < np.exp(lp1).max(axis=1))  # softened
    assert np.allclose(np.exp(lq2), 1.0 - np.exp(lp2))
    det.set_temperatures([2.5])
    assert np.allclose(det.temper(lp1), lp2)  # the same tempering of readings made elsewhere
    det.set_temperatures([1.0])
    assert np.allclose(det.log_proba(probe)[0], lp1)


def test_fit_temperature_finds_the_nll_minimum() -> None:
    rng = np.random.default_rng(3)
    # readings three times as sure as they are right: the labels drawn from softmax(logits / 3)
    logits = rng.normal(0.0, 4.0, (4000, 3))
    p_true = np.exp(logits / 3.0)
    p_true /= p_true.sum(axis=1, keepdims=True)
    y = np.array([rng.choice(3, p=p) for p in p_true])
    log_p = logits - np.log(np.exp(logits).sum(axis=1, keepdims=True))
    t = fit_temperature(log_p, y)
    # the oracle: the NLL on a fine grid, computed here
    grid = np.linspace(0.5, 8.0, 1501)
    rows = np.arange(len(y))
    nll = [-np.mean((log_p / g - np.log(np.exp(log_p / g).sum(axis=1, keepdims=True)))[rows, y]) for g in grid]
    assert abs(t - grid[int(np.argmin(nll))]) < 0.01
    assert 2.7 < t < 3.3


def test_temperature_bad_input_is_named() -> None:
    x, member = _blobs()
    det = LogisticDetector(groups=[[0, 1, 2]]).fit(x, member, ["a", "b", "c"])
    with pytest.raises(InputError, match=r"temperatures must be 1 positive numbers \(one per group\), got \[0.0\]"):
        det.set_temperatures([0.0])
    with pytest.raises(InputError, match=r"got \[1.0, 2.0\]"):
        det.set_temperatures([1.0, 2.0])
    with pytest.raises(ModelError, match="not fitted"):
        LogisticDetector().set_temperatures([1.0])
    with pytest.raises(InputError, match=r"labels must be class indices in \[0, 2\)"):
        fit_temperature(np.log(np.full((2, 2), 0.5)), [0, 2])
    with pytest.raises(InputError, match="finite log-probabilities"):
        fit_temperature(np.array([[0.0, -np.inf]]), [0])
