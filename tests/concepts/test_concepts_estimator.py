"""ConceptModel under scikit-learn's estimator contract: clone, get/set_params, fit, score, model selection."""

import warnings

import numpy as np
import pytest
from sklearn.base import BaseEstimator, clone
from sklearn.exceptions import NotFittedError
from sklearn.model_selection import GridSearchCV, GroupKFold, cross_val_score

from semantic_map.concepts import HYPERPARAMETERS, ConceptModel, ConceptTables
from semantic_map.errors import InputError, ModelError
from semantic_map.records import Outcome

FEATURES = ("desk", "chair", "monitor", "mug", "stove", "sink")
CLASSES = ("work", "kitchen")


def synthetic_places(n_places: int = 6, seed: int = 3):
    """Per place: two "work" groups, two "kitchen" groups and two free-standing objects (label None)."""
    rng = np.random.default_rng(seed)
    X, y, groups = [], [], []
    for p in range(n_places):
        for _ in range(2):
            X.append([1, rng.integers(1, 3), rng.integers(0, 2), rng.integers(0, 2), 0, 0])
            y.append("work")
            X.append([0, 0, 0, rng.integers(0, 3), 1, rng.integers(0, 2)])
            y.append("kitchen")
        X.append([0, 1, 0, 0, 0, 0])
        y.append(None)
        X.append([0, 0, 0, 1, 0, 0])
        y.append(None)
        groups.extend([f"place_{p}"] * 6)
    return np.array(X, dtype=np.float64), y, groups


def test_hyperparameters_are_stored_unchanged_and_checked_only_by_fit():
    model = ConceptModel(kappa=5.0, occurrence_mode="many", classes=CLASSES)
    assert model.get_params()["kappa"] == 5.0
    assert model.get_params()["occurrence_mode"] == "many"
    assert model.get_params()["classes"] is CLASSES
    X, y, _ = synthetic_places()
    with pytest.raises(InputError, match=r"kappa must lie in \[0, 1\), got 5.0"):
        model.fit(X, y)


def test_clone_and_set_params():
    model = ConceptModel(kappa=0.3, constrained=False, prior=0.2, classes=CLASSES, feature_names=FEATURES)
    twin = clone(model)
    assert twin is not model
    assert twin.get_params() == model.get_params()
    assert twin.set_params(kappa=0.45, acceptance=0.7) is twin
    assert (twin.kappa, twin.acceptance) == (0.45, 0.7)
    assert model.kappa == 0.3
    with pytest.raises(ValueError, match="Invalid parameter 'kapa'"):
        twin.set_params(kapa=0.1)


def test_fit_returns_self_and_learned_attributes_end_in_underscore():
    X, y, _ = synthetic_places()
    model = ConceptModel(classes=CLASSES, feature_names=FEATURES)
    before = set(vars(model))
    assert model.fit(X, y) is model
    learned = set(vars(model)) - before
    assert learned and all(name.endswith("_") for name in learned)
    assert model.classes_ == CLASSES and model.n_features_in_ == len(FEATURES)
    # clone drops what fit learned
    assert not hasattr(clone(model), "kept_")


def test_classes_and_feature_names_default_from_the_data():
    X, y, _ = synthetic_places()
    model = ConceptModel().fit(X, y)
    assert model.classes_ == ("kitchen", "work")
    assert model.feature_names_ == tuple(f"x{i}" for i in range(len(FEATURES)))


def test_not_fitted_is_both_model_error_and_sklearn_not_fitted_error():
    for call in (lambda m: m.predict(np.zeros((1, 6))), lambda m: m.score(np.zeros((1, 6)), ["work"])):
        with pytest.raises(ModelError, match="not fitted; call fit"):
            call(ConceptModel())
        with pytest.raises(NotFittedError):
            call(ConceptModel())


def test_score_is_the_share_decided_right():
    X, y, _ = synthetic_places()
    model = ConceptModel(kappa=0.1, classes=CLASSES, feature_names=FEATURES).fit(X, y)
    right = []
    for x, label in zip(X, y, strict=True):
        decision = model.decide(x)
        right.append(decision.outcome is Outcome.NOT_CLASSIFIED if label is None else decision.label == label)
    assert model.score(X, y) == pytest.approx(np.mean(right))
    weight = X.sum(axis=1) + 1.0
    assert model.score(X, y, sample_weight=weight) == pytest.approx(np.dot(right, weight) / weight.sum())
    # an exemplar of a class is never right when no class is accepted (kappa prunes all the unconstrained model)
    blind = ConceptModel(kappa=0.99, constrained=False, prior=0.1, classes=CLASSES, feature_names=FEATURES).fit(X, y)
    assert blind.score(X, y) == pytest.approx(sum(label is None for label in y) / len(y))
    with pytest.raises(InputError, match="sample_weight must be"):
        model.score(X, y, sample_weight=np.zeros(len(y)))
    with pytest.raises(InputError, match="X has 3 features, but ConceptModel is expecting 6"):
        model.score(X[:, :3], y)


