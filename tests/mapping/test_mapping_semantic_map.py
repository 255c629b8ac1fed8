import itertools
import json
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mapping_models import FEATURES, bundle

from semantic_map.errors import DataFormatError, InputError, ModelError, UnknownLabelError
from semantic_map.mapping import FusionWeighting, MapParams, SemanticMap
from semantic_map.records import Detection

MODELS = bundle()
HERE = Path(__file__).resolve().parent


def test_unknown_label_error_names_the_label_and_nearest_names():
    smap = SemanticMap(MODELS)
    with pytest.raises(UnknownLabelError) as err:
        smap.add(Detection("moniter", (0.0, 0.0, 0.0)))
    msg = str(err.value)
    assert "'moniter'" in msg and "monitor" in msg and "unknown='count'" in msg
    assert err.value.suggestions[0] == "monitor"
    assert smap.objects == ()


def test_count_mode_and_label_map():
    smap = SemanticMap(MODELS, unknown="count", label_map={"tv": "monitor", "table": "desk"})
    assert smap.add(Detection("tv", (0.0, 0.0, 0.8))) == 0
    assert smap.add(Detection("table", (0.2, 0.0, 0.7))) == 1
    assert smap.add(Detection("toaster", (0.0, 0.0, 0.0))) is None
    assert smap.add(Detection("toaster", (1.0, 0.0, 0.0))) is None
    assert smap.add(Detection("cat", (1.0, 0.0, 0.0))) is None
    assert smap.unknown_labels == {"toaster": 2, "cat": 1}
    assert [o.label for o in smap.objects] == ["monitor", "desk"]
    with pytest.raises(InputError, match="'error' or 'count'"):
        SemanticMap(MODELS, unknown="ignore")


def test_records_are_current_at_every_moment():
    smap = SemanticMap(MODELS)
    smap.add(Detection("desk", (0.0, 0.0, 0.7), 0.8, 1.0))
    (g,) = smap.groups
    assert g.objects == (0,) and smap.objects[0].sightings == 1
    smap.add(Detection("desk", (0.2, 0.0, 0.7), 0.8, 2.0))
    (o,) = smap.objects
    assert o.sightings == 2 and o.position == pytest.approx((0.1, 0.0, 0.7)) and o.last_stamp == 2.0
    assert smap.groups[0].centroid == pytest.approx((0.1, 0.0, 0.7))
    smap.add(Detection("monitor", (0.3, 0.0, 0.9)))
    assert smap.groups[0].objects == (0, 1) and smap.objects[1].group == smap.groups[0].id
    d = MODELS.concepts.decide(MODELS.concepts.counts(["desk", "monitor"]))
    assert smap.groups[0].outcome is d.outcome and smap.groups[0].concept == d.label


def test_bad_poses_and_models():
    smap = SemanticMap(MODELS)
    with pytest.raises(InputError, match="finite"):
        smap.add_pose(0.0, (float("nan"), 0.0, 0.0))
    with pytest.raises(InputError, match="three numbers"):
        smap.add_pose(0.0, (1.0, 2.0))
    with pytest.raises(InputError, match="models must be"):
        SemanticMap(models=42)  # type: ignore[arg-type]
    with pytest.raises(InputError):
        Detection("desk", (float("inf"), 0.0, 0.0))


def test_shipped_models_load_by_default():
    try:
        smap = SemanticMap()
    except ModelError as exc:
        pytest.skip(f"no shipped model file yet: {exc}")
    assert smap.add(Detection("monitor", (0.0, 0.0, 0.8))) == 0
    assert smap.models.variant == "constrained"


# ------------------------------------------------------------------------------ JSON
grid = st.integers(-16, 16).map(lambda v: v * 0.25)
event = st.one_of(
    st.tuples(
        st.just("det"),
        st.sampled_from([*FEATURES, "door", "toaster"]),
        st.tuples(grid, grid, st.sampled_from([0.0, 0.75])),
        st.sampled_from([0.0, 0.5, 0.9, 1.0]),
    ),
    st.tuples(st.just("pose"), grid, grid),
)
config = st.fixed_dictionaries(
    {
        "weighting": st.sampled_from(list(FusionWeighting)),
        "polygons": st.booleans(),
        "gate": st.sampled_from([0.3, 0.6]),
    }
)


