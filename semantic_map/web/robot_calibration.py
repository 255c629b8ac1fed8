"""Noun and adjective detectors taught how training objects look in robot-regime scenes.

The training objects are measured alone at the table centre; a robot sees them in a crowded scene, partly
hidden, far and near, through the scene's own segmentation. Calibration percepts are robot-regime scenes of
the *training* objects (the default model's, ``datasets/tabletop_large``; calibration seeds, never test seeds or
test objects): every percept that is one
object — it hosts exactly one true object and at least ``min_share`` of its pixels are that object's —
joins the training objects as another instance of its noun and adjectives. :func:`refit_on_percepts` then
refits the noun and adjective detectors (prototypes and calibration) on both, and fits the line-of-sight bias
of the percepts' centres (:mod:`semantic_map.web.sight_bias`: the relation detectors then read pair offsets
with each centre moved back along its sight line); given the file's calibration pairs, the laws of the horizontal
relation detectors are refitted on them (:mod:`.relation_calibration`); the verb detectors are left as they are.

Temperatures (:func:`fit_temperatures`). Fitted on the percepts it is then asked about, a classifier's
probabilities say how sure it is of objects it has seen; a robot's test objects are new instances. So the
percepts are split by object (scikit-learn's ``GroupKFold``, ``temperature_folds`` folds): the detectors are
refitted without the percepts of a fold's objects, read those percepts, and per exclusive group (the nouns,
each antonym pair) the temperature that makes these held-out readings most likely divides the final
detectors' logits (:meth:`~semantic_map.web.logistic_detector.LogisticDetector.set_temperatures`). A
temperature never changes which noun or adjective is most probable; it sets how far the web may move it.
Development seeds 101-130 (robot regime, 1581 objects, 3000 queries; 1431 percepts of calibration seeds
5001-5030), web without / with temperatures: nouns 1526 / 1530, queries 2792 / 2802 (the detectors alone: 1531,
2808 either way): the untempered adjectives were sure and wrong (a tool read "tall" at 1.00, the
thin/thick pair right 87 % of the time), the nouns less sure than they were right.

Clique weight (:mod:`semantic_map.web.clique_weight`). On the same tempered out-of-fold readings, the weight of
the web's noun-adjective cliques under which each percept's exact noun posterior (its noun reading, its adjective
readings and the cliques) gives the true nouns the largest likelihood; it is set on ``model.mrf``
(``HybridMRF.noun_adjective_weight``) and kept as ``model.calibration_clique_weight_``. The noun and adjective
classifiers read the same features, so on readings of unseen objects the cliques are worth less than a whole
second opinion: on the committed file the fit is about 0.25.

File: :mod:`.calibration_file` (the percepts, the pairs, their format). The pairs teach the horizontal relation
detectors' laws (:mod:`.relation_calibration`).
"""

from __future__ import annotations

import copy
import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..vocabulary import load_tabletop_vocabulary
from .calibration_file import (
    CALIBRATION_FILE,
    CALIBRATION_FORMAT,
    CalibrationFile,
    CalibrationPair,
    CalibrationPercept,
    calibration_pairs,
    calibration_percepts,
    calibration_text,
    dump_calibration,
    load_calibration,
    load_calibration_file,
)
from .clique_weight import fit_clique_weight
from .interpret import TabletopWebModel
from .logistic_detector import LogisticDetector, fit_temperature
from .relation_calibration import refit_relation_laws
from .sight_bias import SightBias, fit_sight_bias

__all__ = [
    "CALIBRATION_FILE",
    "CALIBRATION_FORMAT",
    "TEMPERATURE_FOLDS",
    "CalibrationFile",
    "CalibrationPair",
    "CalibrationPercept",
    "HeldOutReadings",
    "calibration_pairs",
    "calibration_percepts",
    "calibration_text",
    "dump_calibration",
    "fit_calibration_clique_weight",
    "fit_temperatures",
    "held_out_readings",
    "load_calibration",
    "load_calibration_file",
    "refit_on_percepts",
]

