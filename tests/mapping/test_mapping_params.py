import pickle

import pytest

from semantic_map.errors import InputError
from semantic_map.mapping import FusionWeighting, MapParams, MultipleEvidence


def test_defaults_are_the_documented_ones():
    p = MapParams()
    assert (p.fusion_gate_m, p.join_radius_m, p.vertical_weight, p.likely_threshold) == (0.4, 1.5, 1.0, 0.05)
    assert p.fusion_weighting is FusionWeighting.SCORE and p.multiple_evidence is MultipleEvidence.EACH
    assert p.door_labels == ("door",) and p.door_half_width_m == 0.45 and p.frame == "map"


def test_params_are_frozen_hashable_and_picklable():
    p = MapParams(label_gate_m={"dining_table": 0.9}, fusion_weighting="uniform")
    assert p.fusion_weighting is FusionWeighting.UNIFORM
    assert p.gate_m("dining_table") == 0.9 and p.gate_m("mug") == 0.4
    q = pickle.loads(pickle.dumps(p))
    assert q == p and hash(q) == hash(p)
    with pytest.raises(TypeError, match="read-only"):
        p.label_gate_m["mug"] = 1.0  # type: ignore[index]
    with pytest.raises(AttributeError):
        p.join_radius_m = 2.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"fusion_gate_m": 0.0}, "fusion_gate_m"),
        ({"join_radius_m": float("nan")}, "join_radius_m"),
        ({"label_gate_m": {"desk": -1.0}}, "label_gate_m"),
        ({"vertical_weight": -0.5}, "vertical_weight"),
        ({"likely_threshold": 1.5}, "likely_threshold"),
        ({"fusion_weighting": "median"}, "median"),
        ({"door_labels": "door"}, "door_labels"),
    ],
)
def test_bad_params_name_the_field(kwargs, message):
    with pytest.raises(InputError, match=message):
        MapParams(**kwargs)
