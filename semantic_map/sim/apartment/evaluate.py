"""Score one replayed apartment against its ground truth.

Matching (map object -> true object): a map object matches the nearest true object *of the same label*
whose centre lies within ``match_radius_m + size_factor * max(w, d)`` (3-D distance; the size term only
when the true object's size is known, i.e. for a simulated apartment: a map object of a 2.4 m table is
placed on its visible part, so big objects get a wider radius). Several map objects may match one true
object (duplicates after imperfect fusion); a map object without a match (a false positive, a confused
label, a badly placed estimate) is *unmatched* and counts in no rate below.

Scores:

- **room typed right**: a true room's *place* is the map place that holds most of its matched map
  objects (ties: the lower place id); the room is right when that place is classified (exactly one type
  accepted) as the room's true type. A room with no matched object is wrong.
- **fused rooms**: two true rooms whose place is the same map place.
- **group concepts**: over the matched map objects whose group is classified (one concept accepted):
  correct when the group's concept is the matched true object's concept (a free-standing true object,
  concept None, is incorrect in any classified group — the Table II/III rule of docs/protocols.md).
- leaked objects: matched objects outside their room's place (reported, not a rate of the acceptance).

``evaluate_apartment(seed)`` simulates, replays and scores one apartment (the fleet evaluation's unit).
"""

from __future__ import annotations

import math
import tempfile
from collections import Counter, defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...errors import InputError
from ...records import LabelledPlace, ObjectId

__all__ = [
    "ApartmentScores",
    "MatchParams",
    "RoomScore",
    "evaluate_apartment",
    "fleet_totals",
    "format_fleet",
    "match_objects",
    "replay_run",
    "rooms_by_type",
    "score_map",
]

TrueKey = tuple[str, ObjectId]  # (place id, object id)


@dataclass(frozen=True)
class MatchParams:
    """How map objects are matched to true objects (see the module docstring)."""

    match_radius_m: float = 0.5
    size_factor: float = 0.5

    def __post_init__(self) -> None:
        if not (math.isfinite(self.match_radius_m) and self.match_radius_m > 0):
            raise InputError(f"MatchParams.match_radius_m must be > 0, got {self.match_radius_m!r}")
        if not (math.isfinite(self.size_factor) and self.size_factor >= 0):
            raise InputError(f"MatchParams.size_factor must be >= 0, got {self.size_factor!r}")


@dataclass(frozen=True)
class RoomScore:
    """One true room: its place in the map and that place's decision."""

    room: str
    true_type: str
    place: int | None
    classified_type: str | None
    outcome: str | None
    objects: int
    matched: int  # map objects matched to this room's true objects
    found: int  # true objects of the room matched by at least one map object
    true_concepts: dict[str, int] = field(default_factory=dict)  # true groups per concept
    map_concepts: dict[str, int] = field(default_factory=dict)  # classified groups of its place per concept

    @property
    def correct(self) -> bool:
        return self.classified_type is not None and self.classified_type == self.true_type


@dataclass(frozen=True)
class ApartmentScores:
    """The scores of one apartment (see the module docstring)."""

    seed: int | None
    rooms: tuple[RoomScore, ...]
    fused_pairs: tuple[tuple[str, str], ...]
    concept_correct: int
    concept_total: int
    map_objects: int
    matched_objects: int
    leaked_objects: int
    places: int

    @property
    def rooms_correct(self) -> int:
        return sum(r.correct for r in self.rooms)

    @property
    def room_rate(self) -> float:
        return self.rooms_correct / len(self.rooms) if self.rooms else math.nan

    @property
    def concept_rate(self) -> float:
        return self.concept_correct / self.concept_total if self.concept_total else math.nan

    @property
    def fused(self) -> bool:
        return bool(self.fused_pairs)

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["rooms"] = [{**asdict(r), "correct": r.correct} for r in self.rooms]
        d.update(rooms_correct=self.rooms_correct, room_rate=self.room_rate, concept_rate=self.concept_rate,
                 fused=self.fused)  # fmt: skip
        return d


def _doc(smap_or_doc: Any) -> Mapping[str, Any]:
    if isinstance(smap_or_doc, Mapping):
        return smap_or_doc
    from ...ros import map_document

    return map_document(smap_or_doc)


