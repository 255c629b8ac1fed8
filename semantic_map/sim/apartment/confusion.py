"""The detector's confusion model: which object types look alike, and how a label is confused.

``SIMILAR`` lists sets of object types a detector tells apart poorly (shape and size alike: a mug and a
drinking glass, a desk and a dining table, a bookcase and a cupboard ...). Confusions stick to instances
(:func:`confusion_assignment`): each object whose type has look-alikes is confusable with
``SensorParams.confusable_probability``, and then always with the same look-alike (drawn uniformly among
the other members of its type's sets); a type in no set is never confused. A confused detection scores
lower: its score is multiplied by ``CONFUSED_SCORE_FACTOR`` (detectors are less sure of the wrong class).
``SIMILAR_HOME`` is the same table for the home vocabulary (a home apartment's objects).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

import numpy as np

from ...vocabulary import load_vocabulary

__all__ = ["CONFUSED_SCORE_FACTOR", "SIMILAR", "SIMILAR_HOME", "confuse", "confusion_assignment", "similar_types"]

CONFUSED_SCORE_FACTOR = 0.85

SIMILAR: tuple[frozenset[str], ...] = tuple(frozenset(s) for s in (
    {"mug", "drinking_glass"}, {"bottle", "vase", "water_jug"}, {"monitor", "laptop"},
    {"notebook", "notepad", "document_folder"}, {"box", "storage_box"}, {"book", "binder"},
    {"chair", "office_chair"}, {"desk", "dining_table", "conference_table"},
    {"cupboard", "bookcase"}, {"filing_cabinet", "dishwasher"}, {"trash_can", "recycling_bin", "compost_bin"},
    {"saucepan", "frying_pan"}, {"plate", "place_mat", "napkin"}, {"poster", "wall_calendar"},
    {"whiteboard", "projection_screen"}, {"microwave", "oven"}, {"kettle", "coffee_maker"},
    {"desk_phone", "conference_phone"}, {"stapler", "mouse"}, {"mousepad", "chopping_board"},
    {"pen_holder", "knife_block"}, {"clock", "fire_extinguisher"},
))  # fmt: skip

SIMILAR_HOME: tuple[frozenset[str], ...] = tuple(frozenset(s) for s in (
    {"mug", "cup", "drinking_glass"}, {"bottle", "vase"}, {"monitor", "laptop", "tv"},
    {"book", "magazine", "notebook"}, {"chair", "office_chair", "stool"}, {"desk", "dining_table", "table"},
    {"cabinet", "bookcase", "shelf"}, {"wardrobe", "cabinet"}, {"sofa", "armchair"},
    {"coffee_table", "side_table", "nightstand"}, {"lamp", "floor_lamp"}, {"microwave", "oven"},
    {"kettle", "coffee_maker"}, {"bowl", "plate"}, {"towel", "blanket"}, {"picture", "mirror"},
    {"trash_can", "laundry_basket", "basket"}, {"dishwasher", "washing_machine"}, {"remote", "cell_phone"},
    {"fork", "spoon", "knife"}, {"clock", "alarm_clock"}, {"backpack", "handbag"},
    {"saucepan", "pot", "frying_pan"}, {"pillow", "blanket"},
))  # fmt: skip
_TABLES = {"places": SIMILAR, "home": SIMILAR_HOME}


def similar_types(vocabulary: str = "places") -> Mapping[str, tuple[str, ...]]:
    """Object type -> the types it may be confused with (sorted), from ``SIMILAR`` (``SIMILAR_HOME`` for the
    ``home`` vocabulary)."""
    known = set(load_vocabulary(vocabulary).object_types)
    out: dict[str, set[str]] = {}
    for group in _TABLES[vocabulary]:
        for t in group:
            if t not in known:  # pragma: no cover - guards the table against vocabulary changes
                raise ValueError(f"confusion table names {t!r}, which is no object type of the vocabulary")
            out.setdefault(t, set()).update(group - {t})
    return MappingProxyType({t: tuple(sorted(v)) for t, v in sorted(out.items())})


_SIMILAR_CACHE: dict[str, Mapping[str, tuple[str, ...]]] = {}


def confuse(label: str, rng: np.random.Generator, vocabulary: str = "places") -> str:
    """A label similar to ``label`` (``label`` itself when it has none), drawn with ``rng``."""
    table = _SIMILAR_CACHE.get(vocabulary)
    if table is None:
        table = _SIMILAR_CACHE[vocabulary] = similar_types(vocabulary)
    options = table.get(label)
    if not options:
        return label
    return options[int(rng.integers(len(options)))]


def confusion_assignment(targets: Sequence[Any], confusable_probability: float, seed: int,
                         vocabulary: str = "places") -> dict[int, str]:
    """Target index -> the look-alike label its detections may carry, for the confusable objects.

    ``targets`` need ``index``, ``label`` and ``is_door``; one uniform draw per object target (in order) from
    ``np.random.default_rng([seed, 0xC0F])`` decides, a second one picks the look-alike.
    """
    rng = np.random.default_rng([seed, 0xC0F])
    table = similar_types(vocabulary)
    out: dict[int, str] = {}
    for t in targets:
        if t.is_door:
            continue
        u = float(rng.random())
        if u < confusable_probability and table.get(t.label):
            out[int(t.index)] = confuse(t.label, rng, vocabulary)
    return out
