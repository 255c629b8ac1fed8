"""The detector's confusion model: which object types look alike, and how a label is confused.

``SIMILAR`` lists sets of object types a detector tells apart poorly (shape and size alike: a mug and a
drinking glass, a desk and a dining table, a bookcase and a cupboard ...). A detection whose label is
confused (``SensorParams.confusion_probability``) takes one of the other members of its type's sets,
uniformly; a type in no set is never confused. A confused detection scores lower: its score is multiplied
by ``CONFUSED_SCORE_FACTOR`` (detectors are less sure of the wrong class).
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from ...vocabulary import load_places_vocabulary

__all__ = ["CONFUSED_SCORE_FACTOR", "SIMILAR", "confuse", "similar_types"]

CONFUSED_SCORE_FACTOR = 0.8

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


def similar_types() -> Mapping[str, tuple[str, ...]]:
    """Object type -> the types it may be confused with (sorted), from ``SIMILAR``."""
    known = set(load_places_vocabulary().object_types)
    out: dict[str, set[str]] = {}
    for group in SIMILAR:
        for t in group:
            if t not in known:  # pragma: no cover - guards the table against vocabulary changes
                raise ValueError(f"confusion table names {t!r}, which is no object type of the vocabulary")
            out.setdefault(t, set()).update(group - {t})
    return MappingProxyType({t: tuple(sorted(v)) for t, v in sorted(out.items())})


_SIMILAR_CACHE: dict[str, Mapping[str, tuple[str, ...]]] = {}


def confuse(label: str, rng: np.random.Generator) -> str:
    """A label similar to ``label`` (``label`` itself when it has none), drawn with ``rng``."""
    table = _SIMILAR_CACHE.get("t")
    if table is None:
        table = _SIMILAR_CACHE["t"] = similar_types()
    options = table.get(label)
    if not options:
        return label
    return options[int(rng.integers(len(options)))]
