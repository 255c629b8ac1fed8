"""Every parameter of the mapping layer, with its documented default, in one frozen record."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum

from ..errors import InputError

__all__ = ["FusionWeighting", "MapParams", "MultipleEvidence", "UnknownLabels"]


class FusionWeighting(StrEnum):
    """How the sightings of one object are averaged into its fused position."""

    UNIFORM = "uniform"  # plain running mean: every sighting weighs 1
    SCORE = "score"  # running mean weighted by the detector score (floored at MapParams.min_weight)
    INVERSE_COVARIANCE = "inverse_covariance"  # information-form fusion: sum of C^-1, sum of C^-1 p


class MultipleEvidence(StrEnum):
    """What a group whose outcome is MULTIPLE contributes to its place's concept counts."""

    EACH = "each"  # one count for every accepted concept
    BEST = "best"  # one count for the accepted concept with the highest posterior
    NONE = "none"  # nothing, like a NOT_CLASSIFIED group


class UnknownLabels(StrEnum):
    """What SemanticMap does with a label that is not an object type of the concept model."""

    ERROR = "error"  # raise UnknownLabelError naming the label and the nearest vocabulary names
    COUNT = "count"  # drop the detection and count it in SemanticMap.unknown_labels


class FrozenGates(dict[str, float]):
    """A read-only, hashable, picklable label -> gate radius mapping (MapParams.label_gate_m)."""

    def _readonly(self, *args: object, **kwargs: object) -> None:
        raise TypeError("MapParams.label_gate_m is read-only; build new MapParams instead")

    __setitem__ = __delitem__ = clear = pop = popitem = setdefault = update = __ior__ = _readonly  # type: ignore[assignment]

    def __reduce__(self) -> tuple[type[FrozenGates], tuple[dict[str, float]]]:
        return (FrozenGates, (dict(self),))

    def __hash__(self) -> int:  # type: ignore[override]
        return hash(tuple(sorted(self.items())))


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise InputError(f"MapParams.{name} must be a finite number > 0, got {value!r}")
    return value


