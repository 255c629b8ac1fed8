"""Stack splitting: an object on a flat top is split off; a cup's walls around its bottom are not."""

from __future__ import annotations

import numpy as np

from semantic_map.perception.stacks import StackSplit, split_stack


def _disc(r: float, z: float, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    a, s = rng.uniform(0, 2 * np.pi, n), r * np.sqrt(rng.uniform(0, 1, n))
    p = np.stack([s * np.cos(a), s * np.sin(a), np.full(n, z)], axis=1)
    return p, np.tile([0.0, 0.0, 1.0], (n, 1))


def _wall(r: float, z0: float, z1: float, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    a, z = rng.uniform(0, 2 * np.pi, n), rng.uniform(z0, z1, n)
    p = np.stack([r * np.cos(a), r * np.sin(a), z], axis=1)
    return p, np.stack([np.cos(a), np.sin(a), np.zeros(n)], axis=1)


def _sphere(r: float, centre: tuple[float, float, float], n: int, rng: np.random.Generator) -> tuple:  # type: ignore[type-arg]
    v = rng.standard_normal((n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    v = v[v[:, 2] > -0.3]  # the camera sees the upper part
    return np.asarray(centre) + r * v, v


def _join(*parts: tuple) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[type-arg]
    return np.concatenate([p for p, _ in parts]), np.concatenate([n for _, n in parts])


def test_a_ball_on_a_box_top_is_split_at_the_top() -> None:
    rng = np.random.default_rng(0)
    top = _disc(0.05, 0.06, 300, rng)  # the box's top at 6 cm
    sides = _wall(0.05, 0.0, 0.06, 300, rng)
    ball = _sphere(0.025, (0.0, 0.0, 0.086), 300, rng)
    cuts = split_stack(*_join(top, sides, ball))
    assert len(cuts) == 1 and 0.06 < cuts[0] < 0.075


def test_a_cup_and_a_box_alone_are_not_split() -> None:
    rng = np.random.default_rng(1)
    cup = _join(_disc(0.035, 0.012, 200, rng), _wall(0.04, 0.0, 0.1, 500, rng), _wall(0.034, 0.012, 0.1, 300, rng))
    assert split_stack(*cup) == []
    box = _join(_disc(0.05, 0.06, 300, rng), _wall(0.05, 0.0, 0.06, 300, rng))
    assert split_stack(*box) == []
    # the same ball on the box is not split when its bottom must clear more than the ball's height
    ball = _sphere(0.025, (0.0, 0.0, 0.086), 300, rng)
    assert split_stack(*_join(_disc(0.05, 0.06, 300, rng), ball), StackSplit(clearance_m=0.06)) == []
