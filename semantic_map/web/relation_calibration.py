"""The horizontal relation detectors' laws, taught on pairs of robot-regime percepts.

The relation detectors are fitted on the training formations: a prototype per relation, and a law
``P(member | distance to the prototype)`` (:class:`~semantic_map.web.calibration.LogisticCalibrator`) that steps
where the formations' members end and their non-members begin. Few formations stand near a relation's margin, so
where each law crosses 50 % is set by the few that do: on the committed data, for two objects 4 cm apart, "behind"
reads 0.54 and "in front of" 0.33, "left of" 0.47 and "right of" 0.51 — the four laws cross at 3.9-4.3 cm. A
robot sees a pair through its own segmentation, each centre a few millimetres off, and the calibration scenes
show thousands of such pairs of one-object percepts, with the truth of their objects
(:func:`~semantic_map.web.calibration_file.calibration_pairs`).

:func:`refit_relation_laws` keeps the prototypes and refits the law of each horizontal relation (left, right, in
front of, behind) on those pairs: each pair in both orders, its spatial vector built from the two percepts'
entities (:func:`~semantic_map.tabletop_data.spatial_vector`) with the relative xyz corrected for the line-of-sight
bias under the percepts' true nouns (:meth:`~semantic_map.web.sight_bias.SightBias.shifts_m`; a scene's pairs are
corrected under its noun readings), its distance to the relation's prototype, and whether the relation holds.
Stacked pairs do not enter (by the truth they are "neither" horizontally, which is the web's exclusion clique;
the formations' laws leave them out too, ``ConceptDetectors(stacked_negatives=False)``). The vertical laws stay
the formations': the calibration scenes' stacks are mostly merged into one percept or show a part of an object, and
a few dozen stacked pairs of one-object percepts against the formations' 200 designed stacks would teach little.
A relation with fewer than ``min_pairs`` members or non-members among the pairs keeps its law.

Development seeds 101-150 (robot regime, 250 scenes, 40248 relation decisions, 5000 queries), web / detectors alone,
with the laws refitted on the 7525 unstacked pairs of calibration seeds 5001-5030: relations 40009 / 40003 -> 40028 /
40021, queries 4796 / 4787 -> 4797 / 4788.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import InputError
from ..tabletop_data import NEITHER, Axis, inverse_value, relation_axis, spatial_vector
from .calibration import ConceptDetector
from .calibration_file import CalibrationPair, CalibrationPercept
from .factor_graph import FloatArray
from .scene_evidence import reverse_spatial

__all__ = ["MIN_RELATION_PAIRS", "calibration_pair_features", "refit_relation_laws"]

#: fewer members or non-members of a relation among the calibration pairs than this: its law is not refitted
MIN_RELATION_PAIRS = 100

_log = logging.getLogger("semantic_map")


def calibration_pair_features(
    model: Any, percepts: Sequence[CalibrationPercept], pairs: Sequence[CalibrationPair]
) -> tuple[FloatArray, list[dict[str, str]]]:
    """Each pair's spatial vector in both orders, (2 m, spatial length): rows 0..m-1 "first REL second", rows
    m..2m-1 read backwards; the relative xyz corrected for ``model.detectors.sight_bias_`` (when set) under the
    percepts' true nouns. Returns the vectors and the truth of each row per axis (``Axis`` value -> relation)."""
    det = model.detectors
    voc = det.vocabulary
    n = len(percepts)
    bad = [(q.first, q.second) for q in pairs if not (0 <= q.first < n and 0 <= q.second < n) or q.first == q.second]
    if bad:
        raise InputError(f"calibration pairs name percepts {bad[:3]} outside 0..{n - 1} (or one percept twice)")
    v0, v1 = voc.spatial_blocks["visual_first"]
    visual = slice(0, v1 - v0)  # an object's visual block in the spatial vector: its entity's first entries
    entity = np.stack([np.asarray(p.entity, dtype=np.float64) for p in percepts])
    first = np.asarray([q.first for q in pairs], dtype=np.intp)
    second = np.asarray([q.second for q in pairs], dtype=np.intp)
    forward = spatial_vector(entity[first, visual], entity[second, visual])
    r0 = voc.spatial_blocks["relative_xyz"][0]
    bias = det.sight_bias_
    if bias is not None:
        blocks = voc.entity_blocks
        truth = np.zeros((n, len(voc.nouns)))
        truth[np.arange(n), [voc.nouns.index(p.noun) for p in percepts]] = 1.0
        shift = bias.shifts_m(
            entity[:, slice(*blocks["position_xyz"])], truth, entity[:, slice(*blocks["dimensions_whd"])]
        )
        forward[:, r0 : r0 + 2] -= shift[first] - shift[second]
    axes = [dict(q.axes) for q in pairs]
    inverse = [{k: inverse_value(v) for k, v in a.items()} for a in axes]
    return np.concatenate([forward, reverse_spatial(forward, voc)]), axes + inverse


def refit_relation_laws(
    model: Any,
    percepts: Sequence[CalibrationPercept],
    pairs: Sequence[CalibrationPair],
    min_pairs: int = MIN_RELATION_PAIRS,
) -> dict[str, tuple[float, float]]:
    """Refit the laws of ``model``'s horizontal relation detectors on the calibration ``pairs`` (see the module
    docstring), in place; returns the refitted laws, relation -> (intercept, slope per unit distance). Empty when the
    relation detector is not a prototype detector or no relation has ``min_pairs`` members and non-members."""
    if min_pairs < 1:
        raise InputError(f"min_pairs must be >= 1, got {min_pairs!r}")
    det = model.detectors
    rel = getattr(det, "relations_", None)
    if not isinstance(rel, ConceptDetector) or rel.calibrator_.shared:
        _log.info("robot calibration: the relation detector has no per-relation laws; relations stay as trained")
        return {}
    if not pairs:
        return {}
    features, axes = calibration_pair_features(model, percepts, pairs)
    distances = rel.distances(features[:, det.spatial_columns_])
    unstacked = np.asarray([a[Axis.VERTICAL.value] == NEITHER for a in axes])
    out: dict[str, tuple[float, float]] = {}
    for c, name in enumerate(rel.concepts_):
        axis = relation_axis(name)
        if axis == Axis.VERTICAL:
            continue
        member = np.asarray([a[axis.value] == name for a in axes])[unstacked]
        if min(int(member.sum()), int((~member).sum())) < min_pairs:
            _log.info("robot calibration: %d members of %r among the calibration pairs; law kept", member.sum(), name)
            continue
        rel.calibrator_.refit_concept(c, distances[unstacked, c], member)
        out[name] = (float(rel.calibrator_.intercept_[c]), float(rel.calibrator_.coef_[c]))
    _log.info(
        "robot calibration: horizontal relation laws refitted on %d unstacked calibration pairs: %s",
        int(unstacked.sum()) // 2,
        sorted(out),
    )
    return out
