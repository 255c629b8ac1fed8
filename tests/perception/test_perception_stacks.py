"""Stack splitting: an object on a flat top is split off; a cup's walls around its bottom are not."""

from __future__ import annotations

import numpy as np

from semantic_map.perception.stacks import StackSplit, split_stack, stack_levels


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


def _ring(r_in: float, r_out: float, z: float, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    a, s = rng.uniform(0, 2 * np.pi, n), np.sqrt(rng.uniform(r_in**2, r_out**2, n))
    return np.stack([s * np.cos(a), s * np.sin(a), np.full(n, z)], axis=1), np.tile([0.0, 0.0, 1.0], (n, 1))


def test_a_plate_keeps_its_rim_when_a_ball_on_it_is_split_off() -> None:
    rng = np.random.default_rng(2)
    floor = _disc(0.05, 0.009, 600, rng)  # a plate's floor at 9 mm, its rim 8 mm wide up to 2.2 cm around it
    rim = _join(_wall(0.058, 0.009, 0.022, 150, rng), _ring(0.058, 0.066, 0.022, 20, rng))  # seen edge-on
    ball = _sphere(0.03, (0.0, 0.0, 0.04), 400, rng)
    points, normals = _join(floor, rim, ball)
    cuts = split_stack(points, normals)
    assert len(cuts) == 1 and cuts[0] < 0.022  # the height cut alone puts the rim's top with the ball
    level = stack_levels(points, normals)
    n_floor, n_rim = len(floor[0]), len(rim[0])
    assert (level[: n_floor + n_rim] == 0).all()  # floor and rim: the support
    ball_level = level[n_floor + n_rim :]
    assert (ball_level[ball[0][:, 2] > cuts[0] + 0.002] == 1).all()


def test_an_overhang_stays_with_the_object_on_the_support() -> None:
    rng = np.random.default_rng(3)
    top = _disc(0.03, 0.06, 300, rng)  # a narrow box's top at 6 cm, and a wider flat lid lying on it
    sides = _wall(0.03, 0.0, 0.06, 300, rng)
    lid = _join(_disc(0.038, 0.08, 1500, rng), _wall(0.038, 0.062, 0.08, 400, rng))  # sampled as densely as voxels
    points, normals = _join(top, sides, lid)
    (cut,) = split_stack(points, normals)
    level = stack_levels(points, normals)
    support = len(top[0]) + len(sides[0])
    above = points[support:, 2] > cut
    assert (level[support:][above] == 1).all()  # the lid's overhanging edge over the cut is the lid's
    assert (level[:support] == 0).all()
