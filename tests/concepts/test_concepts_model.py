import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from semantic_map.concepts import ConceptModel, OccurrenceMode
from semantic_map.errors import InputError, ModelError, UnknownLabelError
from semantic_map.records import Outcome

FEATURES = ("desk", "chair", "monitor", "mug", "stove")
CLASSES = ("work", "kitchen")


def fitted(**kw):
    X = np.array(
        [
            [1, 1, 2, 0, 0],
            [1, 1, 1, 1, 0],
            [1, 0, 1, 0, 0],
            [0, 0, 0, 1, 1],
            [0, 1, 0, 2, 1],
            [0, 0, 0, 0, 0],
        ]
    )
    y = ["work", "work", "work", "kitchen", "kitchen", None]
    return ConceptModel(**kw).fit(X, y, classes=CLASSES, feature_names=FEATURES)


def brute_force_posterior(model, x):
    """Independent oracle: enumerate c in {0, 1} and multiply per-entry likelihoods explicitly."""
    out = []
    for c in range(len(model.classes_)):
        joint = {}
        for value in (1, 0):
            prob = model.prior_[c] if value == 1 else 1.0 - model.prior_[c]
            for i, k in enumerate(x):
                if not model.kept_[c, i]:
                    continue
                n = model.count_pos_[c, i] if value else model.count_neg_[c, i]
                N = model.n_pos_[c] if value else model.n_neg_[c]
                xr = (n + model.delta) / (N + 2 * model.delta)
                p1 = 1.0 - math.exp(-model.lam * xr)
                mode = OccurrenceMode(model.occurrence_mode)
                if k == 0:
                    prob *= 1.0 - p1
                elif mode is OccurrenceMode.PRESENCE:
                    prob *= p1
                elif mode is OccurrenceMode.REPEAT:
                    prob *= p1**k
                else:
                    rate = model.lam * xr
                    prob *= rate**k * math.exp(-rate)  # k! cancels in the posterior
            joint[value] = prob
        out.append(joint[1] / (joint[1] + joint[0]))
    return np.array(out)


@pytest.mark.parametrize("mode", [m.value for m in OccurrenceMode])
@pytest.mark.parametrize("constrained", [False, True])
def test_posterior_matches_brute_force_enumeration(mode, constrained):
    model = fitted(kappa=0.05, constrained=constrained, occurrence_mode=mode)
    for x in itertools.product(range(3), repeat=len(FEATURES)):
        np.testing.assert_allclose(model.posterior(np.array(x)), brute_force_posterior(model, x), rtol=1e-9)


def test_tables_follow_the_paper_formula():
    model = fitted(kappa=0.0, constrained=False)
    # desk: 3 occurrences in 3 work exemplars; 0 in the 3 others
    assert model.p_pos_[0, 0] == pytest.approx(1 - math.exp(-math.log(4) * 3.001 / 3.002))
    assert model.p_neg_[0, 0] == pytest.approx(1 - math.exp(-math.log(4) * 0.001 / 3.002))
    # monitor counted with multiplicity: 4 in 3 work exemplars
    assert model.count_pos_[0, 2] == 4
    # prior: smoothed exemplar frequency
    assert model.prior_[0] == pytest.approx(3.001 / 6.002)


def test_batch_and_single_agree():
    model = fitted()
    X = np.array([[1, 1, 1, 0, 0], [0, 0, 0, 2, 1]])
    np.testing.assert_allclose(model.log_posterior(X)[1], model.log_posterior(X[1]))


def test_two_tables_say_more_than_one_in_repeat_mode():
    model = fitted(kappa=0.0, constrained=False, occurrence_mode="repeat")
    one = model.posterior(model.counts(["desk"]))[0]
    two = model.posterior(model.counts(["desk", "desk"]))[0]
    assert two > one
    presence = fitted(kappa=0.0, constrained=False, occurrence_mode="presence")
    assert presence.posterior(presence.counts(["desk", "desk"]))[0] == pytest.approx(
        presence.posterior(presence.counts(["desk"]))[0]
    )


