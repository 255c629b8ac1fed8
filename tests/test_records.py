import math

import pytest

from semantic_map import Detection, InputError, Outcome
from semantic_map.records import Group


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