#: folds (by object) of the out-of-fold readings the temperatures are fitted on
TEMPERATURE_FOLDS = 5
#: how many shuffled assignments of the objects to the folds are pooled: one assignment leaves the temperatures at
#: the mercy of which objects happen to be held out together (5 folds: tall|short 0.92-1.42 over four
#: assignments; regenerating the file with 18 of its 1431 percepts changed moved it 0.93 -> 1.42); three pooled:
#: 0.95-1.02 over three disjoint seed triples, and that file change moves each temperature by at most 0.03
TEMPERATURE_REPEATS = 3

_log = logging.getLogger("semantic_map")
_LOG_FLOOR = float(np.log(np.finfo(np.float64).tiny))


def refit_on_percepts(
    model: TabletopWebModel,
    training_objects: Sequence[Any],
    percepts: Sequence[CalibrationPercept],
    temperature_folds: int = TEMPERATURE_FOLDS,
    temperature_repeats: int = TEMPERATURE_REPEATS,
    fit_clique_weight: bool = True,
    pairs: Sequence[CalibrationPair] = (),
) -> TabletopWebModel:
    """Refit ``model``'s noun and adjective detectors on the training objects (``split == "train"``) and the
    calibration percepts, then fit their temperatures (:func:`fit_temperatures`; ``temperature_folds`` < 2, a
    file without object ids or prototype detectors: none) and, on the same readings, the weight of the
    noun-adjective cliques (``fit_clique_weight``; :func:`fit_calibration_clique_weight`, set on ``model.mrf``);
    given calibration ``pairs`` of these percepts, refit the horizontal relation laws on them
    (:func:`~semantic_map.web.relation_calibration.refit_relation_laws`, kept as ``model.calibration_relation_laws_``,
    empty without pairs; their number as ``model.n_calibration_pairs_``). In place; returns the model."""
    if not percepts:
        raise InputError("no calibration percepts; generate them with tools/make_robot_calibration.py")
    if temperature_repeats < 1:
        raise InputError(f"temperature repeats must be >= 1, got {temperature_repeats!r}")
    train = [o for o in training_objects if getattr(o, "split", "train") == "train"]
    model.detectors.fit_entity_detectors([*train, *percepts])
    model.detectors.sight_bias_ = _sight_bias(percepts, model.detectors.vocabulary.nouns)
    model.n_calibration_percepts_ = len(percepts)  # type: ignore[attr-defined]
    model.n_calibration_pairs_ = len(pairs)  # type: ignore[attr-defined]
    temps: dict[str, float] = {}
    weight: float | None = None
    if temperature_folds >= 2:
        r = _pooled_readings(model, train, percepts, temperature_folds, tuple(range(temperature_repeats)))
        if r is not None:
            temps = _set_temperatures(model, r)
            if fit_clique_weight:
                weight = fit_calibration_clique_weight(model, r)
                model.mrf.noun_adjective_weight = weight
    model.calibration_temperatures_ = temps  # type: ignore[attr-defined]
    model.calibration_clique_weight_ = weight  # type: ignore[attr-defined]
    laws = refit_relation_laws(model, percepts, pairs) if pairs else {}
    model.calibration_relation_laws_ = laws  # type: ignore[attr-defined]
    return model


def _sight_bias(percepts: Sequence[CalibrationPercept], nouns: Sequence[str]) -> SightBias | None:
    """The line-of-sight bias of the percepts' centres (:mod:`semantic_map.web.sight_bias`); None when a percept
    has no recorded offset (a format /1 or /2 file)."""
    if any(p.centre_offset_m is None for p in percepts):
        _log.info("robot calibration: percepts without centre offsets; relations read uncorrected centres")
        return None
    blocks = load_tabletop_vocabulary().entity_blocks
    entity = np.stack([p.entity for p in percepts])
    centres, dims = entity[:, slice(*blocks["position_xyz"])], entity[:, slice(*blocks["dimensions_whd"])]
    offsets = np.stack([np.asarray(p.centre_offset_m) for p in percepts])
    labels = [p.noun for p in percepts]
    bias = fit_sight_bias(labels, centres, offsets, nouns, dims)
    pulls = bias.pulls_m(dims, len(percepts))
    typical = {
        n: round(1e3 * float(np.median(pulls[[lab == n for lab in labels], k])), 2)
        for k, n in enumerate(nouns)
        if n in labels
    }
    _log.info("robot calibration: line-of-sight bias of the calibration percepts, median (mm) %s", typical)
    return bias


