"""Which verbs are active for an object: the effect a behaviour had on it, read by a rule (training labels).

A verb concept describes the change a behaviour induces on an object; whether the behaviour had *its* effect
on a given object is the verb's label for that object (the training supervision of the verb prototypes and of
the web's noun-verb and adjective-verb cliques, as a human labels the adjectives). A ball pushed rolls on and
a cup knocked down tips over: push and knock_down are active for them; a plate knocked down only slides, so
knock_down is not active for it; a tall thin cylinder pushed topples instead of sliding, so that push is not
active for it.

The rule (:class:`VerbEffectRule`, thresholds are parameters) reads the effect vector (visual after - before):
its position block (robot frame, m) and its dimensions block (w h d, m):

- **tipped**: the height fell by at least ``tipped_min_m`` (the object now lies on a side);
- ``push_<dir>``, ``move_<dir>``, ``throw`` (direction forward): moved at least ``moved_min_m`` along the
  behaviour's direction (left +y, right -y, forward +x, backward -x) and not tipped;
- ``knock_down``: tipped;
- ``grasp``, ``drop``, ``shake`` (the object is put back where it was): moved less than ``still_max_m`` and
  not tipped.

The rule is a pure function of one effect vector, so the verb detectors can be calibrated on every effect
of the training set (a push that also leaves the object upright 10 cm to the left is a "move_left" effect).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from ..vocabulary import TabletopVocabulary, load_tabletop_vocabulary

__all__ = ["VerbEffectRule", "active_verbs", "effect_membership"]

#: direction (robot frame, unit vector) of the verbs that carry an object somewhere
_DIRECTIONS: Mapping[str, tuple[float, float, float]] = {
    "left": (0.0, 1.0, 0.0),
    "right": (0.0, -1.0, 0.0),
    "forward": (1.0, 0.0, 0.0),
    "backward": (-1.0, 0.0, 0.0),
}
_STILL = ("grasp", "drop", "shake")


@dataclass(frozen=True)
class VerbEffectRule:
    """Thresholds of the verb-effect rule (see the module docstring)."""

    moved_min_m: float = 0.05  # half the 10 cm a push or a carry travels
    still_max_m: float = 0.02
    tipped_min_m: float = 0.02  # a height loss no settling explains (noise: ~1 mm)

    def __post_init__(self) -> None:
        for name in ("moved_min_m", "still_max_m", "tipped_min_m"):
            if not getattr(self, name) > 0:
                raise InputError(f"VerbEffectRule.{name} must be positive, got {getattr(self, name)!r}")

    def direction(self, verb: str) -> tuple[float, float, float] | None:
        """The direction a carrying verb moves its object (None for knock_down and the still verbs)."""
        if verb == "throw":
            return _DIRECTIONS["forward"]
        for suffix, d in _DIRECTIONS.items():
            if verb.startswith(("push_", "move_")) and verb.endswith("_" + suffix):
                return d
        return None

    def active(self, verb: str, effect: npt.ArrayLike, vocabulary: TabletopVocabulary | None = None) -> bool:
        """Whether ``effect`` (a 66-vector) shows the effect of ``verb``."""
        return bool(
            self.membership(np.asarray(effect, dtype=np.float64)[None, :], vocabulary)[0, _index(verb, vocabulary)]
        )

    def membership(self, effects: npt.ArrayLike, vocabulary: TabletopVocabulary | None = None) -> npt.NDArray[np.bool_]:
        """(n, 13) booleans: which verbs' effects each of the ``effects`` (n, 66) shows."""
        voc = vocabulary if vocabulary is not None else load_tabletop_vocabulary()
        e = np.atleast_2d(np.asarray(effects, dtype=np.float64))
        if e.ndim != 2 or e.shape[1] != voc.effect_length:
            raise InputError(f"effect vectors must have {voc.effect_length} numbers, got shape {e.shape}")
        p0, p1 = voc.entity_blocks["position_xyz"]
        d0, _ = voc.entity_blocks["dimensions_whd"]
        moved = e[:, p0:p1]
        tipped = e[:, d0 + 1] <= -self.tipped_min_m
        still = np.linalg.norm(moved, axis=1) < self.still_max_m
        out = np.zeros((e.shape[0], len(voc.verbs)), dtype=bool)
        for k, verb in enumerate(voc.verbs):
            d = self.direction(verb)
            if d is not None:
                out[:, k] = (moved @ np.asarray(d) >= self.moved_min_m) & ~tipped
            elif verb == "knock_down":
                out[:, k] = tipped
            elif verb in _STILL:
                out[:, k] = still & ~tipped
            else:
                raise InputError(f"the verb-effect rule knows no verb {verb!r}")
        return out


def _index(verb: str, vocabulary: TabletopVocabulary | None) -> int:
    verbs = (vocabulary if vocabulary is not None else load_tabletop_vocabulary()).verbs
    if verb not in verbs:
        raise InputError(f"unknown verb {verb!r}; expected one of {verbs}")
    return verbs.index(verb)


def effect_membership(
    effects: Mapping[str, npt.ArrayLike],
    rule: VerbEffectRule | None = None,
    vocabulary: TabletopVocabulary | None = None,
) -> dict[str, bool]:
    """Per applied verb (the keys of ``effects``: verb -> its effect vector on one object), whether the verb
    had its effect on the object."""
    r = rule if rule is not None else VerbEffectRule()
    return {v: r.active(v, e, vocabulary) for v, e in effects.items()}


def active_verbs(
    effects: Mapping[str, npt.ArrayLike],
    rule: VerbEffectRule | None = None,
    vocabulary: TabletopVocabulary | None = None,
) -> tuple[str, ...]:
    """The verbs active for one object (vocabulary order), from the effects of the behaviours applied to it."""
    voc = vocabulary if vocabulary is not None else load_tabletop_vocabulary()
    m = effect_membership(effects, rule, voc)
    return tuple(v for v in voc.verbs if m.get(v, False))
