"""The tabletop concept web (seed 000): prototypes, a factor-graph engine with loopy BP, the co-occurrence
web, the per-scene hybrid MRF, interpretation, queries and the tabletop protocol.

Pure numpy/scipy (networkx only for :meth:`ConceptWeb.to_networkx`).

```python
from semantic_map.tabletop_data import default_training_dir, load_tabletop_dataset
from semantic_map.web import TabletopWebModel, QueryEngine, answer_question, parse_query, parse_question

ds = load_tabletop_dataset()                             # datasets/tabletop (the paper's 60 objects)
train = load_tabletop_dataset(default_training_dir())    # datasets/tabletop_large (50 per noun): the default
model = TabletopWebModel.from_dataset(train)             # trains on the training objects + formations
interp = model.interpret(ds.scenes[0])                   # nouns, adjectives, verbs, relations with beliefs
interp.verb_beliefs[oid]["knock_down"]                   # P(knock_down active for object oid)
interp.adjective_beliefs[oid]["soft"]                    # P(soft), all ten adjectives
answer = QueryEngine().answer(interp, parse_query("Cup that is on another object?"), model.mrf)  # Table V
reply = answer_question(interp, parse_question("Is the soft ball behind the plate?"), model)  # any form
```

Reconstruction choices (the paper leaves them open; each is a named parameter, defaults chosen on the
committed dataset and development seeds < 1000):

- prototypes keep the paper's thresholds (mu 0.1 / -0.1, sigma2 0.055). Entity and effect features are
  normalised so that mean -/+ 2 sd maps onto [-1, 1] and winsorised at -/+ 1.5 sd
  (``FeatureScaler("two_sigma", clip=0.75)``);
  spatial features min-max onto [-1, 1]. Absolute position is left out of noun, adjective and relation
  prototypes (``exclude_position``); relation prototypes use the projective block (``spatial_blocks``),
  read '+'/'-' one-sided (``one_sided``), need a tighter spread for a '0' (``sigma2_zero=0.03``) and
  measure distances in each dimension's own standard deviations (``standardise``).
- unaries are calibrated probabilities: a 1-D logistic of distance per concept, fitted on out-of-fold
  distances (``calibration_folds=5``); relation prototypes are made from the formations designed in
  them, and the calibration learns from every formation's physical truth on all three axes
  (``formation_labels="axes"``, ``prototype_labels="designed"``): a "left" pair standing 5 cm in front is an
  "in front" member, one 2 cm in front a non-member; stacked formations do not calibrate the horizontal
  relations (``stacked_negatives=False``; the exclusion clique says stacked pairs are "neither" there);
  relations nearly unpenalised (``l2=1e-6``: their training distances are separable; it also has the lowest
  nested out-of-fold log loss, 0.028 against 0.037 / 0.068 / 0.145 for 1e-4 / 1e-3 / 1e-2). Exclusive concepts
  of the prototype detectors combine as products of binary evidences. In the robot regime the laws of the four
  horizontal relations are refitted on the calibration file's pairs of one-object percepts (their truth, both
  orders, unstacked pairs only; :mod:`.relation_calibration`, ``MIN_RELATION_PAIRS = 100`` members and
  non-members needed), the prototypes kept: the formations set where a law crosses 50 % by the few of them near
  the margin; the vertical laws stay the formations'.
- nouns and adjectives are not told apart by prototypes but by a discriminative classifier
  (``LogisticDetector``: multinomial logistic regression on z-scored features winsorised at 4 sd, C = 1, one
  per exclusive group — the six nouns, each antonym pair), whose class probabilities are the unaries: the
  prototypes of objects measured alone miss unseen instances seen in clutter (``ConceptDetectors(families=...)``
  without ``"classifier"`` gives the prototype detectors back).
- clique tables are smoothed log rate ratios against chance (``smoothing=0.5``), chance for a relation
  being a noun's share among the training objects (``relation_reference="objects"``), kept only where
  the count departs from chance by 3 Poisson sd (``significance_z=3``); "neither" carries no clique.
  One extra clique per pair over its three axis variables penalises "stacked and beside / behind at
  once", which no formation ever was
  (``relation_exclusion``, learned from the joint counts of the formations' per-axis truth;
  ``ConceptWeb(formation_labels="axes")``); the penalty on "no relation on any axis"
  (``relation_presence``) is off by default: formations are sampled in a relation, tables are not.
- the noun-adjective cliques enter at full weight (the paper's web) unless the robot calibration fits theirs
  (``HybridMRF(noun_adjective_weight=...)``, :mod:`.clique_weight`): the weight under which the exact noun
  posterior of each calibration percept — its out-of-fold noun and adjective readings and the cliques — gives
  the true nouns the largest likelihood (0.243 on the committed file). The noun and adjective classifiers read
  one segment's features, so at full weight the cliques count part of one piece of evidence twice.
- the noun-relation cliques join nouns and relations in BP (``HybridMRF(nouns_from_relations=True)``, the
  paper's hybrid MRF). The option ``False`` folds them into the relation unaries under the noun detectors'
  probabilities, ``log sum_{a,b} P_i(a) P_j(b) exp(psi(a, R, b))``: the web then corrects a relation by the
  nouns (a ball seen on a ball is dismissed) but no relation renames a noun (joined, a ball dropped into a
  cup, seen as stacked, can be renamed a tool, as "a ball carries nothing").
- verbs: a verb is active for an object where its behaviour had its effect (``VerbEffectRule``: moved at least
  5 cm along the behaviour's direction upright, tipped for knock_down, stayed put for grasp / drop / shake),
  the labels of the verb prototypes and of the noun-verb and adjective-verb cliques (a significant row kept
  whole: both states of a verb are one clique). A verb whose behaviour was applied to a scene object is a
  variable of loopy BP with the detector's P(active | effect); the others are read out after BP from the
  object's noun and adjective beliefs through the same cliques (``HybridMRF(unobserved_verbs="readout")``;
  ``"joint"`` makes them BP variables under their prior, which double-counts and renames nouns).
- loopy BP: sum-product, damping 0.5, tolerance 1e-6, at most 100 sweeps; decisions are the largest
  marginals. Queries condition on the named concepts through the scene run's noun-relation clique beliefs
  (no BP rerun; ``QueryEngine(conditioning="rerun")`` clamps and reruns from reset messages instead); a pair
  matches when the commanded concepts stay the decided ones (``QueryEngine(decision="map")``).
"""