@dataclass(frozen=True)
class HeldOutReadings:
    """How the noun and adjective classifiers read calibration percepts of objects they were fitted without
    (percept order): ``nouns`` (n, 6) and ``adjectives`` (n, 10, antonym pairs side by side) untempered
    log-probabilities, ``noun_labels`` (n,) and ``adjective_labels`` (n, 5: 0 the pair's first adjective) the
    truth."""

    nouns: np.ndarray
    adjectives: np.ndarray
    noun_labels: np.ndarray
    adjective_labels: np.ndarray


def held_out_readings(
    model: TabletopWebModel,
    training_objects: Sequence[Any],
    percepts: Sequence[CalibrationPercept],
    folds: int = TEMPERATURE_FOLDS,
    shuffle_seed: int | None = None,
) -> HeldOutReadings | None:
    """The calibration percepts read out of fold (scikit-learn's ``GroupKFold`` by ``object_id``: the classifiers
    refitted on the training objects and the other folds' percepts, with ``model``'s detector options; a training
    object a held-out percept shows — same id and noun, the file made from this training set — is left out with
    it, so the readings are of objects the classifiers have not seen in any form); None when
    that cannot be done (percepts without object ids, of fewer objects than ``folds``, prototype detectors).
    ``shuffle_seed``: the objects are assigned to the folds at random with this seed (None: GroupKFold's
    balanced assignment by group size)."""
    return _pooled_readings(model, training_objects, percepts, folds, (shuffle_seed,))


def _pooled_readings(
    model: TabletopWebModel,
    training_objects: Sequence[Any],
    percepts: Sequence[CalibrationPercept],
    folds: int,
    shuffle_seeds: Sequence[int | None],
) -> HeldOutReadings | None:
    """:func:`held_out_readings` of each fold assignment in ``shuffle_seeds``, concatenated in that order (the
    training rows built once for all of them)."""
    from sklearn.model_selection import GroupKFold

    det = model.detectors
    families = [getattr(det, "nouns_", None), getattr(det, "adjectives_", None)]
    if not all(isinstance(f, LogisticDetector) for f in families):
        _log.info("robot calibration: out-of-fold readings (and temperatures) need the logistic detectors; none made")
        return None
    ids = [p.object_id for p in percepts]
    if any(i is None for i in ids) or len(set(ids)) < folds:
        _log.info("robot calibration: percepts without object ids (or of under %d objects); no temperatures", folds)
        return None
    voc = det.vocabulary
    train = list(training_objects)
    x, noun_rows, adjective_rows, adjectives = det.entity_rows([*train, *percepts])
    members = [noun_rows, adjective_rows]
    n_train = len(train)
    cal = np.arange(n_train, len(x))
    # a training record of the object a percept shows (same id and noun: the file was made from this training
    # set's catalogue) is that object too, so a fold leaves it out with its percepts
    record_of = {(o.id, o.noun): i for i, o in enumerate(train)}
    shown = np.asarray([record_of.get((p.object_id, p.noun), -1) for p in percepts], dtype=np.intp)
    assignments = []  # per fold assignment, each fold's (training rows, held-out percepts), for both families
    for seed in shuffle_seeds:
        splitter = GroupKFold(n_splits=folds, shuffle=seed is not None, random_state=seed)
        assignments.append(
            [
                (np.concatenate([np.setdiff1d(np.arange(n_train), shown[out]), cal[keep]]), out)
                for keep, out in splitter.split(cal, groups=np.asarray(ids))
            ]
        )
    readings = []
    for family, member, concepts in zip(families, members, (voc.nouns, adjectives), strict=True):
        assert isinstance(family, LogisticDetector)
        runs = []
        for assignment in assignments:
            out_lp = np.empty((len(cal), len(concepts)))
            for rows, out in assignment:
                fit = copy.deepcopy(family).fit(x[rows], member[rows], concepts)
                out_lp[out] = fit.log_proba(x[cal[out]])[0]
            runs.append(out_lp)
        readings.append(np.maximum(np.concatenate(runs), _LOG_FLOOR))  # an underflowed 0 reads as log(tiny)
    repeats = len(shuffle_seeds)
    noun_member, adjective_member = members[0][cal], members[1][cal]
    adjective_labels = np.stack([adjective_member[:, 2 * k + 1] for k in range(len(voc.adjective_pairs))], axis=1)
    return HeldOutReadings(
        readings[0],
        readings[1],
        np.tile(noun_member.argmax(axis=1), repeats),
        np.tile(adjective_labels.astype(np.intp), (repeats, 1)),
    )