def build(cfg):
    params = MapParams(fusion_weighting=cfg["weighting"], fusion_gate_m=cfg["gate"], label_gate_m={"desk": 0.7})
    polygons = [[(-5.0, -5.0), (0.0, -5.0), (0.0, 5.0), (-5.0, 5.0)], [(0.0, -5.0), (5.0, -5.0), (5.0, 5.0)]]
    return SemanticMap(
        MODELS, params=params, unknown="count", label_map={"tv": "monitor"},
        room_polygons=polygons if cfg["polygons"] else None,
    )  # fmt: skip


def feed(smap, events, t0=0.0):
    t = t0
    for e in events:
        t += 0.5
        if e[0] == "det":
            cov = (0.01, 0.0, 0.0, 0.0, 0.02, 0.0, 0.0, 0.0, 0.01) if e[3] == 0.5 else None
            smap.add(Detection(e[1], e[2], e[3], t, cov))
        else:
            smap.add_pose(t, (e[1], e[2], 0.0))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(config, st.lists(event, max_size=50), st.lists(event, max_size=30))
def test_json_round_trip_is_lossless(cfg, first, second):
    smap = build(cfg)
    feed(smap, first)
    text = smap.to_json()
    back = SemanticMap.from_json(text, MODELS)
    assert back.to_json() == text
    assert back.objects == smap.objects and back.groups == smap.groups and back.places == smap.places
    assert back.trajectory == smap.trajectory and back.doors == smap.doors
    assert back.unknown_labels == smap.unknown_labels
    feed(smap, second, 100.0)
    feed(back, second, 100.0)
    assert back.to_json() == smap.to_json()


def test_json_has_the_map_shape():
    smap = build({"weighting": FusionWeighting.SCORE, "polygons": False, "gate": 0.4})
    feed(smap, [("det", "desk", (0.0, 0.0, 0.7), 0.9), ("det", "monitor", (0.2, 0.0, 0.9), 0.9), ("pose", 1.0, 1.0)])
    doc = json.loads(smap.to_json())
    assert doc["format"] == "semantic_map.map/2" and doc["frame"] == "map"
    assert set(doc["objects"][0]) >= {"id", "label", "position", "sightings", "group", "box"}
    assert set(doc["groups"][0]) >= {"id", "concept", "outcome", "posterior", "objects"}
    assert doc["groups"][0]["outcome"] in {"classified", "multiple", "not_classified"}
    assert set(doc["places"][0]) >= {"id", "type", "posterior", "groups"}
    assert doc["trajectory"] == [[1.5, 1.0, 1.0, 0.0]]


def test_save_and_load(tmp_path):
    smap = build({"weighting": FusionWeighting.UNIFORM, "polygons": True, "gate": 0.4})
    feed(smap, [("det", "chair", (1.0, 1.0, 0.4), 1.0), ("det", "chair", (1.1, 1.0, 0.4), 1.0)])
    path = tmp_path / "sub" / "map.json"
    smap.save(path)
    assert SemanticMap.load(path, MODELS).to_json() == path.read_text() == smap.to_json()


def _doc():
    smap = build({"weighting": FusionWeighting.SCORE, "polygons": False, "gate": 0.4})
    feed(smap, [("det", "desk", (0.0, 0.0, 0.7), 0.9), ("det", "door", (2.0, 0.0, 1.0), 0.9), ("pose", 0.0, 0.0)])
    return json.loads(smap.to_json())


def _mutations():
    def drop(path):
        def f(doc):
            *head, last = path
            node = doc
            for k in head:
                node = node[k]
            del node[last]

        return f

    def put(path, value):
        def f(doc):
            *head, last = path
            node = doc
            for k in head:
                node = node[k]
            node[last] = value

        return f

    return [
        (put(["format"], "semantic_map.map/0"), "format"),
        (drop(["objects", 0, "position"]), "objects[0].position"),
        (put(["objects", 0, "position"], [0.0, "x", 1.0]), "objects[0].position[1]"),
        (put(["objects", 0, "label"], "dsk"), "objects[0].label"),
        (put(["objects", 0, "sightings"], 0), "objects[0].sightings"),
        (drop(["state", "params"]), "state.params"),
        (put(["state", "params", "join_radius_m"], -1.0), "state.params"),
        (put(["groups", 0, "objects"], [5]), "groups[0].objects"),
        (drop(["doors", 0, "normal"]), "doors[0].normal"),
        (put(["trajectory"], [[0.0, 1.0]]), "trajectory[0]"),
        (drop(["state", "segmentation"]), "state.segmentation"),
        (put(["groups", 0, "place"], 7), "groups[0].place"),
        (put(["objects", 0, "id"], 3), "objects[0].id"),
        (put(["state", "unknown"], "ignore"), "state"),
    ]


