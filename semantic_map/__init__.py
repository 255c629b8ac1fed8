"""semantic_map: semantic maps for mobile robots.

Detections are fused into object instances, clustered incrementally into functional groups, classified
with naive-Bayes concept models, and rooms are typed from their groups (Vasudevan & Siegwart, IROS 2007).
A tabletop concept web (Çelikkanat, Şahin & Kalkan, 2015) lives in :mod:`semantic_map.web`; rosbag I/O in
:mod:`semantic_map.ros`; MuJoCo worlds in :mod:`semantic_map.sim`. Importing this package loads none of
rosbags, mujoco, open3d or matplotlib, and no submodule: each public name is imported on first use, so
the command line starts without loading scikit-learn or scipy for commands that do not need them.

>>> from semantic_map import SemanticMap, Detection
>>> smap = SemanticMap()
>>> smap.add(Detection(label="monitor", position=(1.0, 2.0, 0.9), score=0.9, stamp=0.0))
0
"""

from typing import TYPE_CHECKING

from ._lazy import attach
from ._version import __version__

if TYPE_CHECKING:  # the one list of public names; at run time they are imported on first use
    from .concepts import (
        ConceptModel,
        ConceptTables,
        ConstraintPositives,
        Decision,
        ModelBundle,
        ModelSet,
        OccurrenceMode,
        TrainParams,
        load_model_set,
        load_models,
        train_model_set,
    )
    from .errors import (
        BagError,
        DataFormatError,
        InputError,
        MissingExtraError,
        ModelError,
        SemanticMapError,
        SimulationError,
        UnknownLabelError,
        VocabularyError,
    )
    from .evaluation import PlacesReport, evaluate_places, format_tables
    from .mapping import IncrementalClusterer, MapParams, SemanticMap
    from .places_dataset import load_place, load_places, save_place
    from .records import (
        Box3D,
        Detection,
        Group,
        LabelledObject,
        LabelledPlace,
        MapObject,
        ObjectId,
        Outcome,
        PlaceEstimate,
    )
    from .vocabulary import (
        PlacesVocabulary,
        TabletopVocabulary,
        load_home_vocabulary,
        load_places_vocabulary,
        load_tabletop_vocabulary,
    )
    from .web.ask import Answer, answer_question
    from .web.grammar import parse_question
    from .web.question import Question


__getattr__, __dir__ = attach(__name__, __file__)

__all__ = [
    "Answer",
    "BagError",
    "Box3D",
    "ConceptModel",
    "ConceptTables",
    "ConstraintPositives",
    "DataFormatError",
    "Decision",
    "Detection",
    "Group",
    "IncrementalClusterer",
    "InputError",
    "LabelledObject",
    "LabelledPlace",
    "MapObject",
    "MapParams",
    "MissingExtraError",
    "ModelBundle",
    "ModelError",
    "ModelSet",
    "ObjectId",
    "OccurrenceMode",
    "Outcome",
    "PlaceEstimate",
    "PlacesReport",
    "PlacesVocabulary",
    "Question",
    "SemanticMap",
    "SemanticMapError",
    "SimulationError",
    "TabletopVocabulary",
    "TrainParams",
    "UnknownLabelError",
    "VocabularyError",
    "__version__",
    "answer_question",
    "evaluate_places",
    "format_tables",
    "load_home_vocabulary",
    "load_model_set",
    "load_models",
    "load_place",
    "load_places",
    "load_places_vocabulary",
    "load_tabletop_vocabulary",
    "parse_question",
    "save_place",
    "train_model_set",
]
