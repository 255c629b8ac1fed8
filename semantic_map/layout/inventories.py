"""Object inventories of real rooms (BEHAVIOR-1K's ``combined_room_object_list.json``) in home-vocabulary terms.

The file lists, per scene and room (``bedroom_0``), object counts by ``CATEGORY-MODEL``. A room's type is
its name without the index; the BEHAVIOR room types that are home place types map by
:data:`ROOM_TYPES`; a category maps to a home object type by the shipped ``behavior`` label map (categories
it leaves out — walls, lights, doors, the many no home type names — are dropped). The file is evidence for
designing the home layout model and for checking the home model on real rooms; it is not shipped.
"""

from __future__ import annotations

import json
import os
import re
from collections import Counter, defaultdict
from dataclasses import dataclass
from pathlib import Path

from ..errors import DataFormatError

__all__ = ["ROOM_TYPES", "InventoryRoom", "load_inventories", "mean_counts"]

ROOM_TYPES = {
    "kitchen": "kitchen", "bedroom": "bedroom", "childs_room": "bedroom", "living_room": "living_room",
    "bathroom": "bathroom", "dining_room": "dining_room", "corridor": "corridor", "private_office": "office",
    "shared_office": "office", "meeting_room": "office",
}  # fmt: skip
_INDEX = re.compile(r"_\d+$")


@dataclass(frozen=True)
class InventoryRoom:
    scene: str
    room: str
    place_type: str
    counts: Counter[str]  # home object type -> count
    unmapped: int  # objects of categories with no home type


def load_inventories(path: str | os.PathLike[str]) -> list[InventoryRoom]:
    """The rooms of home place types, their objects counted by home type."""
    from ..ros.label_map import load_label_map

    p = Path(path)
    try:
        scenes = json.loads(p.read_text(encoding="utf-8"))["scenes"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise DataFormatError(str(p), "scenes", f"not a BEHAVIOR room inventory file ({exc})") from exc
    labels = load_label_map("behavior", vocabulary="home")
    rooms = []
    for scene in sorted(scenes):
        for room in sorted(scenes[scene]):
            place_type = ROOM_TYPES.get(_INDEX.sub("", room))
            if place_type is None:
                continue
            counts: Counter[str] = Counter()
            unmapped = 0
            for key, n in scenes[scene][room].items():
                t = labels.entries.get(key.rsplit("-", 1)[0])
                if t is None:
                    unmapped += int(n)
                else:
                    counts[t] += int(n)
            rooms.append(InventoryRoom(scene, room, place_type, counts, unmapped))
    return rooms


def mean_counts(rooms: list[tuple[str, Counter[str]]]) -> dict[str, dict[str, float]]:
    """Mean count of every object type per place type, over ``(place type, counts)`` rooms."""
    total: dict[str, Counter[str]] = defaultdict(Counter)
    n: Counter[str] = Counter()
    for place_type, counts in rooms:
        n[place_type] += 1
        total[place_type].update(counts)
    return {t: {k: v / n[t] for k, v in sorted(total[t].items())} for t in sorted(n)}
