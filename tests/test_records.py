import math

import pytest

from semantic_map import Detection, InputError, Outcome
from semantic_map.records import Box3D, Group


@pytest.mark.parametrize("bad", [(math.nan, 0, 0), (0, math.inf, 0), (0, 0, -math.inf)])
def test_non_finite_positions_are_rejected(bad):
    with pytest.raises(InputError, match="position must be finite"):
        Detection("mug", bad)


def test_bad_fields_name_the_value():
    with pytest.raises(InputError, match=r"three numbers"):
        Detection("mug", (1.0, 2.0))
    with pytest.raises(InputError, match=r"score must lie in \[0, 1\], got 1.5"):
        Detection("mug", (0, 0, 0), score=1.5)
    with pytest.raises(InputError, match="label must be a non-empty string"):
        Detection("", (0, 0, 0))
    with pytest.raises(InputError, match="covariance_m2 must be 9 finite numbers"):
        Detection("mug", (0, 0, 0), covariance_m2=(1.0,) * 4)


def test_records_are_frozen_and_normalised():
    d = Detection("mug", [1, 2, 3], score=1, stamp=2)
    assert d.position == (1.0, 2.0, 3.0) and isinstance(d.score, float)
    with pytest.raises(AttributeError):
        d.label = "cup"  # type: ignore[misc]
    g = Group(0, (1, 2), (0.0, 0.0, 0.0), None, Outcome.NOT_CLASSIFIED, posterior={"a": 1})
    with pytest.raises(TypeError):
        g.posterior["a"] = 0.5  # type: ignore[index]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"position": (math.nan, 0.0, 0.0)}, "position must be finite"),
        ({"position": (2.0e6, 0.0, 0.0)}, "position"),
        ({"score": math.nan}, "score must be finite"),
        ({"score": 1.5}, r"score must lie in \[0, 1\]"),
        ({"stamp": math.inf}, "stamp must be finite"),
        ({"label": ""}, "label must be a non-empty string"),
    ],
)
def test_all_float_fields_are_checked_too(kwargs, message):
    """Plain float fields (what a replay builds) take the same checks as any other."""
    fields = {"label": "mug", "position": (1.0, 2.0, 0.5), "score": 0.9, "stamp": 3.0, **kwargs}
    with pytest.raises(InputError, match=message):
        Detection(**fields)


@pytest.mark.parametrize(
    ("center", "size", "message"),
    [
        ((math.nan, 0.0, 0.0), (0.3, 0.3, 0.3), "box center_xyz must be finite"),
        ((0.0, 0.0, 0.0), (0.0, 0.3, 0.3), "edge lengths > 0"),
        ((0.0, 0.0, 0.0), (0.3, -0.3, 0.3), "edge lengths > 0"),
        ((0.0, 0.0, 0.0), (0.3, math.inf, 0.3), "box size_xyz_m must be finite"),
    ],
)
def test_all_float_boxes_are_checked_too(center, size, message):
    with pytest.raises(InputError, match=message):
        Box3D(center, size, (0.0, 0.0, 0.6, 0.8))


def test_all_float_box_quaternion_is_normalised_with_w_non_negative():
    b = Box3D((0.0, 0.0, 0.0), (0.3, 0.3, 0.3), (0.0, 0.0, -1.2, -1.6))
    assert b.quat_xyzw == pytest.approx((0.0, 0.0, 0.6, 0.8)) and b.quat_xyzw[3] > 0.0
