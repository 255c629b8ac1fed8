"""Naive-Bayes concept models of seed 001: likelihood, pruning, constraint, training, κ by cross-validation,
model files."""

from typing import TYPE_CHECKING

from .._lazy import attach

if TYPE_CHECKING:  # the public names, imported on first use (see semantic_map._lazy)
    from .bundle import (
        MODELS_FORMAT,
        SHIPPED_MODELS,
        VARIANTS,
        ModelBundle,
        ModelSet,
        data_digest,
        load_model_set,
        load_models,
        resolve_model_path,
        shipped_models_path,
        train_model_set,
    )
    from .likelihood import DEFAULT_DELTA, DEFAULT_LAMBDA, OccurrenceMode, likelihood, smoothed_ratio
    from .model import ConceptModel, NotFittedModelError
    from .place_rule import PLACE_RULES, TypicalPlaceRule
    from .selection import ConstraintPositives, constrain, constraint_candidates, distinctive
    from .tables import HYPERPARAMETERS, ConceptTables, Decision
    from .training import (
        TrainParams,
        clustered_place_exemplars,
        group_exemplars,
        place_exemplars,
        place_training_exemplars,
        train_layers,
    )
    from .tuning import KAPPA_GRID, KappaSearch, search_kappa

__getattr__, __dir__ = attach(__name__, __file__)

__all__ = [
    "DEFAULT_DELTA",
    "DEFAULT_LAMBDA",
    "HYPERPARAMETERS",
    "KAPPA_GRID",
    "MODELS_FORMAT",
    "PLACE_RULES",
    "SHIPPED_MODELS",
    "VARIANTS",
    "ConceptModel",
    "ConceptTables",
    "ConstraintPositives",
    "Decision",
    "KappaSearch",
    "ModelBundle",
    "ModelSet",
    "NotFittedModelError",
    "OccurrenceMode",
    "TrainParams",
    "TypicalPlaceRule",
    "clustered_place_exemplars",
    "constrain",
    "constraint_candidates",
    "data_digest",
    "distinctive",
    "group_exemplars",
    "likelihood",
    "load_model_set",
    "load_models",
    "place_exemplars",
    "place_training_exemplars",
    "resolve_model_path",
    "search_kappa",
    "shipped_models_path",
    "smoothed_ratio",
    "train_layers",
    "train_model_set",
]