def match_objects(
    objects: Sequence[Mapping[str, Any]],
    truth: Sequence[LabelledPlace],
    params: MatchParams | None = None,
    sizes: Mapping[TrueKey, tuple[float, float, float]] | None = None,
) -> list[TrueKey | None]:
    """For each map object (``{"label", "position"}``), the (place id, object id) it matches, or None."""
    P = params or MatchParams()
    by_label: dict[str, list[tuple[TrueKey, np.ndarray, float]]] = defaultdict(list)
    for place in truth:
        for o in place.objects:
            key = (place.place_id, o.id)
            extra = 0.0
            if sizes is not None and key in sizes:
                extra = P.size_factor * max(sizes[key][0], sizes[key][1])
            by_label[o.label].append((key, np.asarray(o.position, dtype=float), P.match_radius_m + extra))
    out: list[TrueKey | None] = []
    for m in objects:
        cands = by_label.get(str(m["label"]), [])
        p = np.asarray(m["position"], dtype=float)
        best, best_d = None, math.inf
        for key, q, radius in cands:
            d = float(np.linalg.norm(p - q))
            if d <= radius and d < best_d:
                best, best_d = key, d
        out.append(best)
    return out


def score_map(
    smap_or_doc: Any,
    truth: Sequence[LabelledPlace],
    *,
    params: MatchParams | None = None,
    sizes: Mapping[TrueKey, tuple[float, float, float]] | None = None,
    seed: int | None = None,
) -> ApartmentScores:
    """Score a map (a SemanticMap or its JSON document) against the true rooms."""
    doc = _doc(smap_or_doc)
    objects = list(doc.get("objects", []))
    groups = {g["id"]: g for g in doc.get("groups", [])}
    places = {p["id"]: p for p in doc.get("places", [])}
    place_of_group = {gid: p["id"] for p in places.values() for gid in p.get("groups", [])}
    true_obj = {(pl.place_id, o.id): o for pl in truth for o in pl.objects}
    matches = match_objects(objects, truth, params, sizes)
    room_places: dict[str, Counter[int]] = defaultdict(Counter)
    found: dict[str, set[ObjectId]] = defaultdict(set)
    concept_ok = concept_n = 0
    for m, key in zip(objects, matches, strict=True):
        if key is None:
            continue
        g = groups.get(m.get("group"))
        pid = place_of_group.get(m.get("group")) if g is not None else None
        if pid is not None:
            room_places[key[0]][pid] += 1
        found[key[0]].add(key[1])
        if g is not None and g.get("outcome") == "classified":
            concept_n += 1
            concept_ok += int(g.get("concept") is not None and g.get("concept") == true_obj[key].concept)
    rooms = []
    place_rooms: dict[int, list[str]] = defaultdict(list)
    leaked = 0
    for pl in truth:
        counts = room_places.get(pl.place_id, Counter())
        pid = min(counts, key=lambda p: (-counts[p], p)) if counts else None
        leaked += sum(counts.values()) - (counts[pid] if pid is not None else 0)
        place = places.get(pid) if pid is not None else None
        true_groups = {o.group: o.concept for o in pl.objects if o.group is not None and o.concept is not None}
        map_groups = Counter(
            groups[gid]["concept"] for gid in (place.get("groups", []) if place else [])
            if gid in groups and groups[gid].get("outcome") == "classified" and groups[gid].get("concept")
        )
        rooms.append(RoomScore(
            pl.place_id, pl.place_type, pid, place.get("type") if place else None,
            place.get("outcome") if place else None, len(pl.objects), sum(counts.values()), len(found[pl.place_id]),
            dict(sorted(Counter(true_groups.values()).items())), dict(sorted(map_groups.items())),
        ))  # fmt: skip
        if pid is not None:
            place_rooms[pid].append(pl.place_id)
    fused = tuple((a, b) for names in place_rooms.values() for i, a in enumerate(names) for b in names[i + 1:])
    n_matched = sum(k is not None for k in matches)
    return ApartmentScores(seed, tuple(rooms), fused, concept_ok, concept_n, len(objects), n_matched, leaked,
                           len(places))


# ------------------------------------------------------------------------------------------- runs
DEFAULT_REPLAY: dict[str, Any] = {"label_map": "vocabulary", "min_score": 0.6}


def replay_run(bag: str | Path, *, models: Any = None, map_params: Any = None, stats: Any = None,
               progress: bool = False, **replay_options: Any) -> Any:
    """Replay a simulated bag into a SemanticMap through ``semantic_map.ros.replay``, with the options of
    ``DEFAULT_REPLAY`` (the vocabulary label map; the operating point ``min_score`` 0.6, above most of the
    detector's false positives, which score 0.3-0.7, see SensorParams) unless ``replay_options`` override
    them; ``map_params`` (``MapParams``) for the map, ``stats`` (a ``ReplayStats``) to fill."""
    from ...mapping import SemanticMap
    from ...ros import replay

    opts = {**DEFAULT_REPLAY, **replay_options}
    smap = SemanticMap(models, unknown="count", params=map_params)
    return replay(bag, smap=smap, stats=stats, progress=progress, **opts)


