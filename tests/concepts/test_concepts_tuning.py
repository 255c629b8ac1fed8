"""κ by GridSearchCV over whole places (semantic_map.concepts.tuning), checked against a hand-made loop."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from sklearn.model_selection import GroupKFold

from semantic_map.concepts import ConceptModel
from semantic_map.concepts.tuning import correct_share, grouped_exemplars, search_kappa
from semantic_map.errors import InputError
from semantic_map.places_dataset import load_places
from semantic_map.vocabulary import load_places_vocabulary

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def train_places():
    return [p for p in load_places(ROOT / "datasets" / "places") if p.split == "train"][:9]


def test_search_scores_equal_a_hand_made_place_grouped_loop(train_places):
    vocab = load_places_vocabulary()
    search = search_kappa(train_places, kappas=(0.2, 0.5), n_splits=3)
    X, y, groups = grouped_exemplars(train_places, vocab)
    assert len(set(groups)) == 9
    for k, kappa in enumerate((0.2, 0.5)):
        held_out = []
        for train, test in GroupKFold(n_splits=3).split(X, y, groups):
            model = ConceptModel(kappa=kappa, classes=vocab.concepts, feature_names=vocab.object_types)
            model.fit(X[train], [y[i] for i in train])
            counts = X[test]
            held_out.append(correct_share(model, counts, [y[i] for i in test]))
        assert search.constrained.cv_results_["mean_test_correct"][k] == pytest.approx(np.mean(held_out))
    best = int(np.argmax(search.constrained.cv_results_["mean_test_correct"]))
    assert search.chosen == (0.2, 0.5)[best]
    assert [r["kappa"] for r in search.rows()] == [0.2, 0.5]


def test_too_many_folds_named(train_places):
    with pytest.raises(InputError, match=r"n_splits must lie in \[2, 9\].*got 10"):
        search_kappa(train_places, n_splits=10)


def test_select_kappa_tool_prints_the_choice(tmp_path):
    out = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "select_kappa.py"), "--kappa", "0.3", "0.4", "--splits", "3"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    ).stdout
    assert "GroupKFold(3)" in out and out.count("\n") == 5
    assert out.rstrip().splitlines()[-1].split(": ")[1] in {"0.3", "0.4"}
