"""Training labels of the concept web: the relation axes and their states, training objects and formations.

A formation is "first RELATION second" by nouns; its states per axis are what the web's relation cliques
and the relation detectors learn from (:class:`FormationLabels`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum

from ..errors import InputError
from ..vocabulary import TabletopVocabulary, load_tabletop_vocabulary

__all__ = [
    "AXES",
    "NEITHER",
    "FormationLabels",
    "TrainingFormation",
    "TrainingObject",
    "axis_states",
    "designed_axes",
    "relation_state",
]

#: The three relation axes and their two relations: the ternary variable's states are
#: (i REL0 j, i REL1 j = j REL0 i, neither).
AXES: Mapping[str, tuple[str, str]] = {
    "vertical": ("on", "below"),
    "lateral": ("left", "right"),
    "depth": ("in_front_of", "behind"),
}
NEITHER = "neither"


def axis_states(axis: str) -> tuple[str, str, str]:
    """The state names of an axis variable, read as "i STATE j": e.g. ("on", "below", "neither")."""
    if axis not in AXES:
        raise InputError(f"unknown axis {axis!r}; expected one of {tuple(AXES)}")
    return (*AXES[axis], NEITHER)


def relation_state(axis: str, relation: str) -> int:
    """State index of "i RELATION j" on ``axis`` (2: neither, when the relation lies on another axis)."""
    states = axis_states(axis)
    return states.index(relation) if relation in states[:2] else 2


def _own_axis(relation: str) -> str | None:
    """The axis a relation lies on ("left" -> "lateral"); None for a name that is no relation."""
    return next((ax for ax, pair in AXES.items() if relation in pair), None)


def designed_axes(relation: str) -> tuple[str, ...]:
    """The axes whose state a formation's designed ``relation`` alone tells: its own, and the vertical one (a
    formation side by side is not stacked; a stacked one is "neither" on both horizontal axes)."""
    own = _own_axis(relation)
    if own is None:
        relations = tuple(r for pair in AXES.values() for r in pair)
        raise InputError(f"unknown spatial relation {relation!r}; expected one of {relations}")
    return tuple(axis for axis in AXES if axis == own or "vertical" in (axis, own))


@dataclass(frozen=True)
class TrainingObject:
    """The labels of one training object: its noun, its five active adjectives, the verbs applied to it."""

    noun: str
    adjectives: tuple[str, ...]
    verbs: tuple[str, ...] = ()


class FormationLabels(StrEnum):
    """Which labels of a training formation the web (and the relation detectors) learn from."""

    AXES = "axes"  # the physical truth on every axis (a "left" pair also in front is "in_front_of" on depth)
    DESIGNED = "designed"  # the designed relation only; the other horizontal axis is unknown


@dataclass(frozen=True)
class TrainingFormation:
    """The labels of one training formation: "first RELATION second" by nouns.

    ``relation`` is the designed relation; ``axes`` (optional) the physical truth of "first STATE second" on
    each axis (keys ``"vertical"``, ``"lateral"``, ``"depth"``; values a relation of the axis or
    ``"neither"``). Without ``axes`` only the designed relation is known: the state of its own axis, and for
    a horizontal relation "not stacked" / for a stacked one "neither" horizontally.
    """

    first: str
    relation: str
    second: str
    axes: Mapping[str, str] | None = None

    def __post_init__(self) -> None:
        if self.axes is None:
            return
        for axis in AXES:
            if self.axes.get(axis) not in axis_states(axis):
                raise InputError(
                    f"formation {self.first} {self.relation} {self.second}: axis {axis!r} must hold one of "
                    f"{axis_states(axis)}, got {self.axes.get(axis)!r}"
                )
        own = _own_axis(self.relation)
        if own is not None and self.axes[own] != self.relation:
            raise InputError(
                f"formation {self.first} {self.relation} {self.second}: its {own} axis holds "
                f"{self.axes[own]!r}, not the designed relation"
            )

    def states(self, labels: FormationLabels | str = FormationLabels.AXES) -> dict[str, int | None]:
        """Per axis the state index of "first STATE second" (:func:`axis_states`), None where unknown."""
        if self.axes is not None and FormationLabels(labels) is FormationLabels.AXES:
            return {axis: axis_states(axis).index(self.axes[axis]) for axis in AXES}
        told = designed_axes(self.relation)
        return {axis: relation_state(axis, self.relation) if axis in told else None for axis in AXES}

    def inverse(self, vocabulary: TabletopVocabulary | None = None) -> TrainingFormation:
        """The same formation read from the second object ("A on B" -> "B below A")."""
        voc = vocabulary if vocabulary is not None else load_tabletop_vocabulary()
        axes = None
        if self.axes is not None:
            axes = {a: v if v == NEITHER else voc.inverse_relation[v] for a, v in self.axes.items()}
        return TrainingFormation(self.second, voc.inverse_relation[self.relation], self.first, axes)
