"""Instance fusion: repeated detections of one physical object become one fused track.

A detection with label L at p and no box fuses into the nearest track of label L whose fused position
lies within the label's gate radius (``MapParams.gate_m(L)``); otherwise it starts a new track. A
detection with a box fuses into
  1. the boxed track of label L whose fused box it overlaps best, when that overlap score
     (:func:`~semantic_map.mapping.boxes.box_score`, the 3-D IoU) is at least ``MapParams.box_iou_threshold``;
  2. else the boxed track of label L whose fused box holds the largest share of the smaller of the two
     boxes (the intersection over the smaller volume), when that share is at least
     ``MapParams.box_containment_threshold`` — a partial view of a big object inside its fused box. When
     the detection is the smaller box, it counts as a sighting (count, scores, stamps) but moves neither
     the fused position nor the fused box: the centre of a part is not the object's;
  3. else the nearest boxed track of label L near whose centre the detection box lies
     (:func:`~semantic_map.mapping.boxes.near_centre`: within ``MapParams.box_position_tolerance_m`` plus
     half the touching distance along each of the fused box's axes — the object seen with position noise;
     what lets a box thinner than the noise fuse);
  4. else the nearest boxless track of label L within the gate; else it starts a new track.
So two same-label objects whose boxes do not overlap stay two at any distance, unless they are thin (at
most twice the tolerance) along the axis that separates them and near each other; touching boxes (no
overlap volume) stay two. Lookup
goes through one :class:`SpatialHash` per label, never a scan: boxed candidates are the tracks whose
centres lie within reach (the detection's half diagonal + the largest half diagonal seen for L, at least
the tolerance's diagonal).

The fused position is a running weighted mean (``MapParams.fusion_weighting``):
  - SCORE (default): weight w = max(score, min_weight); W += w; p += (w / W)(p_det - p).
  - UNIFORM: w = 1 (the plain running mean).
  - INVERSE_COVARIANCE: information form, Λ += C⁻¹, η += C⁻¹ p_det, p = Λ⁻¹ η; a detection without
    covariance counts as C = default_sigma_m² I.
A track also keeps its sighting count, the sum and maximum of its scores, and its first and last stamps;
a boxed track its fused box (:class:`~semantic_map.mapping.boxes.BoxState`, weighted like the position;
weight 1 per sighting under INVERSE_COVARIANCE). A boxless sighting of a boxed track moves only its position.
The hot path is plain Python floats: per-detection numpy costs more than it saves at 3 dimensions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError
from ..records import Box3D
from .boxes import BoxState, box_score, near_centre, quat_matrix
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
    box: BoxState | None = None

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
        self._iou_min = self.params.box_iou_threshold
        self._tol_m = self.params.box_position_tolerance_m
        self._contain_min = self.params.box_containment_threshold
        self._reach: dict[str, float] = {}  # label -> largest half diagonal of its boxed sightings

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
        box: Box3D | None = None,
    ) -> tuple[Track, bool]:
        """Fuse one detection; returns its track and whether the track is new."""
        index = self._index.get(label)
        if index is None:
            index = self._label_index(label)
        part = False  # a boxed detection inside the fused box and smaller: a partial view
        if box is None:
            tid = index.nearest(x, y, z)
        else:
            size = box.size_xyz_m
            half = (0.5 * size[0], 0.5 * size[1], 0.5 * size[2])
            r_d = math.sqrt(half[0] * half[0] + half[1] * half[1] + half[2] * half[2])  # half diagonal
            rot = quat_matrix(box.quat_xyzw)
            tid, part = self._associate_box(label, index, box.center_xyz, half, rot, r_d)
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
            if box is not None:
                track.box = BoxState.first(half, box.quat_xyzw, self._box_weight(score))
                if r_d > self._reach.get(label, 0.0):
                    self._reach[label] = r_d
            self.next_id += 1
            self.tracks[track.id] = track
            index.insert(track.id, x, y, z)
            return track, True
        track = self.tracks[tid]
        if part:
            pass  # a part says where the object is not wholly: its count and stamps only
        elif weighting is FusionWeighting.INVERSE_COVARIANCE:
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
        if box is not None and not part:
            w = self._box_weight(score)
            if track.box is None:
                track.box = BoxState.first(half, box.quat_xyzw, w)
            else:
                track.box.add(half, box.quat_xyzw, w)
            if r_d > self._reach.get(label, 0.0):
                self._reach[label] = r_d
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

    def _box_weight(self, score: float) -> float:
        if self._weighting is FusionWeighting.SCORE:
            return score if score > self._min_weight else self._min_weight
        return 1.0

    def _note_reach(self, label: str, half: tuple[float, float, float]) -> None:
        r = math.sqrt(half[0] * half[0] + half[1] * half[1] + half[2] * half[2])
        if r > self._reach.get(label, 0.0):
            self._reach[label] = r

    def _associate_box(
        self, label: str, index: SpatialHash, c: tuple[float, float, float], half: tuple[float, float, float],
        rot: list[float], r_d: float,
    ) -> tuple[int | None, bool]:  # fmt: skip
        """(track, whether the detection is a partial view of it): the boxed track of ``label`` the detection
        box overlaps best with a score >= the threshold
        (smallest id on ties); else the one holding the largest share (>= its threshold) of the smaller box;
        else the nearest boxed track near whose centre it lies; else the nearest boxless track within the
        gate; else None."""
        cx, cy, cz = c
        tol = self._tol_m
        reach = r_d + self._reach.get(label, 0.0)
        reach += 1.7320508075688772 * tol
        if reach <= index.radius_m:
            near = index.candidates(cx, cy, cz)  # a superset of the tracks within the index radius
            near.sort()
        else:
            near = index.in_box((cx - reach, cy - reach, cz - reach), (cx + reach, cy + reach, cz + reach))
        best: int | None = None
        iou_min = best_score = self._iou_min
        close: int | None = None
        close_d2 = math.inf
        contained: int | None = None
        contained_part = False
        contain_min = best_contain = self._contain_min
        vd = 8.0 * half[0] * half[1] * half[2]
        tracks = self.tracks
        positions = index.positions()
        for tid in near:  # ids ascend: the smallest wins ties
            tb = tracks[tid].box
            if tb is None:
                continue
            px, py, pz = positions[tid]
            dx, dy, dz = cx - px, cy - py, cz - pz
            sc = box_score(dx, dy, dz, half, rot, tb.half, tb.rot)
            if sc > best_score or (best is None and sc >= iou_min):
                best_score, best = sc, tid
                continue
            if best is not None:
                continue
            if sc > 0.0:
                th = tb.half
                vt = 8.0 * th[0] * th[1] * th[2]
                inter = sc * (vd + vt) / (1.0 + sc)  # from IoU = I / (V_d + V_T - I)
                smaller = vd if vd < vt else vt
                share = inter / smaller if smaller > 0.0 else 0.0
                if share > best_contain or (contained is None and share >= contain_min):
                    best_contain, contained, contained_part = share, tid, vd < vt
                    continue
            if near_centre(dx, dy, dz, half, rot, tb.half, tb.rot, tol):
                d2 = dx * dx + dy * dy + dz * dz
                if d2 < close_d2:
                    close_d2, close = d2, tid
        if best is not None:
            return best, False
        if contained is not None:
            return contained, contained_part
        if close is not None:
            return close, False
        for _d2, tid in index.within(cx, cy, cz):
            if tracks[tid].box is None:
                return tid, False
        return None, False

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
        if track.box is not None:
            self._note_reach(track.label, (track.box.half[0], track.box.half[1], track.box.half[2]))
        self.next_id = max(self.next_id, track.id + 1)


def _mat_vec(m: list[float], x: float, y: float, z: float) -> list[float]:
    return [m[0] * x + m[1] * y + m[2] * z, m[3] * x + m[4] * y + m[5] * z, m[6] * x + m[7] * y + m[8] * z]
