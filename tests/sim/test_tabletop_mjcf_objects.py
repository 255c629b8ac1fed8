"""An object's MJCF geoms (semantic_map.sim.tabletop.mjcf_objects): names, cages and rattles."""

from __future__ import annotations

import re

import numpy as np

from semantic_map.sim.tabletop.mjcf_objects import (
    cage_box,
    cage_geoms,
    mjcf_floats,
    object_body_name,
    rattle_offsets,
    shape_geoms,
)
from semantic_map.sim.tabletop.objects import build_catalogue

CATALOGUE = build_catalogue(seed=3, objects_per_noun=4)


def test_every_geom_is_named_after_its_object_and_names_are_unique() -> None:
    for spec in CATALOGUE:
        geoms = shape_geoms(spec) + (cage_geoms(spec) if spec.rattles else [])
        names = [re.search(r'name="([^"]+)"', g).group(1) for g in geoms]  # type: ignore[union-attr]
        assert names and all(n.startswith(object_body_name(spec.id) + "_") for n in names)
        assert len(set(names)) == len(names)


def test_rattles_start_inside_their_cage() -> None:
    noisy = [s for s in CATALOGUE if s.rattles]
    assert noisy
    for spec in noisy:
        centre, half = (np.asarray(v) for v in cage_box(spec))
        offsets = np.asarray(rattle_offsets(spec))
        assert offsets.shape == (spec.rattles, 3)
        assert np.all(np.abs(offsets - centre) <= half + 1e-12)


def test_numbers_are_written_to_six_significant_digits() -> None:
    assert mjcf_floats(0.1234567, 2.0, -3e-7) == "0.123457 2 -3e-07"
