"""Concept prototypes (Section III.A of the concept-web paper): per dimension a mean, a variance and a symbol.

Features are first normalised on the training set (:class:`FeatureScaler`). Per concept and dimension, over
the concept's training instances: ``'*'`` when the variance exceeds ``sigma2_high`` (irrelevant: excluded
from every comparison), else ``'+'`` when the mean exceeds ``mu_high``, ``'-'`` when it is below ``mu_low``,
else ``'0'`` (qualitatively unchanged / similar). The distance of an instance to a concept is the Euclidean
distance to the prototype means over the concept's relevant dimensions, normalised by their count:
``d = sqrt(sum_relevant (x - mu)^2 / n_relevant)``.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import numpy.typing as npt
from sklearn.preprocessing import MinMaxScaler, StandardScaler

from ..errors import InputError, ModelError
from .factor_graph import FloatArray

__all__ = ["FeatureScaler", "Normalisation", "Prototype", "PrototypeSet"]

log = logging.getLogger("semantic_map.web.prototypes")

BoolArray = npt.NDArray[np.bool_]


class Normalisation(StrEnum):
    """How each feature dimension is made comparable with the others (fitted on the training set)."""

    MINMAX = "minmax"  # the training range maps onto [-1, 1]
    TWO_SIGMA = "two_sigma"  # mean -/+ 2 standard deviations map onto [-1, 1] (a range robust to outliers)
    ZSCORE = "zscore"  # zero mean, unit variance on the training set
    NONE = "none"


class FeatureScaler:
    """Per-dimension affine normalisation ``(x - centre_) / scale_`` fitted on training rows.

    Parameters
    ----------
    mode : :class:`Normalisation` (default ``"minmax"``: the training range maps onto [-1, 1]).
    clip : normalised values are clipped to ``[-clip, clip]`` (default 2.0: at most one training range
        beyond it), so that a near-constant training dimension cannot blow up the distance of a new
        instance; ``None`` disables clipping.
    min_scale : a dimension whose training scale is below this is only centred (scale 1; default 1e-9).
    """

    def __init__(
        self, mode: Normalisation | str = Normalisation.MINMAX, clip: float | None = 2.0, min_scale: float = 1e-9
    ) -> None:
        self.mode = Normalisation(mode)
        if clip is not None and clip <= 0:
            raise InputError(f"clip must be positive or None, got {clip!r}")
        self.clip = clip
        self.min_scale = float(min_scale)

    def fit(self, X: npt.ArrayLike) -> FeatureScaler:
        x = _matrix(X, "training features")
        # The statistics are scikit-learn's; the affine map and the clipping stay here: MinMaxScaler sends a
        # constant training dimension to the low end of its range (-1), where this scaler only centres it
        # (0: a constant dimension reads '0', "unchanged", in every prototype), and neither scaler clips
        # beyond a multiple of the range.
        if self.mode is Normalisation.MINMAX:
            mm = MinMaxScaler().fit(x)
            lo, hi = mm.data_min_, mm.data_max_
            centre, scale = (lo + hi) / 2.0, (hi - lo) / 2.0
        elif self.mode in (Normalisation.ZSCORE, Normalisation.TWO_SIGMA):
            st = StandardScaler().fit(x)
            centre = st.mean_
            scale = np.sqrt(st.var_) * (2.0 if self.mode is Normalisation.TWO_SIGMA else 1.0)
        else:
            centre, scale = np.zeros(x.shape[1]), np.ones(x.shape[1])
        scale = np.where(scale > self.min_scale, scale, 1.0)
        self.centre_: FloatArray = centre
        self.scale_: FloatArray = scale
        return self

    def transform(self, X: npt.ArrayLike) -> FloatArray:
        if not hasattr(self, "centre_"):
            raise ModelError("FeatureScaler is not fitted; call fit(training_features) first")
        x = np.asarray(X, dtype=np.float64)
        if x.shape[-1] != self.centre_.shape[0]:
            raise InputError(
                f"features have {x.shape[-1]} dimensions, the scaler was fitted on {self.centre_.shape[0]}"
            )
        z = (x - self.centre_) / self.scale_
        return np.asarray(z if self.clip is None else np.clip(z, -self.clip, self.clip))


def _matrix(X: npt.ArrayLike, what: str) -> FloatArray:
    x = np.asarray(X, dtype=np.float64)
    if x.ndim != 2 or x.shape[0] == 0:
        raise InputError(f"{what} must be a non-empty (n, d) matrix, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise InputError(f"{what} hold NaN or infinite values; clean the features first")
    return x


@dataclass(frozen=True)
class Prototype:
    """One concept's prototype: means, variances, the symbol string and the relevant dimensions."""

    concept: str
    mean: FloatArray
    variance: FloatArray
    symbols: str
    relevant: BoolArray
    n_instances: int

    def distance(self, X: npt.ArrayLike) -> FloatArray:
        """Normalised (two-sided) Euclidean distance of each row of ``X`` over the relevant dimensions."""
        x = np.atleast_2d(np.asarray(X, dtype=np.float64))
        diff = (x[:, self.relevant] - self.mean[self.relevant]) ** 2
        return np.asarray(np.sqrt(diff.sum(axis=1) / max(int(self.relevant.sum()), 1)))


