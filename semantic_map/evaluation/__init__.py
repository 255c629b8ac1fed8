"""The papers' evaluation protocols: office/kitchen Tables I–IV (seed 001)."""

from .confusion import UNKNOWN, confusion_matrix, format_confusion, per_type_accuracy
from .protocol import PlaceResult, PlacesReport, evaluate_place, evaluate_places
from .scoring import ClusterCase, ConceptCase, cluster_cases, concept_case, has_truth_groups, true_groups
from .tables import PAPER, format_tables

__all__ = [
    "PAPER",
    "UNKNOWN",
    "ClusterCase",
    "ConceptCase",
    "PlaceResult",
    "PlacesReport",
    "cluster_cases",
    "concept_case",
    "confusion_matrix",
    "evaluate_place",
    "evaluate_places",
    "format_confusion",
    "format_tables",
    "has_truth_groups",
    "per_type_accuracy",
    "true_groups",
]
