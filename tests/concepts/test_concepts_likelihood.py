import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from semantic_map.concepts import DEFAULT_DELTA, DEFAULT_LAMBDA, likelihood, smoothed_ratio


def test_lambda_is_ln4_and_f_half_is_half():
    assert DEFAULT_LAMBDA == pytest.approx(math.log(4.0))
    assert float(likelihood(0.5)) == pytest.approx(0.5, abs=1e-15)


def test_f_one_is_three_quarters():
    assert float(likelihood(1.0)) == pytest.approx(0.75, abs=1e-15)


def test_f_zero_is_zero_and_saturates():
    assert float(likelihood(0.0)) == 0.0
    assert float(likelihood(50.0)) == pytest.approx(1.0)


def test_smoothed_ratio_formula():
    assert DEFAULT_DELTA == 0.001
    assert float(smoothed_ratio(3, 4, 0.001)) == pytest.approx(3.001 / 4.002)
    # an unseen type is unknown, not impossible
    assert float(smoothed_ratio(0, 10)) > 0.0


@given(st.floats(0, 20), st.floats(0, 20))
def test_f_monotone(a, b):
    lo, hi = sorted((a, b))
    assert likelihood(lo) <= likelihood(hi)


def test_multiple_occurrences_pass_one():
    # 12 tables in 8 exemplars: x > 1, f above 0.75
    x = smoothed_ratio(12, 8)
    assert x > 1.0
    assert likelihood(x) > 0.75
    assert np.all(likelihood(np.array([0.2, 0.5, 1.0])) < 1.0)
