"""Where a percept's centre lies against its object's: the line-of-sight bias of a seen surface.

A depth camera sees the side of an object that faces it. The centre of a segment's bounding box
(``position_xyz`` of the entity vector) is therefore pulled towards the camera along the line of sight, the
more so the less of the back the camera sees: a ball shows its near cap only, a cup its inside as well
(the committed robot-regime calibration percepts of the training objects: median pull 6.3 mm for a ball,
1.2-1.4 mm for a box, a cylinder or a cup, 0.5-0.7 mm for a tool or a plate). The relation truth reads the
offset between the objects' true centres against a 4 cm margin, and most robot-regime relation errors lie within
a few millimetres of it, so a ball just in front of a box by the truth reads as beside it.

:class:`SightBias` holds one pull per noun, in metres along the horizontal line of sight (from the robot
frame's origin, where the camera stands, to the percept; positive = away from the camera), fitted as the
median over calibration percepts (:func:`fit_sight_bias`, robust to a badly segmented few). A scene's pair
offsets are corrected under each percept's noun reading: percept i's expected pull
``b_i = sum_n P_i(n) bias_n`` moves its centre by ``-b_i u_i`` (``u_i`` its unit horizontal sight
direction), and the relative xyz of every pair (i first) by ``-(b_i u_i - b_j u_j)``. Only the horizontal
plane is corrected: the horizontal relations are the ones defined on centres; "on" is defined by contact.
Pure numpy.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from .factor_graph import FloatArray

__all__ = ["SightBias", "fit_sight_bias", "sight_directions"]

#: below this horizontal distance from the camera (m) a percept has no defined sight direction
_MIN_RANGE_M = 1e-6


def sight_directions(centres_xyz: npt.ArrayLike) -> FloatArray:
    """Unit horizontal direction (x, y) from the robot frame's origin to each centre, (n, 2)."""
    xy = np.asarray(centres_xyz, dtype=np.float64)[:, :2]
    norm = np.linalg.norm(xy, axis=1, keepdims=True)
    if np.any(norm < _MIN_RANGE_M):
        raise InputError(
            f"a percept centre lies at the camera's foot {xy[norm[:, 0] < _MIN_RANGE_M][0]}; expected x, y "
            "of a point on the table in front of the robot"
        )
    return np.asarray(xy / norm)


@dataclass(frozen=True)
class SightBias:
    """Per noun (``nouns`` order), the pull of a percept's centre along the line of sight (m; negative: towards
    the camera)."""

    nouns: tuple[str, ...]
    bias_m: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.nouns) != len(self.bias_m) or not np.all(np.isfinite(self.bias_m)):
            raise InputError(f"SightBias needs one finite bias per noun; got {self.nouns} and {self.bias_m}")

    def corrected_relative_xyz(
        self, relative_xyz: npt.ArrayLike, centres_xyz: npt.ArrayLike, noun_proba: npt.ArrayLike
    ) -> FloatArray:
        """``relative_xyz`` (n, n, 3), entry (i, j) = centre i - centre j, with both centres moved back along their
        lines of sight by their expected pulls under ``noun_proba`` (n, nouns; rows sum to 1)."""
        rel = np.array(relative_xyz, dtype=np.float64)
        p = np.asarray(noun_proba, dtype=np.float64)
        n = p.shape[0]
        if rel.shape != (n, n, 3) or p.shape[1] != len(self.nouns):
            raise InputError(
                f"corrected_relative_xyz needs relative xyz ({n}, {n}, 3) and noun probabilities ({n}, "
                f"{len(self.nouns)}); got {rel.shape} and {p.shape}"
            )
        pull = (p @ np.asarray(self.bias_m))[:, None] * sight_directions(centres_xyz)  # (n, 2)
        rel[:, :, :2] -= pull[:, None, :] - pull[None, :, :]
        return rel

    def as_dict(self) -> dict[str, float]:
        return dict(zip(self.nouns, self.bias_m, strict=True))


def fit_sight_bias(
    nouns: Sequence[str], centres_xyz: npt.ArrayLike, offsets_xyz: npt.ArrayLike, vocabulary_nouns: Sequence[str]
) -> SightBias:
    """The median pull per noun of percepts with these ``nouns``, perceived ``centres_xyz`` and ``offsets_xyz``
    (perceived minus true centre), projected on each percept's sight direction. A noun without percepts gets 0."""
    c = np.asarray(centres_xyz, dtype=np.float64)
    off = np.asarray(offsets_xyz, dtype=np.float64)
    if c.shape != (len(nouns), 3) or off.shape != (len(nouns), 3):
        raise InputError(
            f"fit_sight_bias needs (n, 3) centres and offsets for {len(nouns)} percepts; got {c.shape}, {off.shape}"
        )
    pull = np.einsum("ij,ij->i", off[:, :2], sight_directions(c))
    labels = np.asarray(nouns)
    bias = (float(np.median(pull[labels == n])) if np.any(labels == n) else 0.0 for n in vocabulary_nouns)
    return SightBias(tuple(vocabulary_nouns), tuple(bias))
