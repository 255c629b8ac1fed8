"""The MuJoCo apartment (seed 001's mapping scenario): a robot explores offices and kitchens (or a home:
``ApartmentParams(kind=ApartmentKind.HOME)``) and records a bag.

```python
from semantic_map.sim.apartment import simulate_apartment, evaluate_apartment, run_apartment_demo
run = simulate_apartment(7, "run.mcap", truth="truth.json")      # world, route, rendered detections
scores = evaluate_apartment(7)                                      # simulate, replay, score
print(run_apartment_demo(Path("out/apartment")))                    # bag, map JSON, PNG, marker bag, table
```

Pipeline: :mod:`.floorplan` (seeded corridor + rooms furnished by :mod:`semantic_map.layout`) ->
:mod:`.mjcf` / :mod:`.world` (the MuJoCo model, objects tagged with their truth) -> :mod:`.occupancy` /
:mod:`.path` (a collision-free exploration route) -> :mod:`.camera` (depth + segmentation in one render)
-> :mod:`.sensing` (detections with noise, misses, confusions, false positives) -> :mod:`.record` (the bag,
through :mod:`semantic_map.ros.writer`) and :mod:`.truth` (place files); :mod:`.evaluate` scores a replay.
Importing this package does not import mujoco; the world, camera and recording modules do.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._lazy import attach
from .evaluate import ApartmentScores, MatchParams, RoomScore, evaluate_apartment, match_objects, replay_run, score_map
from .floorplan import CORRIDOR, Apartment, SimDoor, SimFixture, SimObject, SimRoom, generate_apartment
from .params import (
    HOME_ROOMS,
    ApartmentKind,
    ApartmentParams,
    CameraParams,
    DriveParams,
    RecordParams,
    SensorParams,
    small_apartment,
)
from .truth import read_truth, truth_places, write_truth

if TYPE_CHECKING:
    from .demo import DEMO_SEED, run_apartment_demo
    from .simulate import SimulationRun, SimulationSettings, simulate_apartment

__all__ = [
    "CORRIDOR",
    "DEMO_SEED",
    "HOME_ROOMS",
    "Apartment",
    "ApartmentKind",
    "ApartmentParams",
    "ApartmentScores",
    "CameraParams",
    "DriveParams",
    "MatchParams",
    "RecordParams",
    "RoomScore",
    "SensorParams",
    "SimDoor",
    "SimFixture",
    "SimObject",
    "SimRoom",
    "SimulationRun",
    "SimulationSettings",
    "evaluate_apartment",
    "generate_apartment",
    "match_objects",
    "read_truth",
    "replay_run",
    "run_apartment_demo",
    "score_map",
    "simulate_apartment",
    "small_apartment",
    "truth_places",
    "write_truth",
]

__getattr__, __dir__ = attach(__name__, __file__)  # the TYPE_CHECKING names, imported on first use
