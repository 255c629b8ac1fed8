"""What rests on an object rises above it: the support-rise gate of the vertical relation unary.

An object resting on another stands on its top, so its own top lies above the support's top by its height —
less what of it sinks into a hollow support (a ball in a plate's dish). A ball that fell *into* a cup does not:
its top stays at or below the rim, and the relation truth calls it "neither" (it is not on the cup). The
relation detectors read the pair's centre offset only, and with the two centres nearly stacked they call such a
pair stacked one way or the other (the training formations hold no object inside another); the web's "a ball
carries nothing" then turns "the cup on the ball" into "the ball on the cup", wrong either way.

The gate multiplies the evidence for "i on j" by ``sigma((top_i - top_j - rise_m) / scale_m)``, where ``top`` is a
percept's highest point (its bounding box's top, ``position_xyz`` z + half ``dimensions_whd`` height): "i on j"
keeps its evidence where i's top lies clearly above j's and loses it where it does not; "i below j" is "j on i".
"neither" is left as it is. Defaults: ``rise_m`` 3 mm — the training formations' stacks rise 5-150 mm above
their supports (the least, 4.9 mm), and the robot-regime development scenes' 94 stacks at
least 3.3 mm (a ball on a cup's rim), 1 mm or so of that is the noise of a seen top; ``scale_m`` 1 mm, that
noise. Balls inside cups on the development seeds 101-150 rise -33 to +1 mm above the rim.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from ..vocabulary import TabletopVocabulary
from .calibration import log_sigmoid
from .factor_graph import FloatArray

__all__ = ["SUPPORT_RISE_M", "SUPPORT_RISE_SCALE_M", "check_support_rise", "support_rise_log_gate"]

#: the least rise of an object's top over its support's that keeps "on" whole (m)
SUPPORT_RISE_M = 0.003
#: how sharply the gate closes below that rise (m)
SUPPORT_RISE_SCALE_M = 0.001


def check_support_rise(rise_m: float, scale_m: float) -> None:
    """Raise :class:`InputError` unless ``rise_m`` >= 0 and ``scale_m`` > 0 are finite metres."""
    if not (np.isfinite(rise_m) and rise_m >= 0):
        raise InputError(f"support rise must be a finite number of metres >= 0, got {rise_m!r}")
    if not (np.isfinite(scale_m) and scale_m > 0):
        raise InputError(f"support rise scale must be a finite number of metres > 0, got {scale_m!r}")


def support_rise_log_gate(
    entity: npt.ArrayLike,
    vocabulary: TabletopVocabulary,
    rise_m: float = SUPPORT_RISE_M,
    scale_m: float = SUPPORT_RISE_SCALE_M,
) -> FloatArray:
    """(n, n) log gate, entry (i, j) = ``log sigma((top_i - top_j - rise_m) / scale_m)``, of ``entity`` vectors
    (n, entity length; robot frame, z up): what "i on j" gains in log evidence (at most 0)."""
    check_support_rise(rise_m, scale_m)
    e = np.asarray(entity, dtype=np.float64)
    if e.ndim != 2 or e.shape[1] != vocabulary.entity_length:
        raise InputError(f"entity vectors must be (n, {vocabulary.entity_length}), got shape {e.shape}")
    z = e[:, vocabulary.entity_blocks["position_xyz"][0] + 2]
    height = e[:, vocabulary.entity_blocks["dimensions_whd"][0] + 1]
    top = z + 0.5 * height
    return log_sigmoid((top[:, None] - top[None, :] - float(rise_m)) / float(scale_m))
