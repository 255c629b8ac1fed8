"""Benchmark of SemanticMap.add: detections per second at 1e3, 1e4 and 1e5 detections.

World: a row-major grid of rooms (offices and kitchens, 6 m x 5 m, given as room polygons), each
furnished with functional groups of the vocabulary (core types plus a random subset of the optional
ones, laid out around an anchor along the walls) and a few free-standing objects. The robot visits the
rooms in order; inside a room it sees every object ``--sightings`` times on average (Poisson) in a
shuffled order, with 5 cm Gaussian position noise and scores in [0.5, 1]: most detections are fusion
updates, while new objects keep arriving. Only the ``add`` calls are timed (detections are built
beforehand). Models: the shipped model file, or — while it does not exist — models trained with
``semantic_map.concepts.train_layers`` on synthetic rooms from the same generator (another seed).
With ``--models home`` (or another model file of the home vocabulary) the rooms are the home layout model's
(every home place type in turn, ``semantic_map.layout.home``), laid out on a grid of 8 m x 11 m cells.

Target on one core: >= 20,000 detections/s at 1e5, and per-insert cost at 1e5 over 1e3 <= 2.

    .venv/bin/python tools/bench_map.py [--sizes 1000 10000 100000] [--repeats 7 5 3] [--profile]
    .venv/bin/python tools/bench_map.py --models home
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import statistics
import sys
import time
from dataclasses import dataclass

import numpy as np

from semantic_map.concepts import ModelBundle, load_model_set, load_models, train_layers
from semantic_map.errors import SemanticMapError
from semantic_map.mapping import SemanticMap
from semantic_map.records import Detection, LabelledObject, LabelledPlace
from semantic_map.vocabulary import PlacesVocabulary, load_places_vocabulary

ROOM_W_M, ROOM_D_M, ROOMS_PER_ROW = 6.0, 5.0, 12
HEIGHT_M = {"desk": 0.75, "dining_table": 0.75, "conference_table": 0.75, "cupboard": 1.0, "bookcase": 1.0}


@dataclass(frozen=True)
class Room:
    kind: str
    polygon: tuple[tuple[float, float], ...]
    objects: tuple[LabelledObject, ...]


def _room_concepts(kind: str, vocab: PlacesVocabulary, rng: np.random.Generator) -> list[str]:
    if kind == "office":
        out = ["work-space"] * int(rng.integers(2, 4)) + ["storage-space"]
        if rng.random() < 0.5:
            out.append("meeting-space")
        return out
    small = [c for c in vocab.concepts if vocab.concept_place[c] == "kitchen" and not vocab.optional[c]]
    return ["cooking-space", "garbage-space", "dining-space", *rng.choice(small, size=2, replace=False)]


def make_room(index: int, vocab: PlacesVocabulary, rng: np.random.Generator, first_id: int) -> Room:
    kind = "office" if index % 2 == 0 else "kitchen"
    ox, oy = (index % ROOMS_PER_ROW) * (ROOM_W_M + 1.0), (index // ROOMS_PER_ROW) * (ROOM_D_M + 1.0)
    polygon = ((ox, oy), (ox + ROOM_W_M, oy), (ox + ROOM_W_M, oy + ROOM_D_M), (ox, oy + ROOM_D_M))
    objects: list[LabelledObject] = []
    concepts = _room_concepts(kind, vocab, rng)
    for g, concept in enumerate(concepts):
        # Anchors along the walls, spread so that neighbouring groups sit ~1.5-2.5 m apart.
        ax = ox + 0.8 + (ROOM_W_M - 1.6) * (g + 0.5) / len(concepts)
        ay = oy + (0.6 if g % 2 == 0 else ROOM_D_M - 0.6)
        optional = list(vocab.optional[concept])
        k = int(rng.integers(0, min(len(optional), 5) + 1)) if optional else 0
        labels = [*vocab.core[concept], *(rng.choice(optional, size=k, replace=False) if k else [])]
        if not vocab.optional[concept]:
            labels = labels * int(rng.integers(2, 5))  # small groups: several mugs, bottles...
        for label in labels:
            px = float(np.clip(ax + rng.normal(0, 0.35), ox + 0.15, ox + ROOM_W_M - 0.15))
            py = float(np.clip(ay + rng.normal(0, 0.25), oy + 0.15, oy + ROOM_D_M - 0.15))
            pos = (px, py, HEIGHT_M.get(label, 0.8))
            objects.append(LabelledObject(first_id + len(objects), str(label), pos, g, concept))
    for _ in range(int(rng.integers(1, 4))):
        label = str(rng.choice(vocab.free_standing))
        pos = (ox + rng.uniform(0.3, ROOM_W_M - 0.3), oy + rng.uniform(0.3, ROOM_D_M - 0.3), 0.5)
        objects.append(LabelledObject(first_id + len(objects), label, pos, None, None))
    return Room(kind, polygon, tuple(objects))


HOME_CELL_M = (8.0, 11.0)


def make_home_room(index: int, vocab: PlacesVocabulary, rng: np.random.Generator, first_id: int) -> Room:
    """Room ``index`` of a grid of home-layout-model rooms (each place type in turn)."""
    from semantic_map.layout.home import generate_home_room

    kind = vocab.place_types[index % len(vocab.place_types)]
    place = generate_home_room(kind, int(rng.integers(2**31)), vocab=vocab)
    ox, oy = (index % ROOMS_PER_ROW) * HOME_CELL_M[0], (index // ROOMS_PER_ROW) * HOME_CELL_M[1]
    assert place.polygon_xy is not None
    polygon = tuple((ox + x, oy + y) for x, y in place.polygon_xy)
    objects = tuple(
        LabelledObject(first_id + i, o.label, (ox + o.position[0], oy + o.position[1], o.position[2]), o.group,
                       o.concept)
        for i, o in enumerate(place.objects)
    )
    return Room(kind, polygon, objects)


def make_stream(n: int, vocab: PlacesVocabulary, seed: int, sightings: float) -> tuple[list[Detection], list[Room]]:
    """Exactly ``n`` detections over as many rooms as they need."""
    rng = np.random.default_rng(seed)
    dets: list[Detection] = []
    rooms: list[Room] = []
    t = 0.0
    room_maker = make_home_room if vocab.name == "home" else make_room
    while len(dets) < n:
        room = room_maker(len(rooms), vocab, rng, sum(len(r.objects) for r in rooms))
        rooms.append(room)
        seen = [o for o in room.objects for _ in range(max(1, int(rng.poisson(sightings))))]
        for j in rng.permutation(len(seen)):
            o = seen[int(j)]
            x, y, z = (float(v) for v in np.asarray(o.position) + rng.normal(0.0, 0.05, 3))
            t += 1.0 / 30.0
            dets.append(Detection(o.label, (x, y, z), float(rng.uniform(0.5, 1.0)), t))
    return dets[:n], rooms


def bench_models(vocab: PlacesVocabulary, name: str | None = None) -> tuple[ModelBundle, str]:
    if name is not None:
        return load_models(name), f"model {name}"
    try:
        return load_models(), "shipped model file"
    except SemanticMapError:
        rng = np.random.default_rng(12345)
        places = []
        for i in range(40):
            room = make_room(i, vocab, rng, 0)
            places.append(LabelledPlace(f"synthetic_{i}", room.kind, "train", room.objects, room.polygon))
        concepts, place_model = train_layers(places, constrained=True, vocab=vocab)
        return ModelBundle(concepts, place_model, "constrained", vocab.digest), "models trained on synthetic rooms"


def run_once(models: ModelBundle, dets: list[Detection], rooms: list[Room]) -> tuple[float, SemanticMap]:
    smap = SemanticMap(models, room_polygons=[r.polygon for r in rooms])
    add = smap.add
    start = time.perf_counter()
    for d in dets:
        add(d)
    return time.perf_counter() - start, smap


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    ap.add_argument("--repeats", type=int, nargs="+", default=[15, 7, 3])
    ap.add_argument("--sightings", type=float, default=20.0, help="mean sightings per object")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--profile", action="store_true", help="cProfile the largest size")
    ap.add_argument("--models", help="a shipped model's name (office_kitchen, home) or a model file "
                    "(default: the shipped office/kitchen model); its vocabulary picks the rooms")
    args = ap.parse_args(argv)
    vocab = load_places_vocabulary()
    if args.models is not None:
        try:
            vocab = load_model_set(args.models).vocabulary
        except SemanticMapError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    models, source = bench_models(vocab, args.models)
    print(f"models: {source}")
    per_insert: dict[int, float] = {}
    for k, n in enumerate(args.sizes):
        dets, rooms = make_stream(n, vocab, args.seed, args.sightings)
        repeats = args.repeats[min(k, len(args.repeats) - 1)]
        times = []
        smap = None
        for _ in range(repeats):
            dt, smap = run_once(models, dets, rooms)
            times.append(dt)
        assert smap is not None
        med = statistics.median(times)
        per_insert[n] = med / n
        t0 = time.perf_counter()
        n_obj, n_grp, n_pl = len(smap.objects), len(smap.groups), len(smap.places)
        t1 = time.perf_counter()
        text = smap.to_json()
        t2 = time.perf_counter()
        print(
            f"{n:>8} detections: {n / med:>10,.0f} det/s  (median of {repeats}, {med * 1e3:8.1f} ms)  "
            f"{n_obj} objects, {n_grp} groups, {n_pl} places; records {1e3 * (t1 - t0):.0f} ms, "
            f"to_json {1e3 * (t2 - t1):.0f} ms ({len(text) / 1e6:.1f} MB)"
        )
    lo, hi = min(per_insert), max(per_insert)
    ratio = per_insert[hi] / per_insert[lo]
    print(f"per-insert cost at {hi:,} over {lo:,}: {ratio:.2f}  (target <= 2; det/s at {hi:,} target >= 20,000)")
    if args.profile:
        dets, rooms = make_stream(max(args.sizes), vocab, args.seed, args.sightings)
        prof = cProfile.Profile()
        prof.enable()
        run_once(models, dets, rooms)
        prof.disable()
        pstats.Stats(prof, stream=sys.stdout).sort_stats("tottime").print_stats(15)
    return 0


if __name__ == "__main__":
    sys.exit(main())