class PrototypeSet:
    """Prototypes of a set of concepts over one feature space (nouns and adjectives: entity; verbs: effect;
    spatial relations: the 135-vector of a pair).

    Parameters
    ----------
    mu_high, mu_low : mean thresholds for ``'+'`` and ``'-'`` (paper: 0.1 and -0.1).
    sigma2_high : variance above which a dimension is irrelevant, ``'*'`` (paper: 0.055).
    sigma2_zero : variance above which a dimension whose mean lies between ``mu_low`` and ``mu_high`` is
        irrelevant rather than ``'0'`` (default None: ``sigma2_high``, the paper's single threshold). A
        ``'0'`` claims "unchanged" / "the two objects agree here"; a tighter bound keeps a loosely spread
        cross-axis offset (how far in front a *left* object stands) from becoming a requirement.
    min_relevant : if fewer dimensions pass ``sigma2_high``, the ``min_relevant`` dimensions of smallest
        variance are used instead, so that every concept has a distance (default 1).
    one_sided : read ``'+'`` as "at least the mean" and ``'-'`` as "at most the mean": an instance beyond
        the mean on the prototype's side is not farther from the concept (default False: the paper's
        two-sided Euclidean distance). ``'0'`` dimensions stay two-sided.
    blocks : optional partition of the dimensions into feature blocks (sequences of column indices, e.g.
        visual / audio / haptic / proprioceptive). With blocks, the squared distance is the mean over the
        blocks that hold relevant dimensions of each block's count-normalised squared distance, so that a
        3-dimensional block weighs as much as a 60-dimensional one. Default None: one block (the paper).
    standardise : divide each relevant dimension's difference by the concept's own standard deviation there
        (floored at ``min_sd``), a diagonal Mahalanobis distance (default False: the paper's plain Euclidean
        distance). A concept tight on one dimension and loose on another (a stack: within 2 cm horizontally,
        its height offset spread over 10 cm) then weighs a departure by how unusual it is for the concept.
    min_sd : floor of the standard deviation under ``standardise`` (normalised units, default 0.02).
    """

    def __init__(
        self,
        mu_high: float = 0.1,
        mu_low: float = -0.1,
        sigma2_high: float = 0.055,
        min_relevant: int = 1,
        one_sided: bool = False,
        blocks: Sequence[Sequence[int]] | None = None,
        sigma2_zero: float | None = None,
        standardise: bool = False,
        min_sd: float = 0.02,
    ) -> None:
        if min_sd <= 0:
            raise InputError(f"min_sd must be positive, got {min_sd!r}")
        self.standardise = bool(standardise)
        self.min_sd = float(min_sd)
        if mu_low > mu_high:
            raise InputError(f"mu_low ({mu_low}) must not exceed mu_high ({mu_high})")
        if sigma2_high <= 0:
            raise InputError(f"sigma2_high must be positive, got {sigma2_high!r}")
        self.mu_high = float(mu_high)
        self.mu_low = float(mu_low)
        self.sigma2_high = float(sigma2_high)
        self.sigma2_zero = float(sigma2_high if sigma2_zero is None else sigma2_zero)
        self.min_relevant = int(min_relevant)
        self.one_sided = bool(one_sided)
        self.blocks = None if blocks is None else [list(map(int, b)) for b in blocks]

    def fit(self, X: npt.ArrayLike, membership: npt.ArrayLike, concepts: Sequence[str]) -> PrototypeSet:
        """``X`` (n, d) normalised features, ``membership`` (n, C) booleans: row i is an instance of concept c."""
        x = _matrix(X, "features")
        member = np.asarray(membership, dtype=bool)
        if member.shape != (x.shape[0], len(concepts)):
            raise InputError(
                f"membership must have shape {(x.shape[0], len(concepts))} (instances x concepts), got {member.shape}"
            )
        protos = []
        for c, name in enumerate(concepts):
            rows = x[member[:, c]]
            if rows.shape[0] == 0:
                raise ModelError(f"concept {name!r} has no training instance; cannot build its prototype")
            mean, var = rows.mean(axis=0), rows.var(axis=0)
            relevant = self._symbol_array(mean, var) != "*"
            if int(relevant.sum()) < self.min_relevant:
                log.info("concept %r: < %d relevant dimensions; using the least variable", name, self.min_relevant)
                relevant = np.zeros_like(relevant)
                relevant[np.argsort(var, kind="stable")[: self.min_relevant]] = True
            protos.append(Prototype(name, mean, var, self._symbols(mean, var), relevant, int(rows.shape[0])))
        self.concepts_: tuple[str, ...] = tuple(concepts)
        self.prototypes_: tuple[Prototype, ...] = tuple(protos)
        self.means_: FloatArray = np.stack([p.mean for p in protos])
        self.relevant_: BoolArray = np.stack([p.relevant for p in protos])
        sd = np.sqrt(np.stack([p.variance for p in protos]))
        self.inv_sd_: FloatArray = 1.0 / np.maximum(sd, self.min_sd) if self.standardise else np.ones_like(sd)
        codes = np.array([[{"+": 1, "-": -1}.get(c, 0) for c in p.symbols] for p in protos], dtype=np.int8)
        self.sign_: npt.NDArray[np.int8] = codes if self.one_sided else np.zeros_like(codes)
        return self

    def _symbol_array(self, mean: FloatArray, var: FloatArray) -> npt.NDArray[np.str_]:
        signed = np.where(mean > self.mu_high, "+", np.where(mean < self.mu_low, "-", "0"))
        limit = np.where(signed == "0", self.sigma2_zero, self.sigma2_high)
        return np.asarray(np.where(var > limit, "*", signed))

    def _symbols(self, mean: FloatArray, var: FloatArray) -> str:
        return "".join(self._symbol_array(mean, var).tolist())

    def distances(self, X: npt.ArrayLike) -> FloatArray:
        """(n, C) distance of every row of ``X`` to every concept (vectorised)."""
        if not hasattr(self, "means_"):
            raise ModelError("PrototypeSet is not fitted; call fit(features, membership, concepts) first")
        x = np.atleast_2d(np.asarray(X, dtype=np.float64))
        if x.shape[1] != self.means_.shape[1]:
            raise InputError(f"features have {x.shape[1]} dimensions, the prototypes {self.means_.shape[1]}")
        mask = self.relevant_.astype(np.float64)
        diff = x[:, None, :] - self.means_[None, :, :]
        if self.one_sided:
            sign = self.sign_[None]
            diff = np.where(sign > 0, np.minimum(diff, 0.0), np.where(sign < 0, np.maximum(diff, 0.0), diff))
        sq = (diff * self.inv_sd_[None]) ** 2 * mask[None]
        if self.blocks is None:
            return np.asarray(np.sqrt(sq.sum(axis=2) / mask.sum(axis=1)[None, :]))
        member = np.zeros((len(self.blocks), x.shape[1]))
        for b, cols in enumerate(self.blocks):
            member[b, cols] = 1.0
        counts = mask @ member.T  # (C, B) relevant dimensions per concept and block
        per_block = np.einsum("ncd,bd->ncb", sq, member) / np.maximum(counts, 1.0)[None]
        used = (counts > 0).astype(np.float64)
        return np.asarray(np.sqrt((per_block * used[None]).sum(axis=2) / used.sum(axis=1)[None, :]))

    def prototype(self, concept: str) -> Prototype:
        for p in self.prototypes_:
            if p.concept == concept:
                return p
        raise InputError(f"no prototype for {concept!r}; concepts: {self.concepts_}")