def evaluate_apartment(
    seed: int,
    *,
    settings: Any = None,
    frames: int | None = None,
    models: Any = None,
    map_params: Any = None,
    match: MatchParams | None = None,
    work_dir: str | Path | None = None,
    progress: bool = False,
) -> ApartmentScores:
    """Simulate the apartment of ``seed``, replay its bag through ``semantic_map.ros.replay`` and score it.

    ``settings``: a :class:`~semantic_map.sim.apartment.simulate.SimulationSettings`; ``models``: the map's
    model bundle, file or shipped name (None: the shipped one of the apartment's kind, ``office_kitchen`` or
    ``home``); ``work_dir``: keep the bag there (else a temporary folder).
    """
    from .simulate import simulate_apartment

    with tempfile.TemporaryDirectory(prefix="apartment_eval_") as tmp:
        folder = Path(work_dir) if work_dir is not None else Path(tmp)
        bag = folder / f"apartment_{seed}.mcap"
        run = simulate_apartment(seed, bag, frames=frames, settings=settings, progress=progress)
        if models is None and run.apartment.params.kind.value == "home":
            models = "home"
        smap = replay_run(bag, models=models, map_params=map_params)
        sizes: dict[TrueKey, tuple[float, float, float]] = {(o.room, o.id): o.size_m for o in run.apartment.objects}
        truth = [r.place for r in run.apartment.rooms]
        return score_map(smap, truth, params=match, sizes=sizes, seed=seed)


# ------------------------------------------------------------------------------------------- fleets
def rooms_by_type(scores: Sequence[ApartmentScores]) -> dict[str, dict[str, Any]]:
    """True room type -> rooms, rooms typed right and the rate, over all apartments (types sorted)."""
    n: Counter[str] = Counter()
    ok: Counter[str] = Counter()
    for s in scores:
        for r in s.rooms:
            n[r.true_type] += 1
            ok[r.true_type] += r.correct
    return {t: {"rooms": n[t], "rooms_correct": ok[t], "room_rate": ok[t] / n[t]} for t in sorted(n)}


def fleet_totals(scores: Sequence[ApartmentScores]) -> dict[str, Any]:
    """Rooms typed right (in all, and per true type), fused apartments and group-concept correctness summed
    over apartments."""
    rooms = sum(len(s.rooms) for s in scores)
    right = sum(s.rooms_correct for s in scores)
    c_ok = sum(s.concept_correct for s in scores)
    c_n = sum(s.concept_total for s in scores)
    return {
        "apartments": len(scores), "rooms": rooms, "rooms_correct": right,
        "room_rate": right / rooms if rooms else math.nan,
        "fused_apartments": sum(s.fused for s in scores), "fused_pairs": sum(len(s.fused_pairs) for s in scores),
        "concept_correct": c_ok, "concept_total": c_n, "concept_rate": c_ok / c_n if c_n else math.nan,
        "by_type": rooms_by_type(scores),
    }  # fmt: skip


def format_fleet(scores: Sequence[ApartmentScores]) -> str:
    """One row per apartment and the totals (the acceptance table)."""
    head = (f"{'seed':>6}  {'rooms right':>11}  {'fused':>5}  {'concepts right (classified groups)':>36}  "
            f"{'map objects':>11}")
    lines = [head, "-" * len(head)]
    for s in scores:
        rate = "" if math.isnan(s.concept_rate) else f" ({100 * s.concept_rate:5.1f} %)"
        lines.append(f"{s.seed!s:>6}  {s.rooms_correct:>5}/{len(s.rooms):<5}  {len(s.fused_pairs):>5}  "
                     f"{f'{s.concept_correct}/{s.concept_total}{rate}':>36}  {s.map_objects:>11}")  # fmt: skip
    t = fleet_totals(scores)
    lines.append("-" * len(head))
    room_pct = "" if math.isnan(t["room_rate"]) else f" ({100 * t['room_rate']:.1f} %)"
    concept_pct = "" if math.isnan(t["concept_rate"]) else f" ({100 * t['concept_rate']:.1f} %)"
    lines.append(f"rooms typed right {t['rooms_correct']}/{t['rooms']}{room_pct}; apartments with fused rooms "
                 f"{t['fused_apartments']}/{t['apartments']}; group concepts correct "
                 f"{t['concept_correct']}/{t['concept_total']}{concept_pct}")  # fmt: skip
    if t["by_type"]:
        lines.append("rooms typed right per type: " + ", ".join(
            f"{k} {v['rooms_correct']}/{v['rooms']} ({100 * v['room_rate']:.1f} %)" for k, v in t["by_type"].items()))
    return "\n".join(lines)
