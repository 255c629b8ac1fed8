"""Naive-Bayes concept models of seed 001: likelihood, pruning, constraint, training, model files."""

from .bundle import (
    MODELS_FORMAT,
    VARIANTS,
    ModelBundle,
    ModelSet,
    data_digest,
    load_model_set,
    load_models,
    shipped_models_path,
    train_model_set,
)
from .likelihood import DEFAULT_DELTA, DEFAULT_LAMBDA, likelihood, smoothed_ratio
from .model import ConceptModel, Decision, OccurrenceMode
from .selection import ConstraintPositives, constrain, constraint_candidates, distinctive
from .training import TrainParams, group_exemplars, place_exemplars, train_layers

__all__ = [
    "DEFAULT_DELTA",
    "DEFAULT_LAMBDA",
    "MODELS_FORMAT",
    "VARIANTS",
    "ConceptModel",
    "ConstraintPositives",
    "Decision",
    "ModelBundle",
    "ModelSet",
    "OccurrenceMode",
    "TrainParams",
    "constrain",
    "constraint_candidates",
    "data_digest",
    "distinctive",
    "group_exemplars",
    "likelihood",
    "load_model_set",
    "load_models",
    "place_exemplars",
    "shipped_models_path",
    "smoothed_ratio",
    "train_layers",
    "train_model_set",
]
