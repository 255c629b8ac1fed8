"""Robot-regime calibration percepts: which percepts teach the detectors, the file, the refit."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from percept_fixtures import perceived_scene

from semantic_map.errors import DataFormatError, InputError
from semantic_map.tabletop_data import FrozenMap, default_dataset_dir, load_tabletop_dataset
from semantic_map.web import TabletopWebModel
from semantic_map.web.clique_weight import CLIQUE_WEIGHT_MAX
from semantic_map.web.robot_calibration import (
    CalibrationPercept,
    calibration_percepts,
    dump_calibration,
    held_out_readings,
    load_calibration,
    refit_on_percepts,
)

DATA = default_dataset_dir()


def test_only_percepts_that_are_one_object_teach() -> None:
    s = perceived_scene()  # percept 0: box + ball merged; 1: the cup's larger part; 2: a fragment
    got = calibration_percepts([s])
    assert [p.noun for p in got] == ["cup"]
    assert got[0].object_id == 12  # the object it shows, for the temperatures' folds
    assert calibration_percepts([s], min_share=0.95)[0].noun == "cup"  # percept 1 is all cup


def test_the_file_round_trips_and_bad_files_are_named(tmp_path: Path) -> None:
    offset = np.array([-0.004, 0.001, 0.006])
    p = CalibrationPercept("ball", FrozenMap({"hard|soft": "soft"}), np.linspace(0, 1, 91), 7, offset)
    path = tmp_path / "robot_calibration.json"
    path.write_text(json.dumps(dump_calibration([p], [5001])))
    (back,) = load_calibration(path)
    assert back.noun == "ball" and dict(back.adjectives) == {"hard|soft": "soft"} and back.object_id == 7
    assert np.allclose(back.entity, p.entity) and np.allclose(back.centre_offset_m, offset)
    # a format /2 file (no centre offsets) is still read; its percepts carry no offset
    old = dump_calibration([p], [5001])
    old["format"] = "semantic_map.tabletop_robot_calibration/2"
    del old["percepts"][0]["centre_offset"]
    path.write_text(json.dumps(old))
    assert load_calibration(path)[0].centre_offset_m is None and load_calibration(path)[0].object_id == 7
    # a format /1 file (no object ids) is still read; its percepts carry no object
    del old["percepts"][0]["object"]
    old["format"] = "semantic_map.tabletop_robot_calibration/1"
    path.write_text(json.dumps(old))
    assert load_calibration(path)[0].object_id is None
    # format /3 needs the object and the offset
    for field in ("object", "centre_offset"):
        doc = dump_calibration([p], [5001])
        del doc["percepts"][0][field]
        path.write_text(json.dumps(doc))
        with pytest.raises(DataFormatError, match=r"percepts\[0\].*expected noun, adjectives, object, centre_offset"):
            load_calibration(path)
    doc = dump_calibration([p], [5001])
    doc["percepts"][0]["centre_offset"] = [0.0, 0.0]
    path.write_text(json.dumps(doc))
    with pytest.raises(DataFormatError, match=r"centre_offset.*3 finite numbers"):
        load_calibration(path)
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


def _box_lookalikes(ds: object, n_objects: int, with_ids: bool = True) -> list[CalibrationPercept]:
    """Percepts of ``n_objects`` made-up objects, each seen 6 times exactly like one training box but
    labelled a cylinder."""
    boxes = [o for o in ds.objects if o.split == "train" and o.noun == "box"][:n_objects]  # type: ignore[attr-defined]
    return [
        CalibrationPercept("cylinder", b.adjectives, np.asarray(b.entity), 1000 + k if with_ids else None)
        for k, b in enumerate(boxes)
        for _ in range(6)
    ]


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")
def test_temperatures_are_fitted_on_objects_left_out() -> None:
    ds = load_tabletop_dataset(DATA)
    model = TabletopWebModel.from_dataset(ds)
    fake = _box_lookalikes(ds, 10)
    refit_on_percepts(model, ds.objects, fake)
    temps = model.calibration_temperatures_
    assert set(temps) == {"nouns", "hard|soft", "noisy|silent", "tall|short", "thin|thick", "round|edgy"}
    assert all(t > 0 for t in temps.values())
    # held out by object, a look-alike of a box is read as a box, confidently and wrongly: the noun temperature
    # softens (had the fold kept the object's other five views, the classifier would have learned it: T <= 1)
    assert temps["nouns"] > 1.5
    assert np.allclose(model.detectors.nouns_.temperatures_, [temps["nouns"]])
    # the readings they are fitted on: percept order, the truth alongside, each look-alike read as the box it looks
    # like (its object's other views were held out with it)
    r = held_out_readings(model, [o for o in ds.objects if o.split == "train"], fake)
    assert r is not None and r.nouns.shape == (len(fake), 6) and r.adjectives.shape == (len(fake), 10)
    assert (r.noun_labels == model.detectors.vocabulary.nouns.index("cylinder")).all()
    assert np.allclose(np.exp(r.nouns).sum(axis=1), 1.0)
    assert (r.nouns.argmax(axis=1) == model.detectors.vocabulary.nouns.index("box")).mean() > 0.9
    # the noun-adjective clique weight is fitted on the same readings and set on the web's MRF
    w = model.calibration_clique_weight_
    assert w is not None and 0.0 <= w <= CLIQUE_WEIGHT_MAX and model.mrf.noun_adjective_weight == w
    # the same inputs give the same temperatures and weight
    again = refit_on_percepts(TabletopWebModel.from_dataset(ds), ds.objects, fake)
    assert again.calibration_temperatures_ == temps and again.calibration_clique_weight_ == w
    unweighted = refit_on_percepts(TabletopWebModel.from_dataset(ds), ds.objects, fake, fit_clique_weight=False)
    assert unweighted.calibration_clique_weight_ is None and unweighted.mrf.noun_adjective_weight == 1.0


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")
def test_no_temperatures_without_object_ids_or_when_asked_for_none() -> None:
    ds = load_tabletop_dataset(DATA)
    cases = ((_box_lookalikes(ds, 10, with_ids=False), 5), (_box_lookalikes(ds, 10), 0), (_box_lookalikes(ds, 3), 5))
    for fake, folds in cases:
        model = refit_on_percepts(TabletopWebModel.from_dataset(ds), ds.objects, fake, temperature_folds=folds)
        assert model.calibration_temperatures_ == {}
        assert np.allclose(model.detectors.nouns_.temperatures_, 1.0)
        assert model.calibration_clique_weight_ is None and model.mrf.noun_adjective_weight == 1.0


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")
def test_temperatures_pool_the_readings_of_shuffled_fold_assignments() -> None:
    from semantic_map.web.logistic_detector import fit_temperature

    ds = load_tabletop_dataset(DATA)
    train = [o for o in ds.objects if o.split == "train"]
    fake = _box_lookalikes(ds, 10)
    model = refit_on_percepts(TabletopWebModel.from_dataset(ds), ds.objects, fake, temperature_repeats=2)
    runs = [held_out_readings(model, train, fake, shuffle_seed=seed) for seed in (0, 1)]
    assert all(r is not None for r in runs)
    # another assignment of the objects to the folds holds other objects out together
    assert not np.array_equal(runs[0].nouns, runs[1].nouns)  # type: ignore[union-attr]
    nouns = np.concatenate([r.nouns for r in runs])  # type: ignore[union-attr]
    labels = np.concatenate([r.noun_labels for r in runs])  # type: ignore[union-attr]
    assert model.calibration_temperatures_["nouns"] == pytest.approx(fit_temperature(nouns, labels), rel=1e-9)
    with pytest.raises(InputError, match="temperature repeats must be >= 1, got 0"):
        refit_on_percepts(TabletopWebModel.from_dataset(ds), ds.objects, fake, temperature_repeats=0)


@pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")
def test_a_fold_leaves_out_the_training_records_of_its_objects(monkeypatch: pytest.MonkeyPatch) -> None:
    from semantic_map.web.logistic_detector import LogisticDetector

    ds = load_tabletop_dataset(DATA)
    train = list(ds.split("train"))
    model = TabletopWebModel.from_dataset(ds)
    shown = train[:10]  # percepts of training objects: three views each, named by the object's id and noun
    fake = [
        CalibrationPercept(o.noun, o.adjectives, np.asarray(o.entity) + 1e-3 * (j + 1), o.id)
        for o in shown
        for j in range(3)
    ]
    # one more object whose id is a training object's but whose noun is not: another catalogue, no record left out
    other = next(o for o in train[10:] if o.noun != "ball")
    fake += [CalibrationPercept("ball", other.adjectives, np.asarray(other.entity), other.id) for _ in range(3)]
    sizes: list[int] = []
    fit = LogisticDetector.fit

    def spy(self: LogisticDetector, x: np.ndarray, *args: object, **kwargs: object) -> LogisticDetector:
        sizes.append(len(x))
        return fit(self, x, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(LogisticDetector, "fit", spy)
    assert held_out_readings(model, train, fake) is not None
    assert len(sizes) == 10  # 5 folds, nouns and adjectives
    # each fold holds out its objects' percepts and, for the ten shown objects, their training records: over the
    # folds every shown object is out once, with 3 percepts and its record; the eleventh with its 3 percepts only
    per_family = sizes[:5]
    assert sum(per_family) == 5 * (len(train) + len(fake)) - 10 * 4 - 3
