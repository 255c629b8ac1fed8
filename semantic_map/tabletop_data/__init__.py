"""The tabletop dataset (``datasets/tabletop/``): frozen records, a loader, writers and the query truth.

Pure json/numpy: this module imports neither mujoco nor open3d, so the concept web can load the data (and
fresh scenes from :func:`semantic_map.sim.tabletop.generate_scenes`) without the simulator.

Files (see ``datasets/tabletop/README.md`` for the full format):

- ``objects.json``: ``[{"id", "noun", "adjectives": {"hard|soft": "hard", ...}, "split", "entity": [91],
  "effects": {verb: [66]}}]``
- ``formations.json``: ``[{"first", "second", "relation", "vertical", "lateral", "depth", "features": [135]}]``
  — "first REL second" as designed (``relation``) and the physical truth on each axis.
- ``scenes.json``: ``[{"id", "canonical", "seed", "objects": [...], "pairs": [...]}]``
- ``queries.json``: ``[{"id", "scene", "text", "form", "first", "relation", "second", "asked", "answer"}]``
- ``manifest.json``: format version, seeds, parameters and counts.

Relation conventions are the vocabulary's ``frame``: REP-103 robot frame, x forward (away from the robot),
y left, z up; "A left of B": A has larger y; "A in front of B": A is nearer the robot (smaller x);
"A on B": A rests on B's top surface.

Layout: :mod:`.records` (the frozen records, axes and relations), :mod:`.queries` (Table V wording, parser
and answer pattern), :mod:`.io` (json readers, :func:`load_tabletop_dataset`, writers), :mod:`.percepts`
(robot-regime scenes: percepts beside the true objects, and their json).
"""

from __future__ import annotations

from .io import (
    DATASET_FORMAT,
    default_dataset_dir,
    default_training_dir,
    dump_formations,
    dump_objects,
    dump_queries,
    dump_scenes,
    formations_from_json,
    load_tabletop_dataset,
    objects_from_json,
    queries_from_json,
    scenes_from_json,
)
from .io import FLOAT_DECIMALS as FLOAT_DECIMALS
from .io import json_text as json_text
from .queries import RELATION_PHRASE as RELATION_PHRASE
from .queries import answer_pattern, parse_query_text, query_text
from .records import (
    AXIS_RELATIONS,
    NEITHER,
    Axis,
    Formation,
    FrozenMap,
    Query,
    QueryForm,
    Scene,
    SceneObject,
    ScenePair,
    TabletopDataset,
    TabletopObject,
    adjective_key,
    inverse_value,
    relation_axis,
    spatial_vector,
)

# FLOAT_DECIMALS, RELATION_PHRASE and json_text are public but, as before the split, not in __all__.
__all__ = [
    "AXIS_RELATIONS",
    "DATASET_FORMAT",
    "NEITHER",
    "Axis",
    "Formation",
    "FrozenMap",
    "Query",
    "QueryForm",
    "Scene",
    "SceneObject",
    "ScenePair",
    "TabletopDataset",
    "TabletopObject",
    "adjective_key",
    "answer_pattern",
    "default_dataset_dir",
    "default_training_dir",
    "dump_formations",
    "dump_objects",
    "dump_queries",
    "dump_scenes",
    "formations_from_json",
    "inverse_value",
    "load_tabletop_dataset",
    "objects_from_json",
    "parse_query_text",
    "queries_from_json",
    "query_text",
    "relation_axis",
    "scenes_from_json",
    "spatial_vector",
]
