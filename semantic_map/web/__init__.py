"""The tabletop concept web (seed 000): prototypes, a factor-graph engine with loopy BP, the co-occurrence
web, the per-scene hybrid MRF, interpretation, queries and the tabletop protocol.

Pure numpy/scipy (networkx only for :meth:`ConceptWeb.to_networkx`).

```python
from semantic_map.tabletop_data import load_tabletop_dataset
from semantic_map.web import TabletopWebModel, QueryEngine, parse_query

ds = load_tabletop_dataset()
model = TabletopWebModel.from_dataset(ds)
interp = model.interpret(ds.scenes[0])                   # nouns, adjectives, relations with beliefs
answer = QueryEngine().answer(interp, parse_query("Cup that is on another object?"), model.mrf)
```
"""

from .calibration import ConceptDetector, LogisticCalibrator
from .concept_web import AXES, ConceptWeb, NeitherPotential, TrainingFormation, TrainingObject, axis_states
from .evaluation import PAPER, Rates, TabletopReport, evaluate_tabletop
from .evidence import ConceptDetectors, SceneEvidence, SceneUnaries, evidence_from_json, reverse_spatial
from .factor_graph import LOG_ZERO, CompiledGraph, FactorGraph, Variable
from .interpret import ObjectReading, RelationReading, SceneInterpretation, TabletopWebModel, read_interpretation
from .language import parse_query, query_text
from .lbp import BPResult, LoopyBP, Method
from .prototypes import FeatureScaler, Normalisation, Prototype, PrototypeSet
from .queries import Match, QueryAnswer, QueryEngine, WebQuery
from .scene_model import HybridMRF, RelationClique, SceneGraph

__all__ = [
    "AXES",
    "LOG_ZERO",
    "PAPER",
    "BPResult",
    "CompiledGraph",
    "ConceptDetector",
    "ConceptDetectors",
    "ConceptWeb",
    "FactorGraph",
    "FeatureScaler",
    "HybridMRF",
    "LogisticCalibrator",
    "LoopyBP",
    "Match",
    "Method",
    "NeitherPotential",
    "Normalisation",
    "ObjectReading",
    "Prototype",
    "PrototypeSet",
    "QueryAnswer",
    "QueryEngine",
    "Rates",
    "RelationClique",
    "RelationReading",
    "SceneEvidence",
    "SceneGraph",
    "SceneInterpretation",
    "SceneUnaries",
    "TabletopReport",
    "TabletopWebModel",
    "TrainingFormation",
    "TrainingObject",
    "Variable",
    "WebQuery",
    "axis_states",
    "evaluate_tabletop",
    "evidence_from_json",
    "parse_query",
    "query_text",
    "read_interpretation",
    "reverse_spatial",
]
