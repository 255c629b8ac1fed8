"""Frozen records that flow between the layers: detections in, map objects, groups and places out.

Positions are in the map frame, metres; stamps in seconds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from types import MappingProxyType

from .errors import InputError

__all__ = [
    "Box3D", "Detection", "Group", "LabelledObject", "LabelledPlace", "MapObject", "Outcome", "PlaceEstimate", "Vec3",
]  # fmt: skip

Vec3 = tuple[float, float, float]


def _vec3(value: object, name: str) -> Vec3:
    try:
        x, y, z = (float(v) for v in value)  # type: ignore[attr-defined]
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be three numbers (x, y, z) in metres, got {value!r}") from exc
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise InputError(f"{name} must be finite, got {(x, y, z)!r}; drop the detection or fix its pose")
    return (x, y, z)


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
        object.__setattr__(self, "center_xyz", _vec3(self.center_xyz, "box center_xyz"))
        size = _vec3(self.size_xyz_m, "box size_xyz_m")
        if not all(v > 0.0 for v in size):
            raise InputError(f"box size_xyz_m must be three edge lengths > 0 m, got {size!r}")
        object.__setattr__(self, "size_xyz_m", size)
        try:
            q = tuple(float(v) for v in self.quat_xyzw)
        except (TypeError, ValueError) as exc:
            raise InputError(f"box quat_xyzw must be four numbers (x, y, z, w), got {self.quat_xyzw!r}") from exc
        n = math.sqrt(sum(v * v for v in q)) if len(q) == 4 and all(math.isfinite(v) for v in q) else 0.0
        if not n > 1e-9:
            raise InputError(f"box quat_xyzw must be four finite numbers of non-zero norm, got {self.quat_xyzw!r}")
        sign = -1.0 if q[3] < 0.0 else 1.0
        object.__setattr__(self, "quat_xyzw", tuple(sign * v / n for v in q))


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
        if self.box is not None and not isinstance(self.box, Box3D):
            raise InputError(f"box must be a Box3D or None, got {type(self.box).__name__}")
        if not isinstance(self.label, str) or not self.label:
            raise InputError(f"label must be a non-empty string, got {self.label!r}")
        object.__setattr__(self, "position", _vec3(self.position, "position"))
        score = float(self.score)
        if not (0.0 <= score <= 1.0):
            raise InputError(f"score must lie in [0, 1], got {self.score!r}")
        object.__setattr__(self, "score", score)
        stamp = float(self.stamp)
        if not math.isfinite(stamp):
            raise InputError(f"stamp must be a finite time in seconds, got {self.stamp!r}")
        object.__setattr__(self, "stamp", stamp)
        if self.covariance_m2 is not None:
            cov = tuple(float(v) for v in self.covariance_m2)
            if len(cov) != 9 or not all(math.isfinite(v) for v in cov):
                raise InputError(f"covariance_m2 must be 9 finite numbers (3x3 row-major), got {cov!r}")
            object.__setattr__(self, "covariance_m2", cov)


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

    id: int
    label: str
    position: Vec3
    group: int | None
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
