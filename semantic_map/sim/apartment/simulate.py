"""``simulate_apartment``: seed -> apartment -> exploration route -> rendered, detected, recorded bag.

```python
from semantic_map.sim.apartment import simulate_apartment
run = simulate_apartment(7, "run.mcap", truth="truth.json", frames=400)
smap = semantic_map.ros.replay("run.mcap", label_map="vocabulary")
```
"""

from __future__ import annotations

import logging
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from ...errors import InputError
from ...progress import Progress
from .floorplan import Apartment, check_seed, generate_apartment
from .params import ApartmentParams, CameraParams, DriveParams, RecordParams, SensorParams
from .path import Route, plan_route
from .truth import write_truth

if TYPE_CHECKING:
    from .record import RecordResult

__all__ = ["SimulationRun", "SimulationSettings", "simulate_apartment"]

log = logging.getLogger("semantic_map.sim.apartment")


@dataclass(frozen=True)
class SimulationSettings:
    """Every parameter record of a run (each field's defaults: see :mod:`.params`)."""

    apartment: ApartmentParams = field(default_factory=ApartmentParams)
    camera: CameraParams = field(default_factory=CameraParams)
    sensor: SensorParams = field(default_factory=SensorParams)
    drive: DriveParams = field(default_factory=DriveParams)
    record: RecordParams = field(default_factory=RecordParams)


@dataclass(frozen=True)
class SimulationRun:
    """A finished run: the world, the route, what was recorded, where the files went."""

    apartment: Apartment
    route: Route
    record: RecordResult
    bag: Path
    truth: tuple[Path, ...]


def _check_out(out: str | os.PathLike[str], what: str = "--out") -> Path:
    """``out`` as a Path once its folder exists and takes a file (InputError otherwise)."""
    p = Path(out)
    if p.is_dir() and p.suffix.lower() in (".mcap", ".db3", ".bag", ".json"):
        raise InputError(f"{what} {str(p)!r} is a folder; give a file path such as run.mcap")
    parent = p.parent
    probe_dir = parent
    while not probe_dir.exists() and probe_dir != probe_dir.parent:
        probe_dir = probe_dir.parent
    if not probe_dir.is_dir():
        raise InputError(f"cannot write {what} {str(p)!r}: {str(probe_dir)!r} is a file, not a folder")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".write_probe.", dir=parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"cannot write {what} {str(p)!r}: {exc.strerror or exc}; choose a path in a folder you "
                         "can write") from None
    return p


def simulate_apartment(
    seed: int,
    out: str | os.PathLike[str],
    *,
    truth: str | os.PathLike[str] | None = None,
    frames: int | None = None,
    settings: SimulationSettings | None = None,
    storage: str = "mcap",
    progress: bool = False,
) -> SimulationRun:
    """Simulate the apartment of ``seed`` and record the run into the bag ``out``.

    ``truth``: also write the ground-truth place files (a ``.json`` list file or a folder, see
    :mod:`.truth`). ``frames``: render exactly this many frames, spread evenly over the whole path
    (default: ``RecordParams.camera_hz``). ``progress``: a progress bar on stderr.
    """
    from .record import record_run  # imports mujoco

    seed = check_seed(seed)
    if frames is not None and (isinstance(frames, bool) or not isinstance(frames, int) or frames <= 0):
        raise InputError(f"frames must be a positive integer, got {frames!r}")
    S = settings or SimulationSettings()
    bag = _check_out(out)
    if truth is not None:
        t = Path(truth)
        _check_out(t if t.suffix.lower() == ".json" else t / "probe", "--truth")
    apartment = generate_apartment(seed, S.apartment)
    route = plan_route(apartment, S.drive)
    with Progress(None, f"simulate apartment {seed}", unit="frame", enabled=progress) as bar:
        def on_frame(k: int, total: int) -> None:
            bar.total = total
            bar.update(1)

        result = record_run(bag, apartment, route, camera=S.camera, sensor=S.sensor, drive=S.drive, record=S.record,
                            frames=frames, storage=storage, on_frame=on_frame)  # fmt: skip
    files = tuple(write_truth(apartment, truth)) if truth is not None else ()
    if result.robot_contacts:
        log.warning("seed %d: the robot touched the scene in %d contacts", seed, result.robot_contacts)
    if result.warnings:
        log.warning("seed %d: MuJoCo warnings %s", seed, result.warnings)
    return SimulationRun(apartment, route, result, bag, files)
