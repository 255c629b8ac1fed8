"""Frozen records that flow between the layers: detections in, map objects, groups and places out.

Positions are in the map frame, metres; stamps in seconds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from types import MappingProxyType

from .bounds import MAX_ABS_COORDINATE_M, finite_number, position_m
from .errors import InputError

__all__ = [
    "Box3D", "Detection", "Group", "LabelledObject", "LabelledPlace", "MapObject", "ObjectId", "Outcome",
    "PlaceEstimate", "Vec3", "id_order_key",
]  # fmt: skip

Vec3 = tuple[float, float, float]
ObjectId = int | str
"""An object or group id of a place dataset: a non-empty string or an integer, kept as the file gives it."""


def id_order_key(value: ObjectId) -> tuple[int, int, str]:
    """The total order of dataset ids, wherever ties are broken "by id": integers first, in numeric
    order, then strings, in code-point order (``0 < 7 < 12 < "chair_10" < "chair_9" < "g2"``). A dataset
    whose ids are all integers, or all strings, is ordered as Python orders them."""
    if isinstance(value, str):
        return (1, 0, value)
    return (0, int(value), "")


def _vec3(value: object, name: str) -> Vec3:
    try:
        return position_m(value, name)
    except InputError as exc:
        raise InputError(f"{exc}; drop the detection or fix its pose") from exc


def _plain_vec3(value: object) -> bool:
    """Whether ``value`` is a tuple of three floats within the coordinate bound: what ``position_m`` passes
    unchanged (NaN fails every comparison)."""
    if type(value) is not tuple or len(value) != 3:
        return False
    x, y, z = value
    b = MAX_ABS_COORDINATE_M
    return (type(x) is float and type(y) is float and type(z) is float
            and -b <= x <= b and -b <= y <= b and -b <= z <= b)  # fmt: skip


def _frozen_mapping(value: Mapping[str, float]) -> Mapping[str, float]:
    return MappingProxyType({str(k): float(v) for k, v in value.items()})


@dataclass(frozen=True, slots=True)
class Box3D:
    """An oriented 3-D box in the map frame: centre (m), edge lengths along its own x, y, z axes (m) and
    orientation ``quat_xyzw`` (box axes -> map; the identity is an axis-aligned box). The quaternion is
    stored normalised, with w >= 0."""

    center_xyz: Vec3
    size_xyz_m: Vec3
    quat_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    def __post_init__(self) -> None:
        if not _plain_vec3(self.center_xyz):  # else _vec3 would return it unchanged
            object.__setattr__(self, "center_xyz", _vec3(self.center_xyz, "box center_xyz"))
        size = self.size_xyz_m
        if not _plain_vec3(size):
            size = _vec3(size, "box size_xyz_m")
            object.__setattr__(self, "size_xyz_m", size)
        if not (size[0] > 0.0 and size[1] > 0.0 and size[2] > 0.0):
            raise InputError(f"box size_xyz_m must be three edge lengths > 0 m, got {size!r}")
        unit = _plain_unit_quat(self.quat_xyzw)  # the common case (a replay makes one box a detection)
        if unit is not None:
            object.__setattr__(self, "quat_xyzw", unit)
            return
        try:
            q = tuple(float(v) for v in self.quat_xyzw)
        except (TypeError, ValueError) as exc:
            raise InputError(f"box quat_xyzw must be four numbers (x, y, z, w), got {self.quat_xyzw!r}") from exc
        n = math.sqrt(sum(v * v for v in q)) if len(q) == 4 and all(math.isfinite(v) for v in q) else 0.0
        if not n > 1e-9:
            raise InputError(f"box quat_xyzw must be four finite numbers of non-zero norm, got {self.quat_xyzw!r}")
        sign = -1.0 if q[3] < 0.0 else 1.0
        object.__setattr__(self, "quat_xyzw", tuple(sign * v / n for v in q))

    @classmethod
    def make(cls, center_xyz: Vec3, size_xyz_m: Vec3, quat_xyzw: tuple[float, float, float, float]) -> Box3D:
        """``Box3D(center_xyz, size_xyz_m, quat_xyzw)``, built without the dataclass machinery when every
        field is a plain valid value (the same checks as ``__post_init__``; for hot loops such as a replay)."""
        unit = _plain_unit_quat(quat_xyzw)
        s = size_xyz_m
        if unit is None or not (_plain_vec3(center_xyz) and _plain_vec3(s) and s[0] > 0.0 and s[1] > 0.0
                                and s[2] > 0.0):  # fmt: skip
            return cls(center_xyz, size_xyz_m, quat_xyzw)
        box = _new(cls)
        _BOX_CENTER(box, center_xyz)
        _BOX_SIZE(box, s)
        _BOX_QUAT(box, unit)
        return box


class Outcome(StrEnum):
    """Outcome of classifying a group (or a place) with one-vs-rest concept models."""

    CLASSIFIED = "classified"  # exactly one concept accepted
    MULTIPLE = "multiple"  # several concepts accepted
    NOT_CLASSIFIED = "not_classified"  # none accepted


@dataclass(frozen=True, slots=True)
class Detection:
    """One detection of one object, already in the map frame.

    ``covariance_m2`` is an optional 3x3 position covariance (row-major, 9 numbers); ``box`` the object's
    optional extent (:class:`Box3D`, map frame; fusion then associates by box overlap).
    """

    label: str
    position: Vec3
    score: float = 1.0
    stamp: float = 0.0
    covariance_m2: tuple[float, ...] | None = None
    box: Box3D | None = None

    def __post_init__(self) -> None:
        if self.covariance_m2 is None and _plain_detection(self.label, self.position, self.score, self.stamp, self.box):
            return  # the common case: the checks below would pass and change nothing
        if self.box is not None and not isinstance(self.box, Box3D):
            raise InputError(f"box must be a Box3D or None, got {type(self.box).__name__}")
        if not isinstance(self.label, str) or not self.label:
            raise InputError(f"label must be a non-empty string, got {self.label!r}")
        object.__setattr__(self, "position", _vec3(self.position, "position"))
        object.__setattr__(self, "score", finite_number(self.score, "score", low=0.0, high=1.0,
                                                        what="a number in [0, 1]"))
        object.__setattr__(self, "stamp", finite_number(self.stamp, "stamp", what="a time in seconds"))
        if self.covariance_m2 is not None:
            try:
                cov = tuple(finite_number(v, "covariance_m2") for v in self.covariance_m2)
            except (InputError, TypeError) as exc:
                raise InputError(f"covariance_m2 must be 9 finite numbers (3x3 row-major), got "
                                 f"{self.covariance_m2!r}") from exc
            if len(cov) != 9:
                raise InputError(f"covariance_m2 must be 9 finite numbers (3x3 row-major), got {cov!r}")
            object.__setattr__(self, "covariance_m2", cov)

    @classmethod
    def make(cls, label: str, position: Vec3, score: float, stamp: float, box: Box3D | None) -> Detection:
        """``Detection(label, position, score, stamp, box=box)``, built without the dataclass machinery when
        every field is a plain valid value (the same checks as ``__post_init__``; for hot loops such as a
        replay)."""
        if not _plain_detection(label, position, score, stamp, box):
            return cls(label, position, score, stamp, box=box)
        d = _new(cls)
        _DET_LABEL(d, label)
        _DET_POSITION(d, position)
        _DET_SCORE(d, score)
        _DET_STAMP(d, stamp)
        _DET_COVARIANCE(d, None)
        _DET_BOX(d, box)
        return d


# The slots' own setters (the frozen classes refuse setattr): the make() factories fill the fields with them.
_new = object.__new__
_BOX_CENTER, _BOX_SIZE, _BOX_QUAT = (vars(Box3D)[n].__set__ for n in ("center_xyz", "size_xyz_m", "quat_xyzw"))
_DET_LABEL, _DET_POSITION, _DET_SCORE, _DET_STAMP, _DET_COVARIANCE, _DET_BOX = (
    vars(Detection)[n].__set__ for n in ("label", "position", "score", "stamp", "covariance_m2", "box")
)


def _plain_detection(label: object, position: object, score: object, stamp: object, box: object) -> bool:
    """Whether these Detection fields (no covariance) are plain valid values that ``__post_init__`` would keep
    unchanged: a non-empty str, a plain position, a float score in [0, 1], a finite float stamp, a Box3D or
    None."""
    if not (type(label) is str and label != "" and type(score) is float and 0.0 <= score <= 1.0
            and type(stamp) is float and -math.inf < stamp < math.inf):  # fmt: skip
        return False
    if box is None:
        return _plain_vec3(position)
    # a Box3D's centre is always a plain position: the detection placed at its box's centre needs no check
    return type(box) is Box3D and (position is box.center_xyz or _plain_vec3(position))


def _plain_unit_quat(q: object) -> tuple[float, float, float, float] | None:
    """A tuple of four floats of finite, non-zero norm, normalised with w >= 0 (what ``Box3D`` stores);
    None for anything else (which takes ``Box3D``'s general checks)."""
    if type(q) is not tuple or len(q) != 4:
        return None
    x, y, z, w = q
    if not (type(x) is float and type(y) is float and type(z) is float and type(w) is float):
        return None
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not (math.isfinite(n) and n > 1e-9):
        return None
    sign = -1.0 if w < 0.0 else 1.0
    return (sign * x / n, sign * y / n, sign * z / n, sign * w / n)


@dataclass(frozen=True, slots=True)
class MapObject:
    """A fused object instance: the running mean of its sightings."""

    id: int
    label: str
    position: Vec3
    sightings: int
    score: float
    first_stamp: float
    last_stamp: float
    group: int | None = None
    box: Box3D | None = None  # the fused box (centred at ``position``) when its sightings carried boxes


@dataclass(frozen=True, slots=True)
class Group:
    """A functional group of map objects with its concept posteriors P(c=1 | objects)."""

    id: int
    objects: tuple[int, ...]
    centroid: Vec3
    concept: str | None
    outcome: Outcome
    accepted: tuple[str, ...] = ()
    posterior: Mapping[str, float] = field(default_factory=dict)
    place: int | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "posterior", _frozen_mapping(self.posterior))


@dataclass(frozen=True, slots=True)
class PlaceEstimate:
    """A place (a room) with its place-type posteriors P(type=1 | group concepts)."""

    id: int
    type: str | None
    outcome: Outcome
    accepted: tuple[str, ...] = ()
    posterior: Mapping[str, float] = field(default_factory=dict)
    groups: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "posterior", _frozen_mapping(self.posterior))


@dataclass(frozen=True, slots=True)
class LabelledObject:
    """A ground-truth object of a place dataset: its true group (None: free-standing) and concept."""

    id: ObjectId
    label: str
    position: Vec3
    group: ObjectId | None
    concept: str | None


@dataclass(frozen=True, slots=True)
class LabelledPlace:
    """A ground-truth place (a room) of a dataset, objects in their fixed, recorded order.

    ``polygon_xy`` is the room outline in the map frame (metres), counter-clockwise, when known.
    """

    place_id: str
    place_type: str
    split: str  # "train" (train and test) or "test" (test only)
    objects: tuple[LabelledObject, ...]
    polygon_xy: tuple[tuple[float, float], ...] | None = None
