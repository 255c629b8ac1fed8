"""Mapping: instance fusion, incremental NN + MAP group clustering, place segmentation and
classification, and :class:`SemanticMap`, the API for a mapping stack (seed 001)."""

from .clustering import Cluster, IncrementalClusterer
from .fusion import InstanceFuser, Track
from .params import FusionWeighting, MapParams, MultipleEvidence, UnknownLabels
from .places import classify_place, place_concept_counts, place_evidence
from .segmentation import Crossing, Door, DoorSegmentation, PolygonSegmentation, point_in_polygon
from .semantic_map import SemanticMap, resolve_models
from .serialization import MAP_FORMAT
from .spatial_index import SpatialHash

__all__ = [
    "MAP_FORMAT",
    "Cluster",
    "Crossing",
    "Door",
    "DoorSegmentation",
    "FusionWeighting",
    "IncrementalClusterer",
    "InstanceFuser",
    "MapParams",
    "MultipleEvidence",
    "PolygonSegmentation",
    "SemanticMap",
    "SpatialHash",
    "Track",
    "UnknownLabels",
    "classify_place",
    "place_concept_counts",
    "place_evidence",
    "point_in_polygon",
    "resolve_models",
]
