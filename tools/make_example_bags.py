"""Write the example bags of datasets/bags: a walk through an office and a kitchen, in three forms.

    .venv/bin/python tools/make_example_bags.py [--out datasets/bags] [--seed 0]

The rooms come from the seeded layout model (``semantic_map.layout.generate_room``): the first office and
kitchen seeds (from ``--seed`` on) whose doors lie on opposite walls, whose objects number 15..45 each, and
whose same-label objects stand apart by more than the map's fusion gate (``EXAMPLE_LAYOUT``; at most one
close pair per room, so the object count is a fair test of fusion), are put side by side with the two
doors as one doorway. A base with a camera (``semantic_map.sim.walk``) loops each room at ``--inset``
metres from the walls, turning a full circle at two opposite corners, passing from the office into the
kitchen through the doorway (the path ignores furniture: it is a sensor simulation, not a planner). Writes
``office_kitchen.bag`` (ROS 1, lz4 chunks), ``office_kitchen.mcap`` (ROS 2 mcap file, zstd chunks),
``office_kitchen_sqlite3/`` (ROS 2 sqlite3 folder, zstd messages) and ``office_kitchen_truth.json`` (the
rooms, objects and doors the walk was simulated from, and every parameter).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
from dataclasses import asdict
from pathlib import Path

from semantic_map.atomic import atomic_write_text
from semantic_map.layout import LayoutParams, RoomLayout, generate_room
from semantic_map.mapping import MapParams
from semantic_map.sim.walk import CameraModel, Scene, SceneDoor, SceneObject, SceneRoom, WalkParams, write_walk_bag

OPPOSITE = {0: 2, 1: 3, 2: 0, 3: 1}  # wall: 0 south, 1 east, 2 north, 3 west
DOOR_Z_M = 1.0


# Objects of one type stand apart by more than the fusion gate: group concepts (bottle-group ...) are
# spaced 0.5-0.65 m, and the rows of books, binders and folders on shelves and desks are left out (a
# point-detection map fuses objects a few centimetres apart into one).
EXAMPLE_LAYOUT = LayoutParams(
    group_spacing_m=(0.5, 0.65),
    optional_overrides=(("storage-space", "binder", 0.0), ("storage-space", "book", 0.0),
                        ("storage-space", "document_folder", 0.0), ("work-space", "book", 0.0),
                        ("work-space", "document_folder", 0.0)),
)  # fmt: skip
MAX_CLOSE_PAIRS = 1  # same-label clusters (closer than the gate + 0.1 m) a room may have


def fusion_components(room: RoomLayout, radius_m: float) -> int:
    """Objects left after merging same-label objects closer than ``radius_m`` (single linkage)."""
    objs = room.objects
    parent = list(range(len(objs)))

    def find(i: int) -> int:
        while parent[i] != i:
            i = parent[i]
        return i

    for i, j in itertools.combinations(range(len(objs)), 2):
        if objs[i].label == objs[j].label and math.dist(objs[i].position, objs[j].position) < radius_m:
            parent[find(i)] = find(j)
    return len({find(i) for i in range(len(objs))})


def _pick(place_type: str, seed: int, gate_m: float, walls: set[int] | None) -> tuple[RoomLayout, int]:
    for s in itertools.count(seed):
        room = generate_room(place_type, s, params=EXAMPLE_LAYOUT)
        if not 15 <= len(room.objects) <= 45 or len(room.doors) != 1:
            continue
        if walls is not None and room.doors[0].wall not in walls:
            continue
        if fusion_components(room, gate_m + 0.1) >= len(room.objects) - MAX_CLOSE_PAIRS:
            return room, s
    raise AssertionError("unreachable")


def build_scene(seed: int, inset_m: float) -> tuple[Scene, dict[str, object]]:
    gate = MapParams().fusion_gate_m
    office, s_office = _pick("office", seed, gate, None)
    wall = office.doors[0].wall
    kitchen0, s_kitchen = _pick("kitchen", seed, gate, {OPPOSITE[wall]})
    dx = office.doors[0].position_xy[0] - kitchen0.doors[0].position_xy[0]
    dy = office.doors[0].position_xy[1] - kitchen0.doors[0].position_xy[1]
    kitchen = generate_room("kitchen", s_kitchen, origin_xy=(dx, dy), params=EXAMPLE_LAYOUT)
    rooms: list[SceneRoom] = []
    objects: list[SceneObject] = []
    for r_index, room in enumerate((office, kitchen)):
        poly = tuple((float(x), float(y)) for x, y in (room.place.polygon_xy or ()))
        rooms.append(SceneRoom(room.place.place_id, room.place.place_type, poly))
        for o in room.objects:
            objects.append(SceneObject(len(objects), o.label, o.position, o.size_m, r_index))
    door_xy = office.doors[0].position_xy
    door = SceneDoor((door_xy[0], door_xy[1], DOOR_Z_M), (0, 1))

    def corners(room: RoomLayout, near: tuple[float, float]) -> list[tuple[float, float]]:
        """The loop's four corners, counter-clockwise, starting at the one nearest ``near``."""
        x0, y0 = room.origin_xy
        x1, y1 = x0 + room.width_m, y0 + room.length_m
        m = min(inset_m, room.width_m / 3, room.length_m / 3)
        c = [(x0 + m, y0 + m), (x1 - m, y0 + m), (x1 - m, y1 - m), (x0 + m, y1 - m)]
        k = min(range(4), key=lambda i: math.dist(c[i], near))
        return c[k:] + c[:k]

    inward = office.doors[0].inward_yaw_rad
    ux, uy = math.cos(inward), math.sin(inward)  # into the office
    office_side = (door_xy[0] + 0.9 * ux, door_xy[1] + 0.9 * uy)
    kitchen_side = (door_xy[0] - 0.9 * ux, door_xy[1] - 0.9 * uy)
    oc = corners(office, office_side)
    o_loop = [oc[1], oc[2], oc[3], oc[0]]  # round the office, ending at the corner by the door
    k_loop = corners(kitchen, kitchen_side)  # round the kitchen from the corner by the door
    waypoints = [*o_loop, office_side, kitchen_side, *k_loop]
    spin_at = (0, 2, 6 + 1, 6 + 3)  # two opposite corners of each room
    scene = Scene(tuple(rooms), tuple(objects), (door,), tuple(waypoints), spin_at)
    info = {"office_seed": s_office, "kitchen_seed": s_kitchen, "office_id": office.place.place_id,
            "kitchen_id": kitchen.place.place_id, "kitchen_origin_xy": [dx, dy]}  # fmt: skip
    return scene, info


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="datasets/bags", help="output folder")
    ap.add_argument("--seed", type=int, default=0, help="first layout seed tried, and the walk's seed")
    ap.add_argument("--inset", type=float, default=1.0, help="distance of the walk loop from the walls (m)")
    ap.add_argument("--detection-hz", type=float, default=10.0)
    ap.add_argument("--tf-hz", type=float, default=50.0)
    args = ap.parse_args(argv)
    out = Path(args.out)
    scene, info = build_scene(args.seed, args.inset)
    params = WalkParams(seed=args.seed, detection_hz=args.detection_hz, tf_hz=args.tf_hz, map_odom_hz=10.0)
    camera = CameraModel()
    records = {}
    for name, storage in (("office_kitchen.bag", "mcap"), ("office_kitchen.mcap", "mcap"),
                          ("office_kitchen_sqlite3", "sqlite3")):  # fmt: skip
        rec = write_walk_bag(out / name, scene, params, camera, storage=storage, compress=True)
        records[name] = rec
        sys.stdout.write(f"{out / name}: {rec.messages} messages, {rec.detection_frames} detection frames, "
                         f"{rec.detections} detections, {len(rec.seen_objects)}/{len(scene.objects)} objects seen, "
                         f"{rec.duration_s:.1f} s\n")  # fmt: skip
    rec = records["office_kitchen.mcap"]
    truth = {
        "format": "semantic_map.example_walk/1",
        "command": "tools/make_example_bags.py " + " ".join(argv if argv is not None else sys.argv[1:]),
        "layout": info,
        "walk": {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(params).items()},
        "camera": {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(camera).items()},
        "duration_s": rec.duration_s,
        "objects_seen": len(rec.seen_objects),
        "rooms": [{"name": r.name, "type": r.place_type, "polygon_xy": [list(p) for p in r.polygon_xy]}
                  for r in scene.rooms],
        "doors": [{"position": list(d.position), "rooms": list(d.rooms)} for d in scene.doors],
        "waypoints": [list(w) for w in scene.waypoints],
        "spin_at": list(scene.spin_at),
        "objects": [{"id": o.id, "label": o.label, "position": list(o.position), "size_m": list(o.size_m),
                     "room": o.room, "seen": o.id in rec.seen_objects} for o in scene.objects],
    }
    atomic_write_text(out / "office_kitchen_truth.json", json.dumps(truth, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
