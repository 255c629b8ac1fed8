"""Fresh test scenes and queries through the simulated world (the concept web's ``--seed`` evaluation)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...tabletop_data import Query, Scene
from .objects import ObjectSpec, build_catalogue
from .queries import scene_queries
from .scenes import CANONICAL_SCENES, SceneConfig, canonical_scene, random_scene

__all__ = ["canonical_scenes", "default_test_objects", "generate_scenes", "scene_seed"]


def default_test_objects(catalogue_seed: int = 0) -> tuple[ObjectSpec, ...]:
    """The 15 test objects of the catalogue built from ``catalogue_seed`` (the shipped dataset's: 0)."""
    return tuple(s for s in build_catalogue(catalogue_seed) if s.split == "test")


def scene_seed(seed: int, k: int) -> int:
    """The seed of scene ``k`` of a run seeded ``seed`` (a 32-bit draw of SeedSequence([seed, k]))."""
    return int(np.random.SeedSequence([seed, k]).generate_state(1)[0])


def generate_scenes(
    seed: int,
    n_scenes: int,
    *,
    objects: Sequence[ObjectSpec] | None = None,
    catalogue_seed: int = 0,
    min_objects: int = 3,
    max_objects: int = 6,
    queries_per_scene: int = 20,
    config: SceneConfig | None = None,
) -> tuple[tuple[Scene, ...], tuple[Query, ...]]:
    """``n_scenes`` random scenes of ``min_objects``–``max_objects`` objects and their queries.

    ``objects`` are the specs to draw from (default: the test objects of ``build_catalogue(catalogue_seed)``).
    Scene ``k`` is ``"scene_<seed>_<k>"``; same arguments, same scenes, bit for bit.
    """
    objs = tuple(objects) if objects is not None else default_test_objects(catalogue_seed)
    scenes: list[Scene] = []
    queries: list[Query] = []
    for k in range(n_scenes):
        s_seed = scene_seed(seed, k)
        scene = random_scene(f"scene_{seed}_{k:03d}", objs, s_seed, min_objects, max_objects, config)
        scenes.append(scene)
        queries += scene_queries(scene, queries_per_scene, np.random.default_rng([s_seed, 0x9E]))
    return tuple(scenes), tuple(queries)


def canonical_scenes(
    seed: int,
    *,
    objects: Sequence[ObjectSpec] | None = None,
    catalogue_seed: int = 0,
    queries_per_scene: int = 20,
    config: SceneConfig | None = None,
) -> tuple[tuple[Scene, ...], tuple[Query, ...]]:
    """The five canonical scenes (3, 3, 4, 5, 6 objects: 37 pairs) and their queries."""
    objs = tuple(objects) if objects is not None else default_test_objects(catalogue_seed)
    scenes: list[Scene] = []
    queries: list[Query] = []
    for k in range(len(CANONICAL_SCENES)):
        scene = canonical_scene(k, objs, seed, config)
        scenes.append(scene)
        queries += scene_queries(scene, queries_per_scene, np.random.default_rng([seed, 0xCA9E, k]))
    return tuple(scenes), tuple(queries)
