"""Tiny fitted models for the mapping tests (imported by tests/mapping/test_mapping_*.py).

Concept layer: features desk, monitor, chair, mug, plant; classes work, meet, mugs. Fitted so that
  desk, monitor -> best "work"; chair -> best "meet" with P(work | chair) between 0.05 and 0.2;
  mug -> best "mugs" with P(meet | mug) < 0.05; plant -> None (free-standing).
The tests re-check every property they rely on (see ``profile``) so they fail loudly if fit changes.
Place layer: features = the concepts; classes office, kitchen.
"""

from __future__ import annotations

import numpy as np

from semantic_map.concepts import ConceptModel, ModelBundle

FEATURES = ("desk", "monitor", "chair", "mug", "plant")
CONCEPTS = ("work", "meet", "mugs")
PLACE_TYPES = ("office", "kitchen")


def concept_model() -> ConceptModel:
    X = np.array(
        [
            [1, 1, 1, 0, 0],
            [1, 1, 1, 1, 0],
            [1, 1, 0, 0, 0],
            [0, 0, 4, 0, 0],
            [0, 0, 3, 1, 0],
            [0, 0, 0, 0, 1],
            [0, 0, 0, 3, 0],
            [0, 0, 0, 2, 0],
        ]
    )
    y = ["work", "work", "work", "meet", "meet", None, "mugs", "mugs"]
    return ConceptModel().fit(X, y, classes=CONCEPTS, feature_names=FEATURES)


def place_model() -> ConceptModel:
    X = np.array([[2, 0, 0], [1, 1, 0], [3, 1, 0], [0, 0, 2], [0, 1, 1], [0, 0, 1]])
    y = ["office", "office", "office", "kitchen", "kitchen", "kitchen"]
    return ConceptModel().fit(X, y, classes=PLACE_TYPES, feature_names=CONCEPTS)


def bundle() -> ModelBundle:
    return ModelBundle(concept_model(), place_model(), "constrained", "tiny-vocabulary")


def profile(model: ConceptModel, label: str) -> tuple[str | None, dict[str, float]]:
    x = model.counts([label])
    post = model.posterior(x)
    return model.best_class(x), dict(zip(model.classes_, (float(p) for p in post), strict=True))