@pytest.mark.parametrize(("mutate", "field"), _mutations())
def test_malformed_map_json_names_the_field(mutate, field):
    doc = _doc()
    mutate(doc)
    with pytest.raises(DataFormatError) as err:
        SemanticMap.from_json(json.dumps(doc), MODELS, source="m.json")
    assert err.value.field == field and err.value.path == "m.json"
    assert f"'{field}'" in str(err.value)


def test_not_json_and_wrong_vocabulary():
    with pytest.raises(DataFormatError, match="<document>"):
        SemanticMap.from_json("{not json", MODELS)
    doc = _doc()
    doc["state"]["models"]["vocabulary_digest"] = "other"
    with pytest.raises(ModelError, match="vocabulary other"):
        SemanticMap.from_json(json.dumps(doc), MODELS)


SCRIPT = """
import sys, hashlib
import numpy as np
sys.path.insert(0, {here!r})
from mapping_models import bundle, FEATURES
from semantic_map.mapping import SemanticMap
from semantic_map.records import Detection
rng = np.random.default_rng(5)
smap = SemanticMap(bundle(), unknown="count")
for k in range(400):
    label = FEATURES[int(rng.integers(len(FEATURES)))] if k % 50 else "door"
    smap.add(Detection(label, tuple(rng.uniform(-3, 3, 3)), float(rng.uniform(0.3, 1)), k * 0.1))
    if k % 7 == 0:
        smap.add_pose(k * 0.1, tuple(rng.uniform(-3, 3, 3)))
print(hashlib.sha256(smap.to_json().encode()).hexdigest())
"""


def test_same_detections_give_byte_identical_json_across_processes():
    script = SCRIPT.format(here=str(HERE))
    digests = set()
    for seed in ("1", "2"):
        out = subprocess.run(
            [sys.executable, "-c", script], capture_output=True, text=True, check=True,
            env={"PYTHONHASHSEED": seed, "PATH": "/usr/bin:/bin"},
        )  # fmt: skip
        digests.add(out.stdout.strip())
    assert len(digests) == 1


def test_same_detections_give_identical_json_in_process():
    texts = []
    for _ in range(2):
        smap = build({"weighting": FusionWeighting.SCORE, "polygons": False, "gate": 0.4})
        feed(smap, [("det", lab, (0.1 * k, 0.0, 0.5), 0.8) for k, lab in enumerate(FEATURES * 4)])
        texts.append(smap.to_json())
    assert texts[0] == texts[1]


def _door_walk_events():
    """Out of A by d1, back in by d3 (a new place), out by d1 again (the merge), with objects on the way."""
    events = [("det", "door", (1.0, 5.0, 1.0), 0.9), ("det", "door", (3.0, 5.0, 1.0), 0.9)]
    path = [(1.0, 2.0), (1.0, 6.0), (3.0, 6.0), (3.0, 3.0), (1.0, 3.0), (1.0, 6.0)]
    for (x0, y0), (x1, y1) in itertools.pairwise(path):
        for k in range(1, 21):
            events.append(("pose", x0 + (x1 - x0) * k / 20, y0 + (y1 - y0) * k / 20))
            if k % 5 == 0:
                events.append(("det", FEATURES[k % len(FEATURES)], (x1 + 0.3, y1 - 0.2, 0.7), 0.9))
    return events


def test_json_round_trip_in_the_middle_of_door_crossings_and_merges():
    events = _door_walk_events()
    whole = build({"weighting": FusionWeighting.SCORE, "polygons": False, "gate": 0.4})
    feed(whole, events)
    assert [(c.from_place, c.to_place) for c in whole.crossings] == [(0, 1), (1, 2), (0, 1)]  # 2 merged into 0
    for cut in range(5, len(events), 7):
        smap = build({"weighting": FusionWeighting.SCORE, "polygons": False, "gate": 0.4})
        feed(smap, events[:cut])
        text = smap.to_json()
        back = SemanticMap.from_json(text, MODELS)
        assert back.to_json() == text
        feed(back, events[cut:], t0=0.5 * cut)
        assert back.to_json() == whole.to_json(), cut
