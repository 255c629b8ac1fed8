"""A pair's spatial vector read the other way (semantic_map.web.scene_evidence.reverse_spatial)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web.scene_evidence import reverse_spatial

VOC = load_tabletop_vocabulary()
FINITE = st.floats(-10, 10, allow_nan=False, width=64)


@settings(max_examples=50, deadline=None)
@given(arrays(np.float64, (3, VOC.spatial_length), elements=FINITE))
def test_reading_a_pair_back_is_the_pair(x: np.ndarray) -> None:
    np.testing.assert_array_equal(reverse_spatial(reverse_spatial(x)), x)


def test_offset_negated_and_visual_blocks_swapped() -> None:
    x = np.arange(VOC.spatial_length, dtype=np.float64)
    r = reverse_spatial(x)
    (r0, r1), (a0, a1), (b0, b1) = (VOC.spatial_blocks[k] for k in ("relative_xyz", "visual_first", "visual_second"))
    np.testing.assert_array_equal(r[r0:r1], -x[r0:r1])
    np.testing.assert_array_equal(r[a0:a1], x[b0:b1])
    np.testing.assert_array_equal(r[b0:b1], x[a0:a1])
    np.testing.assert_array_equal(x, np.arange(VOC.spatial_length))  # the input is left as it was
