"""The apartment demo: simulate, replay, write the map, the figure and the marker bag, tabulate the rooms.

``run_apartment_demo(out_dir)`` writes into ``out_dir``:

- ``apartment.mcap``: the recorded run (Detection3DArray, TF, see :mod:`.record`);
- ``apartment_truth.json``: the true rooms as place files (a list, with each room's polygon);
- ``apartment_map.json``: the replayed map (``semantic_map.map/2`` with the trajectory);
- ``apartment_map.png``: top-down figure (places, groups with their concepts, objects, doors, the path);
- ``apartment_markers.mcap``: the map as a MarkerArray bag for Foxglove / RViz;

and returns a text table: each true room beside the place the map made of it (true type, classified
type, the groups' concepts) and the scores of :mod:`.evaluate`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from ...atomic import atomic_write_text
from .evaluate import ApartmentScores, TrueKey, replay_run, score_map

__all__ = ["DEMO_SEED", "format_scores", "run_apartment_demo"]

DEMO_SEED = 7


def _concepts(counts: dict[str, int]) -> str:
    return ", ".join(f"{c} x{n}" if n > 1 else c for c, n in counts.items()) or "-"


def format_scores(scores: ApartmentScores) -> str:
    """The room table and the summary lines of one apartment."""
    head = f"{'room':<11} {'true type':<9} {'place':>5}  {'classified':<14} groups (classified concepts of the place)"
    lines = [head, "-" * len(head)]
    for r in scores.rooms:
        mark = "ok" if r.correct else "WRONG"
        cls = r.classified_type or (r.outcome or "no place")
        place = "-" if r.place is None else str(r.place)
        lines.append(f"{r.room:<11} {r.true_type:<9} {place:>5}  {cls:<9} {mark:<4} {_concepts(r.map_concepts)}")
        lines.append(f"{'':<11} {'':<9} {'':>5}  {'(truth)':<14} {_concepts(r.true_concepts)}")
    rate = scores.concept_rate
    lines += [
        "",
        f"rooms typed right: {scores.rooms_correct}/{len(scores.rooms)}; rooms fused into one place: "
        + (", ".join(f"{a}+{b}" for a, b in scores.fused_pairs) or "none"),
        f"group concepts correct for objects in classified groups: {scores.concept_correct}/{scores.concept_total}"
        + ("" if math.isnan(rate) else f" ({100 * rate:.1f} %)"),
        f"map: {scores.map_objects} objects ({scores.matched_objects} matched to true objects), {scores.places} places",
    ]
    return "\n".join(lines)


def run_apartment_demo(out_dir: Path, seed: int = DEMO_SEED, frames: int | None = None, *, models: object = None,
                       progress: bool = True) -> str:  # fmt: skip
    """Simulate the apartment of ``seed`` into ``out_dir``, replay it, write the outputs (module docstring)
    and return the room table. ``frames``: render that many frames over the whole path (default: 4 Hz)."""
    from ...ros import ReplayStats, format_summary, map_document
    from ...ros.markers import write_marker_bag
    from ...viz.topdown import write_topdown_png
    from .simulate import simulate_apartment

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    bag = out / "apartment.mcap"
    run = simulate_apartment(seed, bag, truth=out / "apartment_truth.json", frames=frames, progress=progress)
    stats = ReplayStats()
    smap = replay_run(bag, models=models, stats=stats, progress=progress)
    doc = map_document(smap, stats)
    atomic_write_text(out / "apartment_map.json", json.dumps(doc, indent=1) + "\n")
    write_topdown_png(doc, out / "apartment_map.png", title=f"apartment seed {seed}: replayed semantic map")
    end_ns = round((smap.trajectory[-1][0] if smap.trajectory else 0.0) * 1e9)
    write_marker_bag(out / "apartment_markers.mcap", doc, end_ns)
    sizes: dict[TrueKey, tuple[float, float, float]] = {(o.room, o.id): o.size_m for o in run.apartment.objects}
    scores = score_map(doc, [r.place for r in run.apartment.rooms], sizes=sizes, seed=seed)
    rec = run.record
    header = [
        f"apartment seed {seed}: {len(run.apartment.rooms)} rooms, {len(run.apartment.objects)} objects, "
        f"{rec.frames} frames over {rec.duration_s:.0f} s of driving ({run.route.trajectory.length_m:.0f} m), "
        f"{rec.detections} detections",
        format_summary(stats),
        "",
    ]
    footer = ["", f"outputs in {out}: apartment.mcap, apartment_truth.json, apartment_map.json, apartment_map.png, "
              "apartment_markers.mcap"]  # fmt: skip
    return "\n".join(header) + format_scores(scores) + "\n" + "\n".join(footer)
