"""Object sizes and furnishing recipes: what a typical office or kitchen object measures and how often it occurs.

Sizes are ``(w, d, h)`` in metres of the object's box as it stands in the room: ``w`` along its local x,
``d`` along its local y (its front faces local +y), ``h`` up. They are typical catalogue figures (an A1
poster is 0.59 x 0.84 m, a kitchen module 0.6 m wide, a desk 0.75 m high); each instance is jittered by
``LayoutParams.size_jitter``.

``OPTIONAL_PROBABILITY[concept][label]`` is the chance that one slot of an optional member is filled
(a work-space has one slot per optional type; a dining-space one slot per seat for place-setting items;
an entry for a core type is an additional instance, such as a second monitor).
``COUNT_RANGE`` gives how many of a multiply occurring member a group gets (binders on a bookcase).
``FREE_STANDING_WEIGHT`` is the relative frequency of free-standing object types per place type.
Tune them through ``LayoutParams.optional_scale`` / ``LayoutParams.optional_overrides``.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

__all__ = [
    "COUNT_RANGE",
    "FREE_STANDING_WEIGHT",
    "GROUP_SPOT_WEIGHT",
    "OPTIONAL_PROBABILITY",
    "SIZE_M",
]

Size = tuple[float, float, float]

SIZE_M: Mapping[str, Size] = MappingProxyType({
    # work-space
    "desk": (1.6, 0.8, 0.75),
    "office_chair": (0.62, 0.62, 1.05),
    "monitor": (0.56, 0.2, 0.45),
    "keyboard": (0.44, 0.14, 0.03),
    "mouse": (0.065, 0.11, 0.04),
    "desktop_computer": (0.19, 0.42, 0.42),
    "laptop": (0.34, 0.26, 0.22),
    "desk_lamp": (0.16, 0.16, 0.45),
    "desk_phone": (0.2, 0.2, 0.1),
    "pen_holder": (0.08, 0.08, 0.11),
    "stapler": (0.045, 0.16, 0.06),
    "notebook": (0.21, 0.3, 0.015),
    "paper_tray": (0.26, 0.34, 0.08),
    "headphones": (0.18, 0.09, 0.2),
    "mousepad": (0.25, 0.21, 0.004),
    "document_folder": (0.24, 0.32, 0.035),
    # storage-space
    "filing_cabinet": (0.47, 0.62, 1.02),
    "bookcase": (0.9, 0.35, 1.9),
    "cupboard": (1.0, 0.5, 2.0),
    "shelf": (1.0, 0.25, 0.03),
    "binder": (0.08, 0.29, 0.32),
    "storage_box": (0.36, 0.3, 0.25),
    "box": (0.3, 0.22, 0.24),
    "book": (0.04, 0.17, 0.24),  # standing upright, spine facing out
    # meeting-space
    "conference_table": (2.4, 1.1, 0.74),
    "chair": (0.48, 0.5, 0.86),
    "whiteboard": (1.5, 0.03, 1.0),
    "projector": (0.3, 0.25, 0.1),
    "projection_screen": (1.8, 0.06, 1.35),
    "conference_phone": (0.24, 0.24, 0.06),
    "water_jug": (0.13, 0.13, 0.26),
    "notepad": (0.15, 0.21, 0.01),
    "drinking_glass": (0.075, 0.075, 0.12),
    "bottle": (0.08, 0.08, 0.3),
    # cooking-space
    "stove": (0.6, 0.52, 0.05),  # hob on the counter top
    "oven": (0.6, 0.55, 0.6),  # under the hob
    "microwave": (0.5, 0.38, 0.3),
    "kettle": (0.22, 0.16, 0.25),
    "toaster": (0.28, 0.18, 0.2),
    "coffee_maker": (0.22, 0.3, 0.38),
    "saucepan": (0.2, 0.2, 0.12),
    "frying_pan": (0.28, 0.28, 0.06),
    "sink": (0.8, 0.5, 0.2),  # basin set into the counter, rim at counter height
    "chopping_board": (0.4, 0.28, 0.02),
    "knife_block": (0.12, 0.2, 0.25),
    "spice_rack": (0.4, 0.1, 0.3),
    "range_hood": (0.6, 0.5, 0.3),
    "dish_rack": (0.45, 0.35, 0.15),
    # garbage-space
    "trash_can": (0.35, 0.35, 0.6),
    "recycling_bin": (0.35, 0.3, 0.5),
    "compost_bin": (0.25, 0.2, 0.28),
    "broom": (0.28, 0.1, 1.3),
    # dining-space
    "dining_table": (1.2, 0.8, 0.75),
    "plate": (0.26, 0.26, 0.02),
    "cutlery": (0.05, 0.2, 0.01),
    "napkin": (0.2, 0.2, 0.005),
    "vase": (0.12, 0.12, 0.3),
    "fruit_bowl": (0.28, 0.28, 0.12),
    "place_mat": (0.45, 0.32, 0.003),
    "mug": (0.12, 0.09, 0.1),
    # group-only and free-standing
    "bag": (0.4, 0.22, 0.45),
    "poster": (0.59, 0.01, 0.84),
    "fridge": (0.6, 0.65, 1.8),
    "dishwasher": (0.6, 0.57, 0.82),
    "pot_plant": (0.35, 0.35, 0.8),
    "clock": (0.3, 0.05, 0.3),
    "coat_rack": (0.5, 0.5, 1.8),
    "radiator": (1.0, 0.1, 0.6),
    "fire_extinguisher": (0.18, 0.15, 0.5),
    "printer": (0.55, 0.5, 0.95),  # floor-standing multifunction printer
    "wall_calendar": (0.3, 0.01, 0.45),
})

OPTIONAL_PROBABILITY: Mapping[str, Mapping[str, float]] = MappingProxyType({
    "work-space": MappingProxyType({
        "monitor": 0.3,  # a second monitor (the first is core)
        "desktop_computer": 0.45, "laptop": 0.35, "desk_lamp": 0.35, "desk_phone": 0.45, "pen_holder": 0.45,
        "stapler": 0.25, "notebook": 0.4, "paper_tray": 0.3, "headphones": 0.2, "mousepad": 0.45,
        "document_folder": 0.3, "mug": 0.4, "book": 0.3,
    }),
    "storage-space": MappingProxyType({
        "filing_cabinet": 0.5, "shelf": 0.4, "binder": 0.7, "storage_box": 0.45, "book": 0.6,
        "document_folder": 0.4, "box": 0.4,
    }),
    "meeting-space": MappingProxyType({
        "whiteboard": 0.6, "projector": 0.4, "projection_screen": 0.35, "conference_phone": 0.45,
        "water_jug": 0.4, "notepad": 0.3, "drinking_glass": 0.3, "bottle": 0.25,
    }),
    "cooking-space": MappingProxyType({
        "oven": 0.8, "microwave": 0.7, "kettle": 0.75, "toaster": 0.5, "coffee_maker": 0.65, "saucepan": 0.55,
        "frying_pan": 0.45, "chopping_board": 0.5, "knife_block": 0.6, "spice_rack": 0.5, "range_hood": 0.75,
        "dish_rack": 0.65,
    }),
    "garbage-space": MappingProxyType({"recycling_bin": 0.6, "compost_bin": 0.4, "broom": 0.35}),
    "dining-space": MappingProxyType({
        "plate": 0.55, "cutlery": 0.5, "napkin": 0.25, "vase": 0.4, "fruit_bowl": 0.5, "place_mat": 0.45,
        "drinking_glass": 0.4, "bottle": 0.35, "mug": 0.25,
    }),
})

# (min, max) number of instances of a member that can occur several times in one group.
COUNT_RANGE: Mapping[str, Mapping[str, tuple[int, int]]] = MappingProxyType({
    "storage-space": MappingProxyType({"binder": (2, 6), "book": (2, 6), "box": (1, 2), "storage_box": (1, 2),
                                       "document_folder": (1, 3)}),
    "work-space": MappingProxyType({"book": (1, 3), "mug": (1, 2), "document_folder": (1, 3)}),
})

FREE_STANDING_WEIGHT: Mapping[str, Mapping[str, float]] = MappingProxyType({
    "office": MappingProxyType({
        "radiator": 3.0, "pot_plant": 2.0, "clock": 1.2, "coat_rack": 1.2, "fire_extinguisher": 1.0,
        "printer": 1.2, "wall_calendar": 1.2, "trash_can": 1.5, "poster": 1.5, "bag": 1.0,
    }),
    "kitchen": MappingProxyType({
        "radiator": 2.0, "pot_plant": 1.5, "clock": 2.0, "coat_rack": 0.3, "fire_extinguisher": 1.2,
        "wall_calendar": 1.5, "trash_can": 0.6, "poster": 1.0, "bag": 0.8,
    }),
})

# Where each kitchen group concept stands: spot kind -> weight.
# counter: free stretch of the counter top; cabinet_top: on the wall cabinets; shelf: a wall shelf;
# sideboard: a low cabinet against a free wall; floor: along a free wall; wall: hung on a free wall.
GROUP_SPOT_WEIGHT: Mapping[str, Mapping[str, float]] = MappingProxyType({
    "bottle-group": MappingProxyType({"counter": 0.3, "floor": 0.3, "cabinet_top": 0.15, "sideboard": 0.25}),
    "glass-group": MappingProxyType({"shelf": 0.45, "counter": 0.25, "sideboard": 0.3}),
    "box-group": MappingProxyType({"cabinet_top": 0.35, "floor": 0.3, "shelf": 0.15, "counter": 0.2}),
    "mug-group": MappingProxyType({"shelf": 0.4, "counter": 0.35, "sideboard": 0.25}),
    "bag-group": MappingProxyType({"floor": 0.7, "wall": 0.3}),  # wall: hanging on hooks
    "poster-group": MappingProxyType({"wall": 1.0}),
    "book-group": MappingProxyType({"shelf": 0.5, "sideboard": 0.3, "counter": 0.2}),
})