def test_decide_outcomes():
    model = fitted(kappa=0.05)
    d = model.decide(model.counts(["desk", "chair", "monitor"]))
    assert d.outcome is Outcome.CLASSIFIED and d.label == "work" and d.accepted == ("work",)
    none = model.decide(np.zeros(len(FEATURES)))
    assert none.outcome is Outcome.NOT_CLASSIFIED and none.label is None
    low = fitted(kappa=0.05, acceptance=1e-6).decide(model.counts(["desk", "mug", "stove"]))
    assert low.outcome is Outcome.MULTIPLE and set(low.accepted) == set(CLASSES)


def test_best_class_is_none_when_nothing_is_raised():
    model = fitted(kappa=0.05)
    assert model.best_class(np.zeros(len(FEATURES))) is None
    assert model.best_class(model.counts(["monitor"])) == "work"
    assert model.best_class(model.counts(["stove"])) == "kitchen"


def test_round_trip_is_exact():
    model = fitted(occurrence_mode="poisson", kappa=0.1)
    again = ConceptModel.from_dict(model.to_dict())
    X = np.array(list(itertools.product(range(2), repeat=len(FEATURES))))
    np.testing.assert_array_equal(model.log_posterior(X), again.log_posterior(X))
    assert again.get_params() == model.get_params()


def test_errors_name_the_problem():
    with pytest.raises(ModelError, match="not fitted"):
        ConceptModel().posterior(np.zeros(3))
    with pytest.raises(InputError, match="occurrence_mode 'many' unknown"):
        fitted(occurrence_mode="many")
    with pytest.raises(InputError, match="constraint_positives 'some' unknown; use one of all, distinctive"):
        fitted(constraint_positives="some")
    with pytest.raises(UnknownLabelError, match="nearest names: monitor"):
        fitted().counts(["moniter"])
    with pytest.raises(InputError, match="non-negative"):
        ConceptModel().fit([[-1.0]], ["a"], classes=["a"], feature_names=["f"])
    with pytest.raises(InputError, match="5 entries"):
        fitted().posterior(np.zeros(3))


@settings(max_examples=60, deadline=None)
@given(
    hnp.arrays(np.int64, (8, 6), elements=st.integers(0, 3)),
    st.lists(st.sampled_from(["a", "b", "c", None]), min_size=8, max_size=8),
    st.floats(0.0, 0.5),
)
def test_posteriors_are_probabilities(X, y, kappa):
    model = ConceptModel(kappa=kappa).fit(X, y, classes=("a", "b", "c"), feature_names=tuple("uvwxyz"))
    post = model.posterior(X)
    assert np.all((post >= 0) & (post <= 1))
    assert np.all(np.isfinite(model.log_posterior(X)))


def test_constraint_positives_all_keeps_the_weak_positive_entries():
    # kappa above every distinctiveness of these tables: the pruned model keeps nothing, the constrained
    # model under "all" still keeps each positively contributing entry, under "distinctive" none
    strict = fitted(kappa=0.99, constrained=False)
    assert not strict.kept_.any()
    everything = fitted(kappa=0.99, constrained=True, constraint_positives="all")
    assert everything.kept_.any()
    np.testing.assert_array_equal(everything.kept_, everything.p_pos_ > everything.p_neg_)
    assert not fitted(kappa=0.99, constrained=True, constraint_positives="distinctive").kept_.any()


def test_a_model_file_without_constraint_positives_loads_as_written_then():
    model = fitted(kappa=0.3, constrained=True, constraint_positives="distinctive")
    doc = model.to_dict()
    del doc["hyperparameters"]["constraint_positives"]
    again = ConceptModel.from_dict(doc)
    assert again.get_params()["constraint_positives"] == "distinctive"
    np.testing.assert_array_equal(again.kept_, model.kept_)
