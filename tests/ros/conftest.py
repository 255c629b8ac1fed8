"""Session fixtures of the ROS tests: the tiny two-room walk written once in every form."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from ros_fixtures import tiny_scene, tiny_walk_params, toy_model_set

from semantic_map.sim.walk import WalkRecord, write_walk_bag


@pytest.fixture(scope="session")
def tiny_bags(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, Path], WalkRecord]:
    d = tmp_path_factory.mktemp("tiny_walk")
    scene, params = tiny_scene(), tiny_walk_params()
    paths = {"mcap": d / "walk.mcap", "ros1": d / "walk.bag", "sqlite3": d / "walk_sqlite3"}
    rec = None
    for form, p in paths.items():
        rec = write_walk_bag(p, scene, params, storage="sqlite3" if form == "sqlite3" else "mcap")
    db3 = next(paths["sqlite3"].glob("*.db3"))
    shutil.copy(db3, d / "bare.db3")
    paths["db3"] = d / "bare.db3"
    assert rec is not None
    return paths, rec


@pytest.fixture(scope="session")
def toy_models_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    p = tmp_path_factory.mktemp("models") / "toy_models.json"
    toy_model_set().save(p)
    return p
