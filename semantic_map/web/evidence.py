"""The data term of the concept web: trained concept detectors turn a scene's features into unary factors.

Four detector families: nouns and adjectives on the entity vector (91), verbs on the effect vector (66), spatial
relations on the 135-vector of an ordered pair. Each detector gives per concept a calibrated ``P(member)``.
Nouns and adjectives are read by a discriminative classifier by default
(:class:`~semantic_map.web.logistic_detector.LogisticDetector`, one multinomial logistic regression per
exclusive group): its probabilities sum to one over the nouns and within each antonym pair, and the unary is
their log. Verbs and relations (and nouns and adjectives when asked) use prototypes + calibrated distances
(:class:`~semantic_map.web.calibration.ConceptDetector`); the unary of a variable that groups mutually
exclusive concepts is then the product of the binary evidences restricted to the consistent configurations:

- noun ``N_i`` (6 states): ``log P(c) + sum_{c' != c} log(1 - P(c'))``, i.e. up to a constant the log-odds
  (``noun_unary="odds"``, default), or ``log P(c)`` (``"proba"``);
- adjective pair ``A_i^k`` (2 states): ``log P(a) + log(1 - P(antonym))`` per state;
- relation axis ``R_ij`` (3 states, read "i STATE j"): the directed evidences of both orders: state
  "i on j" collects on(x_ij), below(x_ji), not below(x_ij), not on(x_ji); "neither" collects the four
  negatives. The two orders carry the same geometry, so each counts with weight ``pair_order_weight``
  (default 0.5: their average).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import InputError, ModelError
from ..tabletop_data import NEITHER, Axis, relation_axis
from ..vocabulary import TabletopVocabulary, load_tabletop_vocabulary
from .calibration import ConceptDetector
from .detector_defaults import FAMILY_DEFAULTS
from .factor_graph import FloatArray
from .heading import AzimuthFeatures, azimuth_features, dropped_columns, heading_invariant
from .logistic_detector import LogisticDetector
from .scene_evidence import SceneEvidence, SceneUnaries, effects_array, reverse_spatial
from .sight_bias import SightBias
from .support_rise import SUPPORT_RISE_M, SUPPORT_RISE_SCALE_M, check_support_rise, support_rise_log_gate
from .training_labels import AXES, FormationLabels, designed_axes
from .verb_effects import VerbEffectRule

__all__ = ["ConceptDetectors", "SceneEvidence", "SceneUnaries", "effects_array", "reverse_spatial"]


IntArray = npt.NDArray[np.intp]


def _flatten(blocks: list[IntArray]) -> tuple[IntArray, list[IntArray]]:
    """Concatenated columns, and each block's positions within them."""
    cols = np.concatenate(blocks)
    out, start = [], 0
    for b in blocks:
        out.append(np.arange(start, start + len(b)))
        start += len(b)
    return cols, out


