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


def test_make_builds_what_the_constructor_builds():
    b = Box3D.make((1.0, 2.0, 0.5), (0.3, 0.2, 0.1), (0.0, 0.0, -1.2, -1.6))
    assert b == Box3D((1.0, 2.0, 0.5), (0.3, 0.2, 0.1), (0.0, 0.0, -1.2, -1.6))
    assert b.quat_xyzw == Box3D((1.0, 2.0, 0.5), (0.3, 0.2, 0.1), (0.0, 0.0, -1.2, -1.6)).quat_xyzw
    d = Detection.make("mug", (1.0, 2.0, 0.5), 0.75, 3.0, b)
    assert d == Detection("mug", (1.0, 2.0, 0.5), 0.75, 3.0, box=b) and d.covariance_m2 is None
    with pytest.raises(AttributeError):
        d.label = "cup"  # type: ignore[misc]
    # values that are not plain floats take the constructor's path: converted the same way
    assert Detection.make("mug", [1, 2, 3], 1, 2, None) == Detection("mug", (1.0, 2.0, 3.0), 1.0, 2.0)
    assert Box3D.make([0, 0, 0], [1, 1, 1], (0, 0, 0, 2)) == Box3D((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("mug", (math.nan, 0.0, 0.0), 0.9, 3.0, None), "position must be finite"),
        (("mug", (0.0, 0.0, 0.0), 1.5, 3.0, None), r"score must lie in \[0, 1\]"),
        (("mug", (0.0, 0.0, 0.0), 0.9, math.nan, None), "stamp must be finite"),
        (("", (0.0, 0.0, 0.0), 0.9, 3.0, None), "label must be a non-empty string"),
        (("mug", (0.0, 0.0, 0.0), 0.9, 3.0, "box"), "box must be a Box3D or None"),
    ],
)
def test_make_refuses_what_the_constructor_refuses(args, message):
    with pytest.raises(InputError, match=message):
        Detection.make(*args)


@pytest.mark.parametrize(
    ("center", "size", "quat", "message"),
    [
        ((math.nan, 0.0, 0.0), (0.3, 0.3, 0.3), (0.0, 0.0, 0.0, 1.0), "box center_xyz must be finite"),
        ((0.0, 0.0, 0.0), (0.3, 0.0, 0.3), (0.0, 0.0, 0.0, 1.0), "edge lengths > 0"),
        ((0.0, 0.0, 0.0), (0.3, 0.3, 0.3), (0.0, 0.0, 0.0, 0.0), "non-zero norm"),
        ((0.0, 0.0, 0.0), (0.3, 0.3, 0.3), (0.0, math.nan, 0.0, 1.0), "non-zero norm"),
    ],
)
def test_box_make_refuses_what_the_constructor_refuses(center, size, quat, message):
    with pytest.raises(InputError, match=message):
        Box3D.make(center, size, quat)


def test_make_at_the_box_centre_still_checks_the_other_fields():
    b = Box3D.make((1.0, 2.0, 0.5), (0.3, 0.3, 0.3), (0.0, 0.0, 0.0, 1.0))
    d = Detection.make("mug", b.center_xyz, 0.5, 1.0, b)
    assert d.position is b.center_xyz and d == Detection("mug", (1.0, 2.0, 0.5), 0.5, 1.0, box=b)
    with pytest.raises(InputError, match=r"score must lie in \[0, 1\]"):
        Detection.make("mug", b.center_xyz, 1.5, 1.0, b)
    with pytest.raises(InputError, match="stamp must be finite"):
        Detection.make("mug", b.center_xyz, 0.5, math.inf, b)
