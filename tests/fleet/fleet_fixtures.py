"""Helpers of the fleet tests: tiny walks written as bags, corrupt copies, and the sequential oracle
(``semantic-map replay`` run in this process, one bag after the other)."""

from __future__ import annotations

import contextlib
import io
import shutil
import time
from pathlib import Path

import psutil

from semantic_map.cli import main as cli_main
from semantic_map.sim.walk import Scene, SceneDoor, SceneObject, SceneRoom, WalkParams, write_walk_bag

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_BAGS = ROOT / "datasets" / "bags"
LABEL_MAP = "vocabulary"  # the example and tiny bags carry vocabulary names (ROS 2) and ids (ROS 1)


def small_scene() -> Scene:
    """A 4 x 4 m office (a work-space) beside a 4 x 4 m kitchen (a cooking- and a dining-space)."""
    rooms = (
        SceneRoom("office", "office", ((0, 0), (4, 0), (4, 4), (0, 4))),
        SceneRoom("kitchen", "kitchen", ((4, 0), (8, 0), (8, 4), (4, 4))),
    )
    spec = [
        ("desk", (1.0, 3.4, 0.375), (1.4, 0.7, 0.75), 0), ("monitor", (1.0, 3.5, 0.95), (0.5, 0.2, 0.4), 0),
        ("keyboard", (1.0, 3.2, 0.77), (0.44, 0.14, 0.03), 0), ("office_chair", (1.0, 2.7, 0.5), (0.6, 0.6, 1.0), 0),
        ("bookcase", (3.4, 3.7, 0.95), (0.9, 0.35, 1.9), 0),
        ("stove", (5.0, 3.6, 0.45), (0.6, 0.6, 0.9), 1), ("sink", (6.2, 3.6, 0.85), (0.6, 0.5, 0.2), 1),
        ("fridge", (7.5, 3.5, 0.9), (0.6, 0.6, 1.8), 1), ("dining_table", (6.5, 1.0, 0.37), (1.2, 0.8, 0.74), 1),
        ("chair", (6.0, 1.6, 0.43), (0.48, 0.5, 0.86), 1), ("chair", (7.0, 1.6, 0.43), (0.48, 0.5, 0.86), 1),
    ]  # fmt: skip
    objects = tuple(SceneObject(i, lb, p, s, r) for i, (lb, p, s, r) in enumerate(spec))
    return Scene(rooms, objects, (SceneDoor((4.0, 2.0, 1.0), (0, 1)),),
                 ((1.0, 1.2), (3.0, 1.5), (5.0, 2.0), (6.5, 2.4)), spin_at=(1, 3))  # fmt: skip


def write_small_bag(path: Path, seed: int) -> Path:
    """A short walk of :func:`small_scene` (form from the suffix); the seed changes the detector noise."""
    params = WalkParams(seed=seed, detection_hz=8.0, tf_hz=30.0, map_odom_hz=5.0, speed_mps=0.7, yaw_rate_rps=1.2)
    write_walk_bag(path, small_scene(), params, storage="sqlite3" if path.suffix == "" else "mcap")
    return path


def truncate_copy(src: Path, dst: Path, keep: float = 0.4) -> Path:
    """A copy of ``src`` cut off after ``keep`` of its bytes (a recording that was cut off)."""
    data = src.read_bytes()
    dst.write_bytes(data[: int(len(data) * keep)])
    return dst


def copy_bag(src: Path, dst: Path) -> Path:
    if src.is_dir():
        shutil.copytree(src, dst)
    else:
        shutil.copy(src, dst)
    return dst


def sequential_outputs(bag: Path, folder: Path, *, markers: bool = False) -> dict[str, bytes]:
    """What ``semantic-map replay BAG --out .. --png .. [--markers ..]`` writes, named as replay names its
    defaults, as name -> bytes."""
    stem = bag.stem if bag.is_file() else bag.name
    folder.mkdir(parents=True, exist_ok=True)
    names = {"--out": f"{stem}_map.json", "--png": f"{stem}_map.png"}
    if markers:
        names["--markers"] = f"{stem}_markers.mcap"
    argv = ["replay", str(bag), "--label-map", LABEL_MAP, "--quiet"]
    for flag, name in names.items():
        argv += [flag, str(folder / name)]
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli_main(argv) == 0
    return {name: (folder / name).read_bytes() for name in names.values()}


def folder_files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def _is_resource_tracker(p: psutil.Process) -> bool:
    """multiprocessing's resource tracker: one per process that ever spawned, ends with this process."""
    try:
        return any("multiprocessing.resource_tracker" in part for part in p.cmdline())
    except psutil.Error:
        return True


def live_children(timeout_s: float = 10.0) -> list[psutil.Process]:
    """Child processes of this process (but the resource tracker) still running after up to ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    while True:
        kids = []
        for p in psutil.Process().children(recursive=True):
            with contextlib.suppress(psutil.Error):
                if p.status() != psutil.STATUS_ZOMBIE and not _is_resource_tracker(p):
                    kids.append(p)
        if not kids or time.monotonic() > deadline:
            return kids
        time.sleep(0.1)
