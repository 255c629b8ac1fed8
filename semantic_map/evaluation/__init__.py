"""The papers' evaluation protocols: office/kitchen Tables I–IV (seed 001)."""

from .protocol import PlaceResult, PlacesReport, evaluate_place, evaluate_places
from .scoring import ClusterCase, ConceptCase, cluster_cases, concept_case, has_truth_groups, true_groups
from .tables import PAPER, format_tables

__all__ = [
    "PAPER",
    "ClusterCase",
    "ConceptCase",
    "PlaceResult",
    "PlacesReport",
    "cluster_cases",
    "concept_case",
    "evaluate_place",
    "evaluate_places",
    "format_tables",
    "has_truth_groups",
    "true_groups",
]
