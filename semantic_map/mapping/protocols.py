"""The parts of the concept-model API (semantic_map.concepts) that the mapping layer relies on.

Typed as protocols so that the mapping layer depends on behaviour, not on the class: any object with
these members (the lead's ``ConceptModel``, ``Decision`` and ``ModelBundle``) works.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Protocol

import numpy as np

from ..records import Outcome

__all__ = ["BundleLike", "ConceptModelLike", "DecisionLike"]


class DecisionLike(Protocol):
    @property
    def outcome(self) -> Outcome: ...
    @property
    def accepted(self) -> tuple[str, ...]: ...
    @property
    def label(self) -> str | None: ...
    @property
    def posterior(self) -> Mapping[str, float]: ...


class ConceptModelLike(Protocol):
    classes_: tuple[str, ...]
    feature_names_: tuple[str, ...]
    feature_index_: dict[str, int]

    def posterior(self, X: np.ndarray) -> np.ndarray: ...
    def decide(self, x: np.ndarray) -> DecisionLike: ...
    def best_class(self, x: np.ndarray) -> str | None: ...
    def counts(self, labels: Iterable[str]) -> np.ndarray: ...


class BundleLike(Protocol):
    @property
    def concepts(self) -> ConceptModelLike: ...
    @property
    def places(self) -> ConceptModelLike: ...
    @property
    def variant(self) -> str: ...
    @property
    def vocabulary_digest(self) -> str: ...
