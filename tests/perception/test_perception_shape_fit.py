"""The shape cuts' shared pieces: the voters of one circle agree on its centre at its radius."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.perception.shape_fit import lean_tolerance_deg, vote_peaks


def test_the_voters_of_a_circle_peak_at_its_centre_and_radius() -> None:
    a = np.linspace(-1.2, 1.2, 40)
    h = np.stack([np.cos(a), np.sin(a)], axis=1)  # outward normals of an arc
    xy = np.array([0.6, -0.1]) + 0.03 * h
    radii = np.arange(0.01, 0.0501, 0.002)
    peaks = vote_peaks(xy[None] - radii[:, None, None] * h[None], radii, 0.005, 3, 5)
    centre, radius = peaks[0]
    np.testing.assert_allclose(centre, [0.6, -0.1], atol=1e-9)
    assert radius == pytest.approx(0.03, abs=1e-9)


def test_bins_under_the_vote_floor_are_left_out_and_ties_go_to_the_lower_radius() -> None:
    votes = np.zeros((2, 4, 3))  # every voter agrees at both radii: a tie between the two bins
    peaks = vote_peaks(votes, np.array([0.02, 0.04]), 0.005, 5, 1)
    assert [r for _, r in peaks] == [0.02, 0.04]
    assert vote_peaks(votes, np.array([0.02, 0.04]), 0.005, 5, 5) == []


def test_further_places_go_to_bins_outside_the_spheres_taken() -> None:
    radii = np.array([0.02, 0.04])
    # a large shape's 30 voters spread over three neighbouring cells at each radius, a small shape's 8 far off
    big = np.repeat(np.array([[0.0, 0.0, 0.0], [0.006, 0.0, 0.0], [0.012, 0.0, 0.0]]), 10, axis=0)
    small = np.tile([0.2, 0.0, 0.0], (8, 1))
    votes = np.stack([np.concatenate([big, small])] * 2)  # (R, N, 3): the same centres at both radii
    first = vote_peaks(votes, radii, 0.005, 2, 5)
    assert all(np.linalg.norm(c) < 0.02 for c, _ in first)  # the best bins are all the large shape's
    more = vote_peaks(votes, radii, 0.005, 2, 5, places=3, min_separation_m=0.01)
    assert [np.round(c, 6).tolist() for c, _ in more[:2]] == [np.round(c, 6).tolist() for c, _ in first]
    extra = more[2:]
    assert len(extra) == 1 and np.allclose(extra[0][0], [0.2, 0.0, 0.0])  # within 4 cm of (0, 0, 0): skipped


def test_the_lean_allowance_is_half_the_arc_a_normal_patch_spans() -> None:
    # a 1 cm ball or wall under a 1.5 cm patch: the patch spans 1.5 rad of it, a normal may lean 0.75 rad
    assert lean_tolerance_deg(0.01, 25.0, 0.015) == pytest.approx(np.degrees(0.75))
    # a 3 cm one: 14.3 degrees, under the base tolerance, which holds
    assert lean_tolerance_deg(0.03, 25.0, 0.015) == 25.0
    assert lean_tolerance_deg(0.01, 25.0, 0.0) == 25.0  # no patch, no allowance
