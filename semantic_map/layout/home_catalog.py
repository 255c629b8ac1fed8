"""What the home layout model puts in each room type: groups, their members, free-standing objects, clutter.

The tables are designed from the object inventories of 374 artist-made rooms of 51 houses and offices
(BEHAVIOR-1K): which object types occur in which room type (the probabilities below) and how many (the
count ranges). A member ``(type, p, lo, hi)`` is present with probability ``p`` and then holds a number
of objects drawn uniformly from ``lo..hi``. A group ``GroupSpec`` occurs in a room with probability
``p``, ``lo..hi`` times. Room-to-room variation comes from these draws; groups of other rooms' concepts
appear at the rates real rooms show them (a desk in a bedroom, a breakfast table in a kitchen), and every
room gets some clutter — portable objects of any room. ``datasets/homes/README.md`` sets the resulting mean
counts per room type beside the inventories' (``tools/inventory_stats.py``).

A curtain belongs to no group: window curtains hang in every room type and a detector's "shower curtain"
is one more curtain (LVIS maps both to ``curtain``), so a curtain says nothing of what a room is for.

Where the inventories and a detector differ, the tables follow what a camera sees: the 40 plates of an
inventory kitchen are mostly stacked inside its cabinets, so a kitchen shows a few; a fridge and a dishwasher
mostly stand in the cabinet run, as fitted kitchens have them.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["BIG", "CLUTTER", "HEIGHT_M", "ROOMS", "RUN_CONCEPTS", "GroupSpec", "Member", "RoomSpec"]

Member = tuple[str, float, int, int]  # (object type, probability, count lo, count hi)


@dataclass(frozen=True)
class GroupSpec:
    concept: str
    p: float
    members: tuple[Member, ...]
    lo: int = 1
    hi: int = 1
    need: tuple[str, ...] = ()  # at least one of these types is present (default: the first member)


@dataclass(frozen=True)
class RoomSpec:
    size_m: tuple[float, float, float, float]  # width lo, hi; depth lo, hi
    groups: tuple[GroupSpec, ...]
    free: tuple[Member, ...]
    clutter_mean: float = 1.0


# Portable objects of any room (Poisson(clutter_mean) per room, free-standing).
CLUTTER: tuple[str, ...] = (
    "book", "cup", "mug", "bottle", "backpack", "handbag", "cell_phone", "laptop", "box", "pot_plant", "lamp",
    "chair", "picture", "basket", "umbrella", "remote", "magazine", "toy", "scissors", "vase", "clock", "paper",
    "bowl", "plate", "trash_can", "stool", "table", "carpet",
)

# Furniture and fixtures (laid out on the floor or the wall; the other members stand on or beside them).
BIG = frozenset({
    "desk", "office_chair", "filing_cabinet", "whiteboard", "projection_screen", "conference_table", "chair", "stool",
    "bench", "sofa", "armchair", "ottoman", "coffee_table", "side_table", "dining_table", "table", "bed", "nightstand",
    "wardrobe", "dresser", "laundry_basket", "cabinet", "wall_cabinet", "base_cabinet", "bookcase", "shelf",
    "floor_lamp", "picture", "mirror", "curtain", "carpet", "pot_plant", "statue", "fireplace", "radiator", "tv",
    "speaker", "fridge", "oven", "stove", "dishwasher", "range_hood", "countertop", "sink", "trash_can", "toilet",
    "urinal", "bathtub", "shower", "towel_rack", "bath_mat", "hand_dryer", "washing_machine", "coat_rack",
    "shoe_rack", "fire_extinguisher", "fan", "piano", "guitar", "printer",
})
# Concepts whose furniture stands in a row along a wall (cabinet runs, shelving, a bathroom's fixtures).
RUN_CONCEPTS = frozenset({"counter-run", "storage-space", "cooking-space", "dressing-space", "entrance-space"})

# Height of an object's centre above the floor (m); others default to 0.4 (floor) or stand on a big member.
HEIGHT_M = {
    "desk": 0.37, "conference_table": 0.37, "dining_table": 0.37, "coffee_table": 0.22, "side_table": 0.3,
    "table": 0.37, "bed": 0.3, "sofa": 0.4, "armchair": 0.4, "chair": 0.45, "office_chair": 0.5, "stool": 0.35,
    "wall_cabinet": 1.75, "base_cabinet": 0.45, "countertop": 0.9, "cabinet": 0.5, "bookcase": 0.9, "shelf": 1.3,
    "wardrobe": 1.0, "dresser": 0.45, "nightstand": 0.3, "picture": 1.5, "mirror": 1.4, "curtain": 1.3,
    "whiteboard": 1.4, "projection_screen": 1.6, "tv": 1.0, "range_hood": 1.8, "oven": 0.45, "stove": 0.9,
    "sink": 0.85, "fridge": 0.9, "dishwasher": 0.45, "toilet": 0.35, "urinal": 0.6, "bathtub": 0.3,
    "shower": 1.0, "towel_rack": 1.0, "hand_dryer": 1.2, "coat_rack": 0.9, "shoe_rack": 0.3, "carpet": 0.01,
    "bath_mat": 0.01, "floor_lamp": 0.8, "clock": 1.8, "radiator": 0.4, "fireplace": 0.5, "piano": 0.6,
}


def _g(concept: str, p: float, members: tuple[Member, ...], lo: int = 1, hi: int = 1,
       need: tuple[str, ...] = ()) -> GroupSpec:
    return GroupSpec(concept, p, members, lo, hi, need)


_WORK: tuple[Member, ...] = (
    ("desk", 1.0, 1, 1), ("office_chair", 0.95, 1, 1), ("monitor", 0.85, 1, 2), ("keyboard", 0.7, 1, 1),
    ("mouse", 0.6, 1, 1), ("laptop", 0.3, 1, 1), ("desktop_computer", 0.25, 1, 1), ("lamp", 0.3, 1, 1),
    ("desk_phone", 0.3, 1, 1), ("pen_holder", 0.25, 1, 1), ("notebook", 0.35, 1, 2), ("paper", 0.3, 1, 3),
    ("mug", 0.3, 1, 1), ("book", 0.2, 1, 3), ("headphones", 0.1, 1, 1), ("mousepad", 0.2, 1, 1),
    ("document_folder", 0.2, 1, 2), ("cell_phone", 0.15, 1, 1), ("stapler", 0.15, 1, 1),
)
_HOME_DESK: tuple[Member, ...] = (
    ("desk", 1.0, 1, 1), ("office_chair", 0.5, 1, 1), ("chair", 0.4, 1, 1), ("laptop", 0.5, 1, 1),
    ("monitor", 0.25, 1, 1), ("keyboard", 0.15, 1, 1), ("mouse", 0.15, 1, 1), ("lamp", 0.4, 1, 1),
    ("book", 0.3, 1, 3), ("notebook", 0.2, 1, 2),
)
_SHELVES: tuple[Member, ...] = (
    ("cabinet", 0.5, 1, 2), ("bookcase", 0.45, 1, 2), ("shelf", 0.3, 1, 2), ("book", 0.5, 2, 8),
    ("box", 0.2, 1, 2), ("vase", 0.1, 1, 1), ("statue", 0.1, 1, 1), ("basket", 0.1, 1, 1), ("clock", 0.05, 1, 1),
)
_LOUNGE: tuple[Member, ...] = (
    ("sofa", 0.9, 1, 2), ("coffee_table", 0.85, 1, 1), ("armchair", 0.5, 1, 2), ("pillow", 0.4, 1, 4),
    ("blanket", 0.15, 1, 1), ("ottoman", 0.2, 1, 1), ("side_table", 0.3, 1, 2), ("lamp", 0.3, 1, 1),
    ("floor_lamp", 0.35, 1, 1), ("remote", 0.25, 1, 1), ("book", 0.2, 1, 3), ("magazine", 0.2, 1, 2),
    ("cup", 0.15, 1, 2), ("mug", 0.1, 1, 1), ("vase", 0.15, 1, 1), ("pot_plant", 0.15, 1, 1), ("carpet", 0.5, 1, 1),
)
_ARMCHAIR: tuple[Member, ...] = (
    ("armchair", 1.0, 1, 2), ("side_table", 0.3, 1, 1), ("ottoman", 0.3, 1, 1), ("coffee_table", 0.3, 1, 1),
    ("pillow", 0.2, 1, 2), ("floor_lamp", 0.2, 1, 1),
)
_TV: tuple[Member, ...] = (("tv", 1.0, 1, 1), ("remote", 0.3, 1, 1), ("speaker", 0.25, 1, 2), ("cabinet", 0.35, 1, 1),
                           ("shelf", 0.15, 1, 1))
_BREAKFAST: tuple[Member, ...] = (
    ("dining_table", 1.0, 1, 1), ("chair", 0.9, 2, 4), ("plate", 0.25, 1, 4), ("bowl", 0.2, 1, 3),
    ("cup", 0.2, 1, 2), ("mug", 0.2, 1, 2), ("bottle", 0.15, 1, 2), ("vase", 0.15, 1, 1), ("fruit", 0.2, 1, 3),
)

ROOMS: dict[str, RoomSpec] = {
    "office": RoomSpec(
        (3.5, 7.0, 3.0, 6.0),
        (
            _g("work-space", 1.0, _WORK, 1, 3),
            _g("storage-space", 0.75, (
                ("cabinet", 0.6, 1, 2), ("bookcase", 0.5, 1, 2), ("shelf", 0.3, 1, 1), ("book", 0.5, 2, 6),
                ("binder", 0.35, 1, 4), ("box", 0.25, 1, 2), ("document_folder", 0.2, 1, 3),
                ("filing_cabinet", 0.3, 1, 1), ("statue", 0.1, 1, 1),
            ), 1, 2, need=("cabinet", "bookcase", "shelf")),
            _g("meeting-space", 0.25, (
                ("conference_table", 1.0, 1, 1), ("office_chair", 0.9, 2, 6), ("chair", 0.3, 1, 4),
                ("whiteboard", 0.4, 1, 1), ("projector", 0.2, 1, 1), ("projection_screen", 0.2, 1, 1),
                ("notebook", 0.3, 1, 3), ("paper", 0.3, 1, 4), ("drinking_glass", 0.2, 1, 4), ("bottle", 0.2, 1, 3),
                ("jug", 0.1, 1, 1), ("laptop", 0.2, 1, 2), ("desk_phone", 0.1, 1, 1),
            )),
            _g("lounge", 0.08, _ARMCHAIR),
        ),
        (
            ("printer", 0.3, 1, 1), ("pot_plant", 0.35, 1, 2), ("picture", 0.3, 1, 2), ("trash_can", 0.4, 1, 1),
            ("whiteboard", 0.2, 1, 1), ("lamp", 0.15, 1, 1), ("floor_lamp", 0.1, 1, 1), ("clock", 0.15, 1, 1),
            ("radiator", 0.2, 1, 1), ("fire_extinguisher", 0.1, 1, 1), ("carpet", 0.1, 1, 1), ("chair", 0.2, 1, 2),
            ("fan", 0.05, 1, 1), ("statue", 0.1, 1, 1),
        ),
    ),
    "kitchen": RoomSpec(
        (3.0, 6.0, 2.5, 5.0),
        (
            _g("counter-run", 0.95, (
                ("countertop", 0.8, 1, 2), ("base_cabinet", 0.95, 1, 3), ("wall_cabinet", 0.85, 1, 4),
                ("sink", 0.6, 1, 1), ("dishwasher", 0.55, 1, 1), ("fridge", 0.7, 1, 1), ("microwave", 0.35, 1, 1),
                ("kettle", 0.3, 1, 1),
                ("toaster", 0.25, 1, 1), ("coffee_maker", 0.3, 1, 1), ("blender", 0.1, 1, 1),
                ("chopping_board", 0.3, 1, 1), ("knife", 0.25, 1, 2), ("dish_rack", 0.2, 1, 1),
                ("spice_rack", 0.15, 1, 1), ("bottle", 0.3, 1, 3), ("mug", 0.2, 1, 3), ("bowl", 0.2, 1, 3),
                ("fruit", 0.2, 1, 3), ("food", 0.15, 1, 2), ("tray", 0.1, 1, 1),
            ), 1, 2, need=("base_cabinet", "wall_cabinet", "countertop")),
            _g("cooking-space", 0.9, (
                ("stove", 0.85, 1, 1), ("oven", 0.85, 1, 1), ("range_hood", 0.5, 1, 1), ("microwave", 0.2, 1, 1),
                ("saucepan", 0.35, 1, 2), ("frying_pan", 0.3, 1, 1), ("pot", 0.35, 1, 2), ("kettle", 0.2, 1, 1),
                ("countertop", 0.3, 1, 1), ("base_cabinet", 0.4, 1, 2), ("wall_cabinet", 0.3, 1, 2),
            ), need=("stove", "oven")),
            _g("dining-space", 0.35, _BREAKFAST),
            _g("storage-space", 0.3, (
                ("shelf", 0.6, 1, 2), ("bookcase", 0.4, 1, 1), ("cabinet", 0.3, 1, 1), ("book", 0.2, 1, 3),
                ("box", 0.2, 1, 2), ("vase", 0.1, 1, 1), ("basket", 0.2, 1, 1), ("bowl", 0.1, 1, 3),
            ), need=("shelf", "bookcase", "cabinet")),
        ),
        (
            ("fridge", 0.2, 1, 1), ("trash_can", 0.6, 1, 1), ("dishwasher", 0.05, 1, 1), ("pot_plant", 0.15, 1, 1),
            ("picture", 0.15, 1, 1), ("clock", 0.2, 1, 1), ("radiator", 0.15, 1, 1), ("fire_extinguisher", 0.15, 1, 1),
            ("stool", 0.15, 1, 3), ("chair", 0.1, 1, 1), ("washing_machine", 0.1, 1, 1), ("curtain", 0.1, 1, 1),
        ),
    ),
    "bedroom": RoomSpec(
        (3.0, 5.5, 3.0, 5.0),
        (
            _g("sleeping-space", 1.0, (
                ("bed", 1.0, 1, 1), ("pillow", 0.5, 1, 3), ("blanket", 0.4, 1, 1), ("nightstand", 0.55, 1, 2),
                ("lamp", 0.55, 1, 2), ("alarm_clock", 0.2, 1, 1), ("teddy_bear", 0.1, 1, 1), ("book", 0.2, 1, 3),
                ("cell_phone", 0.15, 1, 1), ("clock", 0.1, 1, 1),
            )),
            _g("dressing-space", 0.55, (
                ("wardrobe", 0.6, 1, 2), ("dresser", 0.6, 1, 1), ("mirror", 0.35, 1, 1), ("laundry_basket", 0.25, 1, 1),
                ("chair", 0.2, 1, 1), ("coat", 0.1, 1, 2), ("shoe", 0.15, 1, 3), ("box", 0.1, 1, 1),
            ), need=("wardrobe", "dresser")),
            _g("storage-space", 0.4, (*_SHELVES, ("toy", 0.1, 1, 3)), need=("cabinet", "bookcase", "shelf")),
            _g("work-space", 0.2, _HOME_DESK),
            _g("lounge", 0.12, _ARMCHAIR),
            _g("media-space", 0.12, _TV),
        ),
        (
            ("picture", 0.55, 1, 3), ("lamp", 0.15, 1, 1), ("floor_lamp", 0.2, 1, 1), ("carpet", 0.25, 1, 1),
            ("curtain", 0.3, 1, 2), ("pot_plant", 0.15, 1, 1), ("mirror", 0.1, 1, 1), ("radiator", 0.15, 1, 1),
            ("trash_can", 0.1, 1, 1), ("backpack", 0.1, 1, 1), ("suitcase", 0.05, 1, 1), ("chair", 0.15, 1, 1),
            ("clock", 0.1, 1, 1), ("statue", 0.1, 1, 1), ("guitar", 0.05, 1, 1),
        ),
    ),
    "living_room": RoomSpec(
        (4.0, 7.0, 3.5, 6.0),
        (
            _g("lounge", 0.95, _LOUNGE, 1, 1, need=("sofa", "coffee_table", "armchair")),
            _g("lounge", 0.12, _ARMCHAIR),
            _g("media-space", 0.45, _TV),
            _g("storage-space", 0.6, (
                ("bookcase", 0.6, 1, 2), ("cabinet", 0.5, 1, 2), ("shelf", 0.2, 1, 1), ("book", 0.6, 3, 10),
                ("vase", 0.2, 1, 1), ("statue", 0.2, 1, 1), ("box", 0.15, 1, 1), ("clock", 0.1, 1, 1),
                ("basket", 0.1, 1, 1),
            ), need=("cabinet", "bookcase", "shelf")),
            _g("dining-space", 0.3, _BREAKFAST),
            _g("work-space", 0.08, _HOME_DESK),
        ),
        (
            ("picture", 0.75, 1, 3), ("pot_plant", 0.5, 1, 2), ("floor_lamp", 0.3, 1, 1), ("carpet", 0.3, 1, 1),
            ("curtain", 0.4, 1, 2), ("fireplace", 0.1, 1, 1), ("piano", 0.08, 1, 1), ("radiator", 0.1, 1, 1),
            ("clock", 0.2, 1, 1), ("speaker", 0.1, 1, 2), ("mirror", 0.15, 1, 1), ("statue", 0.15, 1, 1),
            ("chair", 0.2, 1, 2), ("vase", 0.1, 1, 1), ("guitar", 0.03, 1, 1), ("table", 0.1, 1, 1),
        ),
    ),
    "bathroom": RoomSpec(
        (1.8, 4.0, 1.5, 3.5),
        (
            _g("toilet-space", 0.93, (
                ("toilet", 1.0, 1, 1), ("toilet_paper", 0.5, 1, 2), ("trash_can", 0.3, 1, 1), ("urinal", 0.15, 1, 2),
                ("hand_dryer", 0.1, 1, 1), ("towel", 0.1, 1, 1),
            ), 1, 1),
            _g("toilet-space", 0.2, (("toilet", 1.0, 1, 1), ("toilet_paper", 0.5, 1, 1), ("urinal", 0.3, 1, 2))),
            _g("washing-space", 0.85, (
                ("sink", 0.95, 1, 2), ("mirror", 0.8, 1, 1), ("soap_dispenser", 0.35, 1, 1), ("toothbrush", 0.3, 1, 2),
                ("toothpaste", 0.2, 1, 1), ("hair_drier", 0.1, 1, 1), ("towel", 0.4, 1, 2), ("cabinet", 0.2, 1, 1),
                ("cup", 0.15, 1, 1),
            ), need=("sink", "mirror")),
            _g("bathing-space", 0.7, (
                ("shower", 0.65, 1, 1), ("bathtub", 0.4, 1, 1), ("towel", 0.4, 1, 2), ("towel_rack", 0.3, 1, 1),
                ("bath_mat", 0.3, 1, 1), ("soap_dispenser", 0.15, 1, 1),
            ), need=("shower", "bathtub")),
        ),
        (
            ("towel_rack", 0.25, 1, 1), ("trash_can", 0.2, 1, 1), ("picture", 0.2, 1, 1), ("radiator", 0.2, 1, 1),
            ("pot_plant", 0.1, 1, 1), ("washing_machine", 0.1, 1, 1), ("laundry_basket", 0.1, 1, 1),
            ("carpet", 0.2, 1, 1), ("hand_dryer", 0.1, 1, 1), ("basket", 0.05, 1, 1), ("curtain", 0.2, 1, 1),
        ),
        clutter_mean=0.5,
    ),
    "dining_room": RoomSpec(
        (3.5, 6.0, 3.0, 5.5),
        (
            _g("dining-space", 1.0, (
                ("dining_table", 1.0, 1, 2), ("chair", 0.95, 3, 8), ("plate", 0.35, 2, 8), ("bowl", 0.25, 1, 4),
                ("cup", 0.15, 1, 4), ("wine_glass", 0.2, 2, 6), ("drinking_glass", 0.2, 1, 6), ("fork", 0.15, 2, 6),
                ("knife", 0.15, 2, 6), ("spoon", 0.1, 1, 4), ("napkin", 0.15, 2, 6), ("place_mat", 0.1, 2, 6),
                ("vase", 0.3, 1, 1), ("candle", 0.15, 1, 3), ("fruit", 0.1, 1, 3), ("bottle", 0.15, 1, 3),
                ("jug", 0.1, 1, 1), ("teapot", 0.05, 1, 1),
            )),
            _g("dining-space", 0.15, _BREAKFAST),
            _g("storage-space", 0.35, (
                ("cabinet", 0.7, 1, 1), ("shelf", 0.3, 1, 1), ("bookcase", 0.2, 1, 1), ("vase", 0.2, 1, 1),
                ("statue", 0.1, 1, 1), ("plate", 0.1, 1, 4),
            ), need=("cabinet", "shelf", "bookcase")),
            _g("lounge", 0.15, (("sofa", 0.5, 1, 1), ("armchair", 0.7, 1, 2), ("coffee_table", 0.5, 1, 1)),
               need=("sofa", "armchair")),
            _g("media-space", 0.15, (("tv", 1.0, 1, 1),)),
        ),
        (
            ("picture", 0.6, 1, 2), ("pot_plant", 0.45, 1, 3), ("carpet", 0.4, 1, 1), ("curtain", 0.3, 1, 2),
            ("floor_lamp", 0.2, 1, 1), ("mirror", 0.1, 1, 1), ("clock", 0.15, 1, 1), ("bench", 0.15, 1, 1),
            ("statue", 0.1, 1, 1),
        ),
    ),
    "corridor": RoomSpec(
        (1.2, 2.2, 4.0, 10.0),
        (
            _g("entrance-space", 0.5, (
                ("coat_rack", 0.6, 1, 1), ("shoe_rack", 0.5, 1, 1), ("coat", 0.4, 1, 4), ("shoe", 0.35, 1, 4),
                ("umbrella", 0.2, 1, 1), ("bench", 0.25, 1, 1), ("backpack", 0.15, 1, 1), ("handbag", 0.1, 1, 1),
                ("suitcase", 0.05, 1, 1), ("mirror", 0.25, 1, 1), ("side_table", 0.2, 1, 1),
            ), need=("coat_rack", "shoe_rack")),
            _g("storage-space", 0.15, (
                ("cabinet", 0.5, 1, 1), ("bookcase", 0.3, 1, 1), ("shelf", 0.4, 1, 1), ("book", 0.2, 1, 4),
                ("box", 0.2, 1, 2),
            ), need=("cabinet", "bookcase", "shelf")),
        ),
        (
            ("picture", 0.4, 1, 3), ("trash_can", 0.2, 1, 1), ("bench", 0.15, 1, 1), ("mirror", 0.1, 1, 1),
            ("pot_plant", 0.15, 1, 1), ("fire_extinguisher", 0.15, 1, 1), ("radiator", 0.15, 1, 1),
            ("carpet", 0.15, 1, 1), ("clock", 0.05, 1, 1), ("floor_lamp", 0.05, 1, 1), ("statue", 0.05, 1, 1),
            ("washing_machine", 0.03, 1, 1), ("table", 0.05, 1, 1),
        ),
        clutter_mean=0.5,
    ),
}
