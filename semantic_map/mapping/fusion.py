"""Instance fusion: repeated detections of one physical object become one fused track.

A detection with label L at p fuses into the nearest track of label L whose fused position lies within
the label's gate radius (``MapParams.gate_m(L)``); otherwise it starts a new track. Lookup goes through
one :class:`SpatialHash` per label, never a scan.

The fused position is a running weighted mean (``MapParams.fusion_weighting``):
  - SCORE (default): weight w = max(score, min_weight); W += w; p += (w / W)(p_det - p).
  - UNIFORM: w = 1 (the plain running mean).
  - INVERSE_COVARIANCE: information form, Λ += C⁻¹, η += C⁻¹ p_det, p = Λ⁻¹ η; a detection without
    covariance counts as C = default_sigma_m² I.
A track also keeps its sighting count, the sum and maximum of its scores, and its first and last stamps.
The hot path is plain Python floats: per-detection numpy costs more than it saves at 3 dimensions.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InputError
from .params import FusionWeighting, MapParams
from .spatial_index import SpatialHash

__all__ = ["InstanceFuser", "Track", "inverse3"]


@dataclass(slots=True)
class Track:
    """Mutable fusion state of one object (or door). ``information`` holds Λ (9, row-major) then η (3)
    under INVERSE_COVARIANCE weighting and is None otherwise."""

    id: int
    label: str
    x: float
    y: float
    z: float
    weight: float
    sightings: int
    score_sum: float
    max_score: float
    first_stamp: float
    last_stamp: float
    information: list[float] | None = None

    @property
    def position(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.z)

    @property
    def mean_score(self) -> float:
        return self.score_sum / self.sightings


def inverse3(m: tuple[float, ...] | list[float]) -> list[float]:
    """Inverse of a 3x3 matrix given row-major (9 numbers); InputError when singular."""
    a, b, c, d, e, f, g, h, i = m
    A = e * i - f * h
    B = f * g - d * i
    C = d * h - e * g
    det = a * A + b * B + c * C
    scale = max(abs(v) for v in m)
    if not scale > 0.0 or abs(det) <= 1e-12 * scale**3:
        raise InputError(f"covariance_m2 {tuple(m)!r} is singular; give a positive-definite 3x3 covariance")
    inv = 1.0 / det
    return [
        A * inv, (c * h - b * i) * inv, (b * f - c * e) * inv,
        B * inv, (a * i - c * g) * inv, (c * d - a * f) * inv,
        C * inv, (b * g - a * h) * inv, (a * e - b * d) * inv,
    ]  # fmt: skip


def _information(cov: tuple[float, ...] | None, sigma_m: float) -> list[float]:
    if cov is None:
        s = 1.0 / (sigma_m * sigma_m)
        return [s, 0.0, 0.0, 0.0, s, 0.0, 0.0, 0.0, s]
    sym = [0.5 * (cov[3 * r + c] + cov[3 * c + r]) for r in range(3) for c in range(3)]
    if sym[0] <= 0.0 or sym[4] <= 0.0 or sym[8] <= 0.0:
        raise InputError(f"covariance_m2 {cov!r} has a non-positive variance on its diagonal")
    return inverse3(sym)


class InstanceFuser:
    """Fuses detections into tracks, one spatial hash per label. Track ids count up from ``first_id``."""

    def __init__(self, params: MapParams | None = None, *, first_id: int = 0) -> None:
        self.params = params if params is not None else MapParams()
        self.tracks: dict[int, Track] = {}
        self.next_id = first_id
        self._index: dict[str, SpatialHash] = {}
        self._weighting = self.params.fusion_weighting
        self._min_weight = self.params.min_weight

    def _label_index(self, label: str) -> SpatialHash:
        index = self._index.get(label)
        if index is None:
            index = self._index[label] = SpatialHash(self.params.gate_m(label))
        return index

    def nearest(self, label: str, x: float, y: float, z: float) -> int | None:
        """The track of ``label`` a detection at (x, y, z) would fuse into, or None."""
        index = self._index.get(label)
        return None if index is None else index.nearest(x, y, z)

    def fuse(
        self,
        label: str,
        x: float,
        y: float,
        z: float,
        score: float = 1.0,
        stamp: float = 0.0,
        covariance_m2: tuple[float, ...] | None = None,
    ) -> tuple[Track, bool]:
        """Fuse one detection; returns its track and whether the track is new."""
        index = self._index.get(label)
        if index is None:
            index = self._label_index(label)
        tid = index.nearest(x, y, z)
        weighting = self._weighting
        if tid is None:
            track = Track(
                id=self.next_id, label=label, x=x, y=y, z=z,
                weight=1.0 if weighting is FusionWeighting.UNIFORM else max(score, self._min_weight),
                sightings=1, score_sum=score, max_score=score, first_stamp=stamp, last_stamp=stamp,
            )  # fmt: skip
            if weighting is FusionWeighting.INVERSE_COVARIANCE:
                lam = _information(covariance_m2, self.params.default_sigma_m)
                track.information = [*lam, *_mat_vec(lam, x, y, z)]
                track.weight = 1.0
            self.next_id += 1
            self.tracks[track.id] = track
            index.insert(track.id, x, y, z)
            return track, True
        track = self.tracks[tid]
        if weighting is FusionWeighting.INVERSE_COVARIANCE:
            self._fuse_information(track, x, y, z, covariance_m2)
        else:
            mw = self._min_weight
            w = 1.0 if weighting is FusionWeighting.UNIFORM else (score if score > mw else mw)
            total = track.weight + w
            k = w / total
            track.x += k * (x - track.x)
            track.y += k * (y - track.y)
            track.z += k * (z - track.z)
            track.weight = total
        track.sightings += 1
        track.score_sum += score
        if score > track.max_score:
            track.max_score = score
        if stamp < track.first_stamp:
            track.first_stamp = stamp
        if stamp > track.last_stamp:
            track.last_stamp = stamp
        index.move(tid, track.x, track.y, track.z)
        return track, False

    def _fuse_information(self, track: Track, x: float, y: float, z: float, cov: tuple[float, ...] | None) -> None:
        info = track.information
        assert info is not None
        lam = _information(cov, self.params.default_sigma_m)
        eta = _mat_vec(lam, x, y, z)
        for k in range(9):
            info[k] += lam[k]
        for k in range(3):
            info[9 + k] += eta[k]
        track.x, track.y, track.z = _mat_vec(inverse3(info[:9]), info[9], info[10], info[11])
        track.weight += 1.0

    def restore(self, track: Track) -> None:
        """Put back a track (deserialisation); ``next_id`` moves past it."""
        if track.id in self.tracks:
            raise InputError(f"track id {track.id} restored twice")
        self.tracks[track.id] = track
        self._label_index(track.label).insert(track.id, track.x, track.y, track.z)
        self.next_id = max(self.next_id, track.id + 1)


def _mat_vec(m: list[float], x: float, y: float, z: float) -> list[float]:
    return [m[0] * x + m[1] * y + m[2] * z, m[3] * x + m[4] * y + m[5] * z, m[6] * x + m[7] * y + m[8] * z]