def fit_temperatures(
    model: TabletopWebModel,
    training_objects: Sequence[Any],
    percepts: Sequence[CalibrationPercept],
    folds: int = TEMPERATURE_FOLDS,
    repeats: int = TEMPERATURE_REPEATS,
) -> dict[str, float]:
    """Fit and set the temperatures of ``model``'s noun and adjective detectors on :func:`held_out_readings`
    (see the module docstring), pooled over ``repeats`` shuffled fold assignments (seeds 0, 1, ...); returns
    them by group ("nouns", "hard|soft", ...), empty when they cannot be fitted."""
    if repeats < 1:
        raise InputError(f"temperature repeats must be >= 1, got {repeats!r}")
    r = _pooled_readings(model, training_objects, percepts, folds, tuple(range(repeats)))
    return {} if r is None else _set_temperatures(model, r)


def _set_temperatures(model: TabletopWebModel, r: HeldOutReadings) -> dict[str, float]:
    """Fit the temperatures on out-of-fold readings and set them on ``model``'s detectors."""
    det = model.detectors
    voc = det.vocabulary
    pairs = ["|".join(pair) for pair in voc.adjective_pairs]
    temps = {"nouns": fit_temperature(r.nouns, r.noun_labels)}
    for k, name in enumerate(pairs):
        temps[name] = fit_temperature(r.adjectives[:, 2 * k : 2 * k + 2], r.adjective_labels[:, k])
    nouns, adjectives = det.nouns_, det.adjectives_
    assert isinstance(nouns, LogisticDetector) and isinstance(adjectives, LogisticDetector)  # held_out_readings checked
    nouns.set_temperatures([temps["nouns"]])
    adjectives.set_temperatures([temps[name] for name in pairs])
    _log.info("robot calibration: temperatures %s", {k: round(v, 3) for k, v in temps.items()})
    return temps


def fit_calibration_clique_weight(model: TabletopWebModel, readings: HeldOutReadings) -> float:
    """The noun-adjective clique weight (:func:`semantic_map.web.clique_weight.fit_clique_weight`) on the
    out-of-fold ``readings`` tempered by ``model``'s detectors (their temperatures already set) and ``model.web``'s
    cliques; the model is not changed."""
    nouns, adjectives = model.detectors.nouns_, model.detectors.adjectives_
    if not (isinstance(nouns, LogisticDetector) and isinstance(adjectives, LogisticDetector)):
        raise InputError("the clique weight is fitted on the logistic detectors' readings; the model has other ones")
    tables = [model.web.noun_adjective_table(k) for k in range(readings.adjective_labels.shape[1])]
    w = fit_clique_weight(
        nouns.temper(readings.nouns), adjectives.temper(readings.adjectives), np.stack(tables), readings.noun_labels
    )
    _log.info("robot calibration: noun-adjective clique weight %.3f", w)
    return w
