"""A scene's raw features (:class:`SceneEvidence`) and the unary log-potentials made of them (:class:`SceneUnaries`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from ..vocabulary import TabletopVocabulary, load_tabletop_vocabulary
from .factor_graph import FloatArray

__all__ = ["SceneEvidence", "SceneUnaries", "effects_array", "reverse_spatial"]


def reverse_spatial(features: npt.ArrayLike, vocabulary: TabletopVocabulary | None = None) -> FloatArray:
    """The spatial vector of the same pair read the other way: relative xyz negated, the two visual
    blocks swapped."""
    voc = vocabulary if vocabulary is not None else load_tabletop_vocabulary()
    x = np.asarray(features, dtype=np.float64)
    r0, r1 = voc.spatial_blocks["relative_xyz"]
    a0, a1 = voc.spatial_blocks["visual_first"]
    b0, b1 = voc.spatial_blocks["visual_second"]
    out = x.copy()
    out[..., r0:r1] = -x[..., r0:r1]
    out[..., a0:a1] = x[..., b0:b1]
    out[..., b0:b1] = x[..., a0:a1]
    return out


@dataclass(frozen=True)
class SceneEvidence:
    """The raw features of one scene.

    ``entity[i]`` is object i's 91-vector; ``pair_features[i, j]`` the 135-vector with i first (diagonal
    unused); ``effects[i, v]`` the 66-vector of verb v's behaviour applied to object i (vocabulary verb
    order), NaNs where it was not applied; ``effects=None``: no behaviour was applied to any object.
    """

    object_ids: tuple[int, ...]
    entity: FloatArray
    pair_features: FloatArray
    effects: FloatArray | None = None

    def __post_init__(self) -> None:
        n = len(self.object_ids)
        if len(set(self.object_ids)) != n:
            raise InputError(f"object ids of a scene must be distinct, got {self.object_ids}")
        if self.entity.shape[0] != n or self.pair_features.shape[:2] != (n, n):
            raise InputError(
                f"scene evidence for {n} objects needs entity ({n}, d) and pair_features ({n}, {n}, d); got "
                f"{self.entity.shape} and {self.pair_features.shape}"
            )
        if self.effects is not None:
            voc = load_tabletop_vocabulary()
            want = (n, len(voc.verbs), voc.effect_length)
            if self.effects.shape != want:
                raise InputError(
                    f"effects must have the shape (objects, verbs, effect length) = {want}, got {self.effects.shape}; "
                    "NaN rows mark the behaviours not applied"
                )

    @property
    def n_objects(self) -> int:
        return len(self.object_ids)

    @classmethod
    def from_scene(cls, scene: Any, effects: Mapping[int, Mapping[str, npt.ArrayLike]] | None = None) -> SceneEvidence:
        """From a :class:`semantic_map.tabletop_data.Scene` (objects with ``entity``; pairs with both orders);
        ``effects``: object id -> {verb: the effect vector of that behaviour applied to it}."""
        ids = tuple(int(o.id) for o in scene.objects)
        pos = {oid: k for k, oid in enumerate(ids)}
        entity = np.stack([np.asarray(o.entity, dtype=np.float64) for o in scene.objects])
        n = len(ids)
        d = len(scene.pairs[0].features) if scene.pairs else load_tabletop_vocabulary().spatial_length
        pf = np.zeros((n, n, d))
        for p in scene.pairs:
            i, j = pos[p.first], pos[p.second]
            pf[i, j] = p.features
            pf[j, i] = p.features_reversed
        return cls(ids, entity, pf, effects_array(ids, effects))


def effects_array(
    object_ids: Sequence[int], effects: Mapping[int, Mapping[str, npt.ArrayLike]] | None
) -> FloatArray | None:
    """``{object id: {verb: effect vector}}`` as the (n, 13, 66) array of :class:`SceneEvidence` (None when
    no behaviour was applied)."""
    if not effects:
        return None
    voc = load_tabletop_vocabulary()
    pos = {oid: k for k, oid in enumerate(object_ids)}
    eff = np.full((len(object_ids), len(voc.verbs), voc.effect_length), np.nan)
    for oid, applied in effects.items():
        if oid not in pos:
            raise InputError(f"effects name object {oid}, which is not in the scene ({list(object_ids)})")
        for verb, vec in applied.items():
            if verb not in voc.verbs:
                raise InputError(f"effects of object {oid}: unknown verb {verb!r}; expected one of {voc.verbs}")
            row = np.asarray(vec, dtype=np.float64)
            if row.shape != (voc.effect_length,) or not np.isfinite(row).all():
                raise InputError(
                    f"effect of {verb!r} on object {oid} must be {voc.effect_length} finite numbers, "
                    f"got shape {row.shape}"
                )
            eff[pos[oid], voc.verbs.index(verb)] = row
    return eff


@dataclass(frozen=True)
class SceneUnaries:
    """Unary log-potentials of a scene's variables (the data term)."""

    object_ids: tuple[int, ...]
    noun: FloatArray  # (n, 6)
    adjective: FloatArray  # (n, K, 2)
    relation: dict[str, FloatArray]  # axis -> (n, n, 3); [i, j] read "i STATE j", used for i < j
    #: (n, 13, 2) over (active, not active): log P(active | effect) where the behaviour was applied, the log
    #: prior (the share of training applications that had the verb's effect) elsewhere; None: no verb variables
    verb: FloatArray | None = None
    verb_applied: npt.NDArray[np.bool_] | None = None  # (n, 13): which behaviours were applied
    detail: dict[str, FloatArray] = field(default_factory=dict)  # per-concept log P(member), for reports