@dataclass(frozen=True)
class MapParams:
    """Parameters of fusion, clustering, segmentation and place classification.

    Fusion
      fusion_gate_m = 0.4: a detection fuses into the nearest map object of the same label whose fused
        position lies within this 3-D distance; otherwise it starts a new object.
      label_gate_m = {}: per-label overrides of ``fusion_gate_m`` (e.g. ``{"dining_table": 0.8}``; door
        labels too).
      fusion_weighting = SCORE: running mean weighted by the detector score; UNIFORM is the plain mean;
        INVERSE_COVARIANCE fuses in information form (a detection without covariance counts as isotropic
        with standard deviation ``default_sigma_m``).
      min_weight = 1e-3: floor of a sighting's weight under SCORE weighting (a score-0 sighting still counts).
      default_sigma_m = 0.05: standard deviation assumed for detections without covariance under
        INVERSE_COVARIANCE.
      box_iou_threshold = 0.2: a detection with a box fuses into the same-label object whose fused box it
        overlaps best, when that overlap score (the 3-D IoU, see ``mapping.boxes``) is at least this. Touching
        boxes jittered by noise overlap a little: a row of touching 0.5 m chairs with 3 cm noise and 10 %
        size jitter stays six at >= 0.15 and fuses below (``tools/eval_box_fusion.py --sweep``); 0.2 is that
        with a margin, and higher costs small objects (more of their sightings miss it).
      box_position_tolerance_m = 0.1: else a boxed detection fuses into the nearest same-label boxed
        object near whose centre it lies: within this plus half the touching distance along each of the
        fused box's axes (``mapping.boxes.near_centre``). It stands for the detector's centre noise plus
        localisation drift — about 3.3 sigma of 3 cm per axis — so a box thinner than the noise (an 8 cm
        bottle, a 1 cm poster) still fuses: in the sweep 0.04 leaves 1.7 map objects per bottle, 0.12
        fuses bottles 0.2 m apart, 0.06-0.10 count same-type shelf rows within 2-11 %; 0.08 counts them
        best, 0.1 also keeps the drifting example walk's thin posters whole. Same-label boxes that do not
        overlap stay two unless both are thinner than twice this along the axis that separates them; 0
        makes overlap the only rule. Boxless detections use the gate radius instead.
      box_containment_threshold = 0.6: else (before the centre rule) a boxed detection fuses into the
        same-label object whose fused box holds the largest share of the smaller of the two boxes, when
        that share is at least this: a partial view of a big object (a table's end, a bookcase's lower
        half: a small box inside the big one, IoU far below ``box_iou_threshold``) stays that object; the
        part counts as a sighting without moving the fused position or box. Touching neighbours jittered
        by noise share a few percent; the shelves, chairs, bottles and monitor of
        ``tools/eval_box_fusion.py`` count the same with and without this rule. On the small simulated
        apartments of seeds 3, 5, 7 recorded as 2D boxes + depth: 191, 185, 201 map objects at 0.6 (the 3D
        recordings 181, 180, 192); 197, 197, 203 at 1.0; 188, 181, 196 at 0.4.
    Clustering (seed 001, section III.B)
      join_radius_m = 1.5: a group is a candidate for an incoming object when its centroid (mean of its
        members' fused positions) lies within this distance of the object.
      vertical_weight = 1.0: the distance is sqrt(dx² + dy² + (vertical_weight·dz)²); 0 ignores height.
      likely_threshold = 0.05: step (2) joins a group of concept c when P(c=1 | {object}) >= this.

    Places
      multiple_evidence = EACH: what a MULTIPLE group counts toward its place type (see MultipleEvidence).
      door_labels = ("door",): detections with these labels (after the label map) are doors, not objects.
      door_half_width_m = 0.45: the robot passes a door when its path comes within this xy distance of
        the door's fused centre; a pass that changes side of the door is a crossing.

    Output
      frame = "map": the map frame name written into the JSON map.
    """

    fusion_gate_m: float = 0.4
    label_gate_m: Mapping[str, float] = field(default_factory=dict)
    fusion_weighting: FusionWeighting = FusionWeighting.SCORE
    min_weight: float = 1e-3
    default_sigma_m: float = 0.05
    box_iou_threshold: float = 0.2
    box_position_tolerance_m: float = 0.1
    box_containment_threshold: float = 0.6
    join_radius_m: float = 1.5
    vertical_weight: float = 1.0
    likely_threshold: float = 0.05
    multiple_evidence: MultipleEvidence = MultipleEvidence.EACH
    door_labels: tuple[str, ...] = ("door",)
    door_half_width_m: float = 0.45
    frame: str = "map"

    def __post_init__(self) -> None:
        for name in ("fusion_gate_m", "min_weight", "default_sigma_m", "join_radius_m", "door_half_width_m"):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        gates = {str(k): _positive(f"label_gate_m[{k!r}]", v) for k, v in dict(self.label_gate_m).items()}
        object.__setattr__(self, "label_gate_m", FrozenGates(sorted(gates.items())))
        iou = float(self.box_iou_threshold)
        if not (0.0 < iou <= 1.0):
            raise InputError(f"MapParams.box_iou_threshold must lie in (0, 1], got {self.box_iou_threshold!r}")
        object.__setattr__(self, "box_iou_threshold", iou)
        tol = float(self.box_position_tolerance_m)
        if not (math.isfinite(tol) and tol >= 0.0):
            raise InputError(f"MapParams.box_position_tolerance_m must be a finite number >= 0 m, got {tol!r}")
        object.__setattr__(self, "box_position_tolerance_m", tol)
        share = float(self.box_containment_threshold)
        if not (0.0 < share <= 1.0):
            raise InputError(
                f"MapParams.box_containment_threshold must lie in (0, 1], got {self.box_containment_threshold!r}"
            )
        object.__setattr__(self, "box_containment_threshold", share)
        vw = float(self.vertical_weight)
        if not (math.isfinite(vw) and vw >= 0.0):
            raise InputError(f"MapParams.vertical_weight must be a finite number >= 0, got {vw!r}")
        object.__setattr__(self, "vertical_weight", vw)
        lt = float(self.likely_threshold)
        if not (0.0 <= lt <= 1.0):
            raise InputError(f"MapParams.likely_threshold must lie in [0, 1], got {lt!r}")
        object.__setattr__(self, "likely_threshold", lt)
        try:
            object.__setattr__(self, "fusion_weighting", FusionWeighting(self.fusion_weighting))
            object.__setattr__(self, "multiple_evidence", MultipleEvidence(self.multiple_evidence))
        except ValueError as exc:
            raise InputError(f"MapParams: {exc}; expected one of the enum's values") from exc
        if isinstance(self.door_labels, str):
            raise InputError(f"MapParams.door_labels must be a tuple of labels, got the string {self.door_labels!r}")
        object.__setattr__(self, "door_labels", tuple(str(d) for d in self.door_labels))
        if not isinstance(self.frame, str) or not self.frame:
            raise InputError(f"MapParams.frame must be a non-empty frame name, got {self.frame!r}")

    def gate_m(self, label: str) -> float:
        """The fusion gate radius of ``label``."""
        return self.label_gate_m.get(label, self.fusion_gate_m)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary (enums as their values)."""
        return {
            "fusion_gate_m": self.fusion_gate_m,
            "label_gate_m": dict(self.label_gate_m),
            "fusion_weighting": self.fusion_weighting.value,
            "min_weight": self.min_weight,
            "default_sigma_m": self.default_sigma_m,
            "box_iou_threshold": self.box_iou_threshold,
            "box_position_tolerance_m": self.box_position_tolerance_m,
            "box_containment_threshold": self.box_containment_threshold,
            "join_radius_m": self.join_radius_m,
            "vertical_weight": self.vertical_weight,
            "likely_threshold": self.likely_threshold,
            "multiple_evidence": self.multiple_evidence.value,
            "door_labels": list(self.door_labels),
            "door_half_width_m": self.door_half_width_m,
            "frame": self.frame,
        }