from .ask import Answer, RelationMatch, answer_question, object_concept_beliefs
from .calibration import ConceptDetector, LogisticCalibrator
from .compiled_graph import LOG_ZERO, CompiledGraph, Variable
from .concept_web import ConceptWeb, NeitherPotential
from .evaluation import PAPER, Rates, TabletopReport, evaluate_tabletop
from .evidence import ConceptDetectors, SceneEvidence, SceneUnaries, reverse_spatial
from .factor_graph import FactorGraph
from .grammar import parse_question
from .heading import AzimuthFeatures, azimuth_spectrum, heading_invariant
from .interpret import ObjectReading, RelationReading, SceneInterpretation, TabletopWebModel, read_interpretation
from .language import parse_query, query_text, table_v_pattern
from .lbp import BPResult, LoopyBP, Method
from .logistic_detector import LogisticDetector
from .prototypes import FeatureScaler, Normalisation, Prototype, PrototypeSet
from .queries import Match, QueryAnswer, QueryEngine, WebQuery
from .question import AnswerKind, Asked, Description, Question, QuestionRelation
from .scene_json import evidence_from_json
from .scene_model import HybridMRF, RelationClique, SceneGraph
from .training_labels import AXES, FormationLabels, TrainingFormation, TrainingObject, axis_states
from .verb_effects import VerbEffectRule, active_verbs

__all__ = [
    "AXES",
    "LOG_ZERO",
    "PAPER",
    "Answer",
    "AnswerKind",
    "Asked",
    "AzimuthFeatures",
    "BPResult",
    "CompiledGraph",
    "ConceptDetector",
    "ConceptDetectors",
    "ConceptWeb",
    "Description",
    "FactorGraph",
    "FeatureScaler",
    "FormationLabels",
    "HybridMRF",
    "LogisticCalibrator",
    "LogisticDetector",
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
    "Question",
    "QuestionRelation",
    "Rates",
    "RelationClique",
    "RelationMatch",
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
    "VerbEffectRule",
    "WebQuery",
    "active_verbs",
    "answer_question",
    "axis_states",
    "azimuth_spectrum",
    "evaluate_tabletop",
    "evidence_from_json",
    "heading_invariant",
    "object_concept_beliefs",
    "parse_query",
    "parse_question",
    "query_text",
    "read_interpretation",
    "reverse_spatial",
    "table_v_pattern",
]