class ConceptDetectors:
    """The four detector families, fitted on the training objects and formations.

    Parameters
    ----------
    detector : keyword arguments for every :class:`ConceptDetector` (normalisation, thresholds, folds ...).
    families : per-family keyword arguments over ``detector``, keys ``"nouns"``, ``"adjectives"``,
        ``"verbs"``, ``"relations"`` (default: the reconstruction's choices in :data:`FAMILY_DEFAULTS`).
    noun_unary : ``"odds"`` (default) or ``"proba"`` (see module docstring).
    pair_order_weight : weight of each of the two orders of a pair in the relation unary (default 0.5).
    augment_inverse : also train the relation prototypes on every formation read backwards (default True).
    exclude_position : leave the absolute position dimensions (entity ``position_xyz``; the position inside
        both visual blocks of a spatial vector) out of the noun, adjective and relation prototypes (default
        True). What an object is, and how two objects stand to each other, does not depend on where on the
        table they are; the dataset measures training objects at one place and scenes anywhere, which would
        make position spuriously "relevant". The relative xyz of a pair is kept; verbs keep everything
        (a push changes the position).
    azimuth : how the normal-azimuth histogram (robot frame) enters the noun and adjective prototypes
        (:class:`~semantic_map.web.heading.AzimuthFeatures`): ``"none"`` (default) leaves it out — it records
        the object's heading on the table and the side the camera sees, which a scene redraws for every
        object; ``"spectrum"`` keeps its heading-invariant Fourier magnitudes; ``"histogram"`` the paper's
        feature as measured. Relations and verbs are not affected.
    spatial_blocks : the blocks of the 135-vector the relation prototypes use. Default ``("relative_xyz",)``,
        the projective features; the paper also appends both objects' visual vectors, which here are measured
        with both objects in one depth frame (occlusion, a stacked object's segment) and, 132 dimensions
        against 3, swamp the geometry: on the development scenes the full vector decides 99.2 % of the
        relations, the projective block alone 99.9 %. What shape says about possible relations (nothing
        stands on a ball) enters through the web's noun-relation cliques instead. Pass all three blocks
        (with ``balance_blocks``) for the paper's variant.
    formation_labels : what a formation teaches the relation detectors (:class:`FormationLabels`).
        ``"axes"`` (default): the calibration learns from its physical truth on every axis (``Formation.axes``,
        the truth scene pairs are judged by) — it is a member of every relation that holds ("left" and
        "in_front_of" at once) and a non-member of all others, so the side-by-side pairs that stand less than
        the depth margin apart teach where "in front" ends. ``"designed"``: the designed relation only,
        negatives by ``formation_negatives``.
    stacked_negatives : under ``formation_labels="axes"``, whether the stacked formations (on / below) count as
        non-members of the horizontal relations when those are calibrated (default False; True: they are
        "neither" there by the truth). A stack's perceived horizontal offset is the camera's view of the front
        of a hidden support (up to 8 cm in depth): calibrated together with the side-by-side pairs, it moves the
        50 % point of "in front" from 3.8 cm to 4.9 cm (the truth's margin: 4 cm). Left out, the horizontal
        detectors learn from the pairs that stand side by side, and that a stacked pair is "neither"
        horizontally is the web's ``relation_exclusion`` clique (learned from the same per-axis truth).
        Development seeds 100-109 (realistic), relations with the web / prototypes alone: 97.1 / 95.3 % -> 98.1 /
        96.0 % (plain distances, presence clique on); with the defaults, 97.9 / 97.8 % (True) -> 99.3 / 99.2 %.
    support_rise_m, support_rise_scale_m : the support-rise gate of the vertical unary (:mod:`.support_rise`):
        "i on j" keeps its evidence only where i's top lies above j's by about ``support_rise_m`` (default 3 mm,
        over ``support_rise_scale_m``, default 1 mm); None turns it off. A ball that fell into a cup, read as
        stacked by the centre offsets, is then no longer "on" the cup. Robot-regime development seeds 101-150
        (web / detectors alone): relations 40001 / 39999 -> 40009 / 40003, queries 4787 / 4787 -> 4796 / 4787.
    prototype_labels : which formations make a relation's prototype under ``formation_labels="axes"``:
        ``"designed"`` (default) — those designed in it, the typical instances (a "left" pair is built well to
        the left; one that happens to stand 5 cm in front is a marginal "in front"); ``"axes"`` — every pair in
        which it holds. Marginal members widen the prototype's spread until its own axis becomes irrelevant
        ('*', variance > ``sigma2_high``) and the distance stops measuring it. The calibration uses the truth
        either way.
    formation_negatives : with ``formation_labels="designed"``, which formations count as non-members when a
        relation detector is calibrated: ``"exclusive"`` (default) — only those whose label excludes the
        relation (its inverse, and for the horizontal relations the stacked formations, which are "neither"
        on the other axes); a formation labelled "left" says nothing about whether its pair also stands in
        front, so it does not count for in_front_of/behind. ``"all"``: every other formation.
    balance_blocks : weigh the feature blocks equally in a distance (entity: visual / audio / haptic /
        proprioceptive; spatial: the used blocks) instead of by their number of relevant dimensions
        (default False; see :class:`~semantic_map.web.prototypes.PrototypeSet` ``blocks``).
    verb_rule : which effects count as each verb's (:class:`~semantic_map.web.verb_effects.VerbEffectRule`): the
        verb labels of the training applications. A verb's prototype is made from the applications of its
        behaviour that had its effect; its calibration learns from every training effect, a member where the rule
        reads the verb's effect in it.
    vocabulary : the tabletop vocabulary (default: shipped).

    Learned state beyond ``fit``: ``sight_bias_`` — the line-of-sight bias of robot-regime percept centres
    (:mod:`semantic_map.web.sight_bias`, set by the robot calibration; None: centres read as measured).
    """

    #: set by :func:`semantic_map.web.robot_calibration.refit_on_percepts`; None: no correction
    sight_bias_: SightBias | None = None

    def __init__(
        self,
        detector: dict[str, Any] | None = None,
        families: dict[str, dict[str, Any]] | None = None,
        noun_unary: str = "odds",
        pair_order_weight: float = 0.5,
        augment_inverse: bool = True,
        exclude_position: bool = True,
        azimuth: AzimuthFeatures | str = AzimuthFeatures.NONE,
        spatial_blocks: Sequence[str] = ("relative_xyz",),
        balance_blocks: bool = False,
        formation_negatives: str = "exclusive",
        formation_labels: FormationLabels | str = FormationLabels.AXES,
        prototype_labels: FormationLabels | str = FormationLabels.DESIGNED,
        stacked_negatives: bool = False,
        support_rise_m: float | None = SUPPORT_RISE_M,
        support_rise_scale_m: float = SUPPORT_RISE_SCALE_M,
        verb_rule: VerbEffectRule | None = None,
        vocabulary: TabletopVocabulary | None = None,
    ) -> None:
        self.stacked_negatives = bool(stacked_negatives)
        if support_rise_m is not None:
            check_support_rise(support_rise_m, support_rise_scale_m)
        self.support_rise_m = None if support_rise_m is None else float(support_rise_m)
        self.support_rise_scale_m = float(support_rise_scale_m)
        self.verb_rule = verb_rule if verb_rule is not None else VerbEffectRule()
        self.formation_labels = FormationLabels(formation_labels)
        self.prototype_labels = FormationLabels(prototype_labels)
        if noun_unary not in ("odds", "proba"):
            raise InputError(f"noun_unary must be 'odds' or 'proba', got {noun_unary!r}")
        self.detector = dict(detector or {})
        fam = {k: dict(v) for k, v in FAMILY_DEFAULTS.items()} if families is None else {}
        for k, v in (families or {}).items():
            if k not in FAMILY_DEFAULTS:
                raise InputError(f"unknown detector family {k!r}; expected one of {tuple(FAMILY_DEFAULTS)}")
            fam[k] = dict(v)
        self.families = fam
        self.noun_unary = noun_unary
        self.pair_order_weight = float(pair_order_weight)
        self.augment_inverse = bool(augment_inverse)
        self.exclude_position = bool(exclude_position)
        self.azimuth = azimuth_features(azimuth)
        self.vocabulary = vocabulary if vocabulary is not None else load_tabletop_vocabulary()
        unknown = set(spatial_blocks) - set(self.vocabulary.spatial_blocks)
        if unknown or not spatial_blocks:
            raise InputError(
                f"spatial_blocks must name blocks of {tuple(self.vocabulary.spatial_blocks)}, got {spatial_blocks}"
            )
        self.spatial_blocks = tuple(spatial_blocks)
        self.balance_blocks = bool(balance_blocks)
        if formation_negatives not in ("exclusive", "all"):
            raise InputError(f"formation_negatives must be 'exclusive' or 'all', got {formation_negatives!r}")
        self.formation_negatives = formation_negatives

    def _columns(self) -> tuple[IntArray, list[IntArray], IntArray, list[IntArray]]:
        """The entity and spatial dimensions the prototypes use, and their blocks (as positions among them)."""
        voc = self.vocabulary
        p0, p1 = voc.entity_blocks["position_xyz"]
        ent_blocks = {
            "visual": np.arange(voc.entity_blocks["position_xyz"][0], voc.entity_blocks["shape_index_hist"][1]),
            "audio": np.arange(*voc.entity_blocks["audio_mfcc_range"]),
            "haptic": np.arange(*voc.entity_blocks["haptic_index_finger"]),
            "proprioceptive": np.arange(*voc.entity_blocks["proprioceptive_index_finger"]),
        }
        spa_blocks = {name: np.arange(*voc.spatial_blocks[name]) for name in self.spatial_blocks}
        if self.exclude_position:
            ent_blocks["visual"] = ent_blocks["visual"][(ent_blocks["visual"] < p0) | (ent_blocks["visual"] >= p1)]
            for name in ("visual_first", "visual_second"):
                if name in spa_blocks:
                    start = voc.spatial_blocks[name][0]
                    cols = spa_blocks[name]
                    spa_blocks[name] = cols[(cols < start + p0) | (cols >= start + p1)]
        dropped = dropped_columns(self._azimuth_block(), self.azimuth)
        ent_blocks["visual"] = ent_blocks["visual"][~np.isin(ent_blocks["visual"], dropped)]
        return (*_flatten(list(ent_blocks.values())), *_flatten(list(spa_blocks.values())))

    def _azimuth_block(self) -> tuple[int, int]:
        return self.vocabulary.entity_blocks["normal_azimuth_hist"]

    def _entity(self, entity: npt.ArrayLike) -> FloatArray:
        """Entity vectors as the noun and adjective prototypes read them (the ``azimuth`` option applied),
        restricted to their columns."""
        x, _ = heading_invariant(entity, self._azimuth_block(), self.azimuth)
        return x[:, self.entity_columns_]

    def _known(self, label: str, concept: str) -> bool:
        """Whether a formation labelled ``label`` tells if its pair stands in relation ``concept``."""
        if self.formation_negatives == "all" or label == concept:
            return True
        return relation_axis(concept) in designed_axes(label)

    def _relation_labels(
        self, formations: Sequence[Any]
    ) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
        """(prototype membership, calibration membership, known), each (n formations, 6 relations)."""
        rels = self.vocabulary.spatial_relations
        designed = np.array([[f.relation == r for r in rels] for f in formations])
        if self.formation_labels is FormationLabels.DESIGNED:
            return designed, designed, np.array([[self._known(f.relation, r) for r in rels] for f in formations])
        truth = np.array([[r in f.relations for r in rels] for f in formations])
        proto = truth if self.prototype_labels is FormationLabels.AXES else designed
        known = np.ones(truth.shape, dtype=bool)
        if not self.stacked_negatives:
            stacked = np.array([f.axes[Axis.VERTICAL] != NEITHER for f in formations])
            horizontal = np.array([r not in AXES["vertical"] for r in rels])
            known[np.ix_(stacked, horizontal)] = False
        return proto, truth, known

    def _entity_detector(self, family: str, blocks: list[IntArray]) -> ConceptDetector | LogisticDetector:
        """The noun or adjective detector: the family's ``"classifier"`` (``"prototypes"``, default, or
        ``"logistic"``: mutually exclusive concepts only)."""
        options = self.families.get(family, {})
        classifier = options.get("classifier", "prototypes")
        if classifier == "logistic":
            pairs = [[2 * k, 2 * k + 1] for k in range(len(self.vocabulary.adjective_pairs))]
            groups = pairs if family == "adjectives" else None  # the nouns are one exclusive group
            return LogisticDetector(groups, **{k: v for k, v in options.items() if k != "classifier"})
        if classifier != "prototypes":
            raise InputError(
                f"detector family {family!r}: classifier must be 'prototypes' or 'logistic', got {classifier!r}"
            )
        return self._detector(family, blocks)

    def _detector(self, family: str, blocks: list[IntArray]) -> ConceptDetector:
        options = {k: v for k, v in self.families.get(family, {}).items() if k != "classifier"}
        if self.families.get(family, {}).get("classifier", "prototypes") != "prototypes":
            raise InputError(f"detector family {family!r} has only the prototype detector; drop its 'classifier'")
        kwargs = {**self.detector, **options}
        if kwargs.pop("balance_blocks", self.balance_blocks):
            kwargs["blocks"] = [b.tolist() for b in blocks]
        return ConceptDetector(**kwargs)

    def entity_rows(
        self, records: Sequence[Any]
    ) -> tuple[FloatArray, npt.NDArray[np.bool_], npt.NDArray[np.bool_], list[str]]:
        """What the noun and adjective detectors are fitted on: (features as they read them, noun membership
        (n, 6), adjective membership (n, 10), the ten adjectives in pair order) of ``records`` — anything with
        ``entity``, ``noun`` and ``adjective_labels``."""
        voc = self.vocabulary
        entity = self._entity(np.stack([np.asarray(r.entity, dtype=np.float64) for r in records]))
        nouns = np.array([[r.noun == n for n in voc.nouns] for r in records])
        adjectives = [a for pair in voc.adjective_pairs for a in pair]
        adj = np.array([[a in r.adjective_labels for a in adjectives] for r in records])
        return entity, nouns, adj, adjectives

    def fit_entity_detectors(self, records: Sequence[Any]) -> ConceptDetectors:
        """(Re)fit the noun and adjective detectors on ``records`` (:meth:`entity_rows`: training objects, and
        percepts of them as a robot sees them)."""
        _, ent_blocks, _, _ = self._columns()
        entity, nouns, adj, adjectives = self.entity_rows(records)
        self.nouns_ = self._entity_detector("nouns", ent_blocks).fit(entity, nouns, self.vocabulary.nouns)
        self.adjectives_ = self._entity_detector("adjectives", ent_blocks).fit(entity, adj, adjectives)
        return self

    def fit(self, objects: Sequence[Any], formations: Sequence[Any]) -> ConceptDetectors:
        """``objects``: training :class:`~semantic_map.tabletop_data.TabletopObject` records; ``formations``:
        :class:`~semantic_map.tabletop_data.Formation` records among them."""
        voc = self.vocabulary
        if not objects or not formations:
            raise ModelError("detectors need training objects and formations; the training split is empty")
        self.entity_columns_, _, self.spatial_columns_, spa_blocks = self._columns()
        self.fit_entity_detectors(objects)
        # verbs: every effect of the training set; a verb's prototype from the applications of its own
        # behaviour that had its effect, the calibration from every effect the rule reads as the verb's
        effects = np.stack([np.asarray(o.effects[v], dtype=np.float64) for o in objects for v in voc.verbs])
        applied = np.tile(np.eye(len(voc.verbs), dtype=bool), (len(objects), 1))
        has_effect = self.verb_rule.membership(effects, voc)
        proto = applied & has_effect
        # a verb whose behaviour never had its effect, or whose effect every training effect (or none) shows,
        # has no prototype or no calibration: its unary stays the prior, whatever the effect
        ok: npt.NDArray[np.bool_] = np.asarray(proto.any(axis=0) & has_effect.any(axis=0) & ~has_effect.all(axis=0))
        self.verb_detected_: tuple[str, ...] = tuple(v for v, k in zip(voc.verbs, ok, strict=True) if k)
        if ok.any():
            self.verbs_ = self._detector("verbs", [np.arange(effects.shape[1])]).fit(
                effects, proto[:, ok], self.verb_detected_, None, has_effect[:, ok]
            )
        # the prior P(active) of each verb: the share of its applications that had its effect
        share = (applied & has_effect).sum(axis=0) / np.maximum(applied.sum(axis=0), 1)
        self.verb_prior_: FloatArray = np.clip(share, 1e-3, 1 - 1e-3)
        spatial = np.stack([np.asarray(f.features, dtype=np.float64) for f in formations])
        proto_member, rel_member, known = self._relation_labels(formations)
        if self.augment_inverse:
            spatial = np.concatenate([spatial, reverse_spatial(spatial, voc)])
            inverse = [voc.spatial_relations.index(voc.inverse_relation[r]) for r in voc.spatial_relations]
            proto_member = np.concatenate([proto_member, proto_member[:, inverse]])
            rel_member = np.concatenate([rel_member, rel_member[:, inverse]])
            known = np.concatenate([known, known[:, inverse]])
        self.relations_ = self._detector("relations", spa_blocks).fit(
            spatial[:, self.spatial_columns_], proto_member, voc.spatial_relations, known, rel_member
        )
        return self

    def _pair_features(self, evidence: SceneEvidence, noun: FloatArray) -> FloatArray:
        """The scene's pair features, their relative xyz corrected for the line-of-sight bias under the noun
        unaries when the detectors carry one (``sight_bias_``, set by the robot calibration)."""
        bias = self.sight_bias_
        if bias is None:
            return evidence.pair_features
        r0, r1 = self.vocabulary.spatial_blocks["relative_xyz"]
        p = np.exp(noun - noun.max(axis=1, keepdims=True))
        out = np.array(evidence.pair_features, dtype=np.float64)
        blocks = self.vocabulary.entity_blocks
        centres = evidence.entity[:, slice(*blocks["position_xyz"])]
        dims = evidence.entity[:, slice(*blocks["dimensions_whd"])]
        out[:, :, r0:r1] = bias.corrected_relative_xyz(
            out[:, :, r0:r1], centres, p / p.sum(axis=1, keepdims=True), dims
        )
        return out

    def unaries(self, evidence: SceneEvidence) -> SceneUnaries:
        if not hasattr(self, "relations_"):
            raise ModelError("ConceptDetectors are not fitted; call fit(train_objects, formations) first")
        voc = self.vocabulary
        n = evidence.n_objects
        entity = self._entity(evidence.entity)
        lp, lq = self.nouns_.log_proba(entity)
        # a classifier over the exclusive nouns gives P(noun) itself; binary evidences combine as products
        odds = self.noun_unary == "odds" and not getattr(self.nouns_, "exclusive", False)
        noun = lp + (lq.sum(axis=1, keepdims=True) - lq) if odds else lp
        ap, aq = self.adjectives_.log_proba(entity)
        k = len(voc.adjective_pairs)
        ap, aq = ap.reshape(n, k, 2), aq.reshape(n, k, 2)
        if getattr(self.adjectives_, "exclusive", False):  # P(adjective) of its pair: its antonym's complement
            adjective = np.stack([ap[:, :, 0], ap[:, :, 1]], axis=2)
        else:
            adjective = np.stack([ap[:, :, 0] + aq[:, :, 1], ap[:, :, 1] + aq[:, :, 0]], axis=2)
        flat = self._pair_features(evidence, noun).reshape(n * n, -1)[:, self.spatial_columns_]
        rp, rq = self.relations_.log_proba(flat)
        rp, rq = rp.reshape(n, n, -1), rq.reshape(n, n, -1)
        rels = {r: i for i, r in enumerate(voc.spatial_relations)}
        w = self.pair_order_weight
        relation: dict[str, FloatArray] = {}
        for axis, (r0, r1) in AXES.items():
            a, b = rels[r0], rels[r1]
            p0, p1, q0, q1 = rp[:, :, a], rp[:, :, b], rq[:, :, a], rq[:, :, b]
            p0t, p1t, q0t, q1t = p0.T, p1.T, q0.T, q1.T  # the same concepts read from j's side
            s0 = w * (p0 + q1) + w * (p1t + q0t)  # i r0 j  <=>  j r1 i
            s1 = w * (p1 + q0) + w * (p0t + q1t)  # i r1 j  <=>  j r0 i
            s2 = w * (q0 + q1) + w * (q0t + q1t)
            relation[axis] = np.stack([s0, s1, s2], axis=2)
        if self.support_rise_m is not None:  # "i on j" needs i's top above j's (:mod:`.support_rise`)
            gate = support_rise_log_gate(evidence.entity, voc, self.support_rise_m, self.support_rise_scale_m)
            relation["vertical"][:, :, 0] += gate
            relation["vertical"][:, :, 1] += gate.T
        # verbs: the prior where no behaviour was applied, the verb detector's P(active | effect) where one was
        prior = self.verb_prior_
        verb = np.broadcast_to(np.stack([np.log(prior), np.log1p(-prior)], axis=1), (n, len(voc.verbs), 2)).copy()
        applied: npt.NDArray[np.bool_] = np.zeros((n, len(voc.verbs)), dtype=bool)
        if evidence.effects is not None:
            applied = np.asarray(~np.isnan(evidence.effects).any(axis=2))  # (n, 13): behaviour applied
            detected = np.array([v in self.verb_detected_ for v in voc.verbs])
            rows, cols = np.nonzero(applied & detected)
            if len(rows):
                col = np.cumsum(detected) - 1  # a verb's column among the detected ones
                vp, vq = self.verbs_.log_proba(evidence.effects[rows, cols])
                verb[rows, cols, 0] = vp[np.arange(len(rows)), col[cols]]
                verb[rows, cols, 1] = vq[np.arange(len(rows)), col[cols]]
        return SceneUnaries(
            object_ids=evidence.object_ids,
            noun=noun,
            adjective=adjective,
            relation=relation,
            verb=verb,
            verb_applied=applied,
            detail={"noun_log_p": lp, "adjective_log_p": ap.reshape(n, -1), "relation_log_p": rp},
        )