def test_predict_gives_the_single_accepted_class_or_none():
    X, y, _ = synthetic_places()
    model = ConceptModel(kappa=0.1, classes=CLASSES, feature_names=FEATURES).fit(X, y)
    expected = [model.decide(x).label for x in X]
    assert list(model.predict(X)) == expected
    assert "work" in expected and "kitchen" in expected


def test_cross_val_score_with_group_kfold_holds_out_whole_places():
    X, y, groups = synthetic_places()
    model = ConceptModel(kappa=0.1, classes=CLASSES, feature_names=FEATURES)
    scores = cross_val_score(model, X, y, groups=groups, cv=GroupKFold(n_splits=3))
    # independent of scikit-learn's loop: fit on two places' thirds, score on the held-out third
    expected = []
    for train, test in GroupKFold(n_splits=3).split(X, y, groups):
        assert not {groups[i] for i in train} & {groups[i] for i in test}
        fold = ConceptModel(kappa=0.1, classes=CLASSES, feature_names=FEATURES)
        fold.fit(X[train], [y[i] for i in train])
        expected.append(fold.score(X[test], [y[i] for i in test]))
    np.testing.assert_allclose(scores, expected)


def test_grid_search_picks_the_kappa_that_keeps_the_evidence():
    X, y, groups = synthetic_places()
    search = GridSearchCV(
        ConceptModel(prior=0.3, constrained=False, classes=CLASSES, feature_names=FEATURES),
        {"kappa": [0.99, 0.1]},
        cv=GroupKFold(n_splits=3),
        error_score="raise",
    ).fit(X, y, groups=groups)
    assert search.best_params_ == {"kappa": 0.1}
    assert search.best_estimator_.kappa == 0.1 and hasattr(search.best_estimator_, "kept_")
    means = search.cv_results_["mean_test_score"]
    assert means[1] > means[0] == pytest.approx(1 / 3)  # at kappa 0.99 only the free-standing are right


#: The checks ConceptModel fails on purpose (the reason each time).
EXPECTED_FAILED_CHECKS = {
    "check_dtype_object": "bad input raises the package's InputError (a ValueError), not TypeError",
    "check_estimators_pickle": "predict abstains with None, which the check compares as numbers",
    "check_methods_sample_order_invariance": "predict abstains with None, which the check compares as numbers",
    "check_methods_subset_invariance": "predict abstains with None, which the check compares as numbers",
    "check_fit_idempotent": "predict abstains with None, which the check compares as numbers",
}


def test_sklearn_check_estimator():
    from sklearn.utils.estimator_checks import check_estimator

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        results = check_estimator(ConceptModel(), on_fail=None, expected_failed_checks=EXPECTED_FAILED_CHECKS)
    failed = {r["check_name"] for r in results if r["status"] == "failed"}
    assert not failed
    xfailed = {r["check_name"] for r in results if r["status"] == "xfail"}
    assert xfailed <= set(EXPECTED_FAILED_CHECKS)


def test_a_model_file_layer_loads_as_plain_tables_with_the_estimators_inference():
    """Loading builds ConceptTables (no scikit-learn); its hyperparameters are the estimator's constructor
    parameters without the vocabularies, and it answers exactly as the fitted estimator does."""
    X, y, _ = synthetic_places()
    model = ConceptModel(kappa=0.2, prior=0.3, acceptance=0.6, occurrence_mode="repeat",
                         classes=CLASSES, feature_names=FEATURES).fit(X, y)  # fmt: skip
    assert set(model.get_params()) - {"classes", "feature_names"} == set(HYPERPARAMETERS)
    tables = ConceptTables.from_dict(model.to_dict())
    assert type(tables) is ConceptTables and not isinstance(tables, BaseEstimator)
    expected = {k: v for k, v in model.get_params().items() if k in HYPERPARAMETERS}
    assert tables.hyperparameters() == model.hyperparameters() == expected
    assert expected["occurrence_mode"] == "repeat" and expected["kappa"] == 0.2
    np.testing.assert_array_equal(tables.log_posterior(X), model.log_posterior(X))
    assert [tables.decide(x) for x in X] == [model.decide(x) for x in X]
    again = ConceptModel.from_dict(tables.to_dict())
    assert isinstance(again, ConceptModel) and again.hyperparameters() == expected
    assert again.classes_ == CLASSES and again.feature_names_ == FEATURES
    with pytest.raises(ModelError, match="this ConceptTables is not fitted"):
        ConceptTables().posterior(X)
