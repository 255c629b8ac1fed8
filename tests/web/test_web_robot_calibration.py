"""Robot-regime calibration percepts: which percepts teach the detectors, the file, the refit."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from percept_fixtures import perceived_scene

from semantic_map.errors import DataFormatError
from semantic_map.tabletop_data import FrozenMap, default_dataset_dir, load_tabletop_dataset
from semantic_map.web import TabletopWebModel
from semantic_map.web.robot_calibration import (
    CalibrationPercept,
    calibration_percepts,
    dump_calibration,
    load_calibration,
    refit_on_percepts,
)

DATA = default_dataset_dir()


def test_only_percepts_that_are_one_object_teach() -> None:
    s = perceived_scene()  # percept 0: box + ball merged; 1: the cup's larger part; 2: a fragment
    got = calibration_percepts([s])
    assert [p.noun for p in got] == ["cup"]
    assert calibration_percepts([s], min_share=0.95)[0].noun == "cup"  # percept 1 is all cup


def test_the_file_round_trips_and_bad_files_are_named(tmp_path: Path) -> None:
    p = CalibrationPercept("ball", FrozenMap({"hard|soft": "soft"}), np.linspace(0, 1, 91))
    path = tmp_path / "robot_calibration.json"
    path.write_text(json.dumps(dump_calibration([p], [5001])))
    (back,) = load_calibration(path)
    assert back.noun == "ball" and dict(back.adjectives) == {"hard|soft": "soft"}
    assert np.allclose(back.entity, p.entity)
    doc = dump_calibration([p], [5001])
    doc["percepts"][0]["noun"] = "spoon"
    path.write_text(json.dumps(doc))
    with pytest.raises(DataFormatError, match="unknown noun 'spoon'"):
        load_calibration(path)


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")
def test_refit_teaches_the_nouns_what_the_percepts_show() -> None:
    ds = load_tabletop_dataset(DATA)
    model = TabletopWebModel.from_dataset(ds)
    scene, box = next(
        (s, o)
        for s in ds.scenes
        for o in s.objects
        if o.noun == "box" and model.interpret(s, use_web=False).object(o.id).noun == "box"
    )
    before = model.interpret(scene, use_web=False).object(box.id)
    # a dozen percepts that look exactly like this box but are cylinders
    fake = [CalibrationPercept("cylinder", box.adjectives, np.asarray(box.entity)) for _ in range(12)]
    refit_on_percepts(model, ds.objects, fake)
    assert model.n_calibration_percepts_ == 12
    after = model.interpret(scene, use_web=False).object(box.id)
    assert after.noun != "box"
    assert after.noun_beliefs["cylinder"] > before.noun_beliefs["cylinder"] + 0.1
