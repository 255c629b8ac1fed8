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


def _visible(part: tuple, keep_y_below: float) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[type-arg]
    """The points of ``part`` an occluder leaves in view: those with y below ``keep_y_below``."""
    p, n = part
    seen = p[:, 1] < keep_y_below
    return p[seen], n[seen]


def _rim(r_in: float, r_out: float, z: float, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    a, s = rng.uniform(0, 2 * np.pi, n), np.sqrt(rng.uniform(r_in**2, r_out**2, n))
    return np.stack([s * np.cos(a), s * np.sin(a), np.full(n, z)], axis=1), np.tile([0.0, 0.0, 1.0], (n, 1))


def _hidden_dish(rng: np.random.Generator, keep_y_below: float = 0.03) -> list[tuple[np.ndarray, np.ndarray]]:
    """A dish 14 cm across and 2.4 cm tall (floor at 0.9 cm) with its far part (y > ``keep_y_below``) hidden:
    its rim is an arc around part of its floor."""
    whole = [
        _disc(0.062, 0.009, 900, rng),
        _wall(0.07, 0.0, 0.024, 500, rng),
        _wall(0.062, 0.009, 0.024, 300, rng),
        _rim(0.062, 0.07, 0.024, 200, rng),
    ]
    return [_visible(p, keep_y_below) for p in whole]


def test_a_cup_on_a_partly_hidden_dish_does_not_tear_the_dish_rim_off() -> None:
    # the dish's floor is a flat top with the cup over it, but the rim arc rises beside the floor: a cut by
    # height at the floor would carry the rim away with the cup
    rng = np.random.default_rng(2)
    cup = [_wall(0.03, 0.009, 0.08, 600, rng), _rim(0.024, 0.03, 0.08, 80, rng)]
    cup = [(p + np.array([0.0, -0.015, 0.0]), n) for p, n in cup]
    points, normals = _join(*_hidden_dish(rng), *cup)
    cuts = split_stack(points, normals)
    assert all(c > 0.024 for c in cuts), cuts  # the rim (top at 2.4 cm) stays below every cut
    # without the part rule the floor is taken for a top and the rim goes with the cup
    loose = StackSplit(part_gap_m=1.0)
    assert split_stack(points, normals, loose)[0] < 0.024


def test_a_post_between_two_lower_boxes_is_not_split() -> None:
    # the two box tops' hull spans the post, but the post's wall goes on down past them: it stands beside them
    rng = np.random.default_rng(3)
    left = _join(_disc(0.03, 0.05, 300, rng), _wall(0.03, 0.0, 0.05, 300, rng))
    right = _join(_disc(0.03, 0.05, 300, rng), _wall(0.03, 0.0, 0.05, 300, rng))
    left = (left[0] + np.array([0.0, -0.055, 0.0]), left[1])
    right = (right[0] + np.array([0.0, 0.055, 0.0]), right[1])
    post = _wall(0.025, 0.0, 0.15, 900, rng)
    post = (post[0][post[0][:, 0] < 0.0], post[1][post[0][:, 0] < 0.0])  # the side facing the camera
    points, normals = _join(left, right, post)
    assert split_stack(points, normals) == []
    assert split_stack(points, normals, StackSplit(max_walled_share=1.0)) != []


def test_a_ball_on_a_box_beside_a_partly_hidden_dish_is_still_split() -> None:
    rng = np.random.default_rng(4)
    box = _join(_disc(0.04, 0.06, 300, rng), _wall(0.04, 0.0, 0.06, 300, rng))
    box = (box[0] + np.array([0.0, -0.12, 0.0]), box[1])
    ball = _sphere(0.025, (0.0, -0.12, 0.086), 300, rng)
    cuts = split_stack(*_join(box, ball, *_hidden_dish(rng)))
    assert len(cuts) == 1 and 0.06 < cuts[0] < 0.075


def _box(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float, step: float,
         faces: str = "xXyYt") -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """A box's faces sampled on a grid of ``step``: x (x = x0, facing -x), X, y, Y and t (the top)."""
    out = []
    us, vs, zs = np.arange(x0, x1, step), np.arange(y0, y1, step), np.arange(z0, z1, step)
    for f in faces:
        if f == "t":
            g = np.stack(np.meshgrid(us, vs, [z1]), -1).reshape(-1, 3)
            out.append((g, np.tile([0.0, 0.0, 1.0], (len(g), 1))))
        elif f in "xX":
            x, s = (x0, -1.0) if f == "x" else (x1, 1.0)
            g = np.stack(np.meshgrid([x], vs, zs), -1).reshape(-1, 3)
            out.append((g, np.tile([s, 0.0, 0.0], (len(g), 1))))
        else:
            y, s = (y0, -1.0) if f == "y" else (y1, 1.0)
            g = np.stack(np.meshgrid(us, [y], zs), -1).reshape(-1, 3)
            out.append((g, np.tile([0.0, s, 0.0], (len(g), 1))))
    return _join(*out)


def _tilted(part: tuple, tilt_rad: float, toward: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[type-arg]
    """``part`` with its normals tilted by ``tilt_rad`` toward ``toward`` (x, y): a strip's normals, estimated
    from neighbourhoods that reach its walls, lean off the vertical."""
    p, _ = part
    t = np.array([toward[0], toward[1], 0.0]) / np.hypot(*toward)
    n = np.cos(tilt_rad) * np.array([0.0, 0.0, 1.0]) + np.sin(tilt_rad) * t
    return p, np.tile(n, (len(p), 1))


def _cup_on_a_hidden_box(step: float = 0.004) -> tuple[np.ndarray, np.ndarray]:
    """A box 8 x 8 x 6.5 cm seen from -x, -y: its -x and -y faces and, of its top, only strips 1.2 cm wide
    along its -x and -y edges (the rest hidden under a cup 9 x 9 x 12 cm standing on it, overhanging it at
    +x, +y), the strips' normals leaning 40 degrees toward the faces they border."""
    box = _box(0.0, 0.08, 0.0, 0.08, 0.0, 0.065, step, "xy")
    strip_x = _tilted(_box(0.0, 0.012, 0.012, 0.08, 0.0, 0.065, step, "t"), 0.7, (-1.0, 0.0))
    strip_y = _tilted(_box(0.0, 0.08, 0.0, 0.012, 0.0, 0.065, step, "t"), 0.7, (0.0, -1.0))
    cup = _box(0.012, 0.102, 0.012, 0.102, 0.065 + step, 0.185, step, "xyt")
    return _join(box, strip_x, strip_y, cup)


def test_a_cup_on_a_box_whose_top_shows_only_as_strips_is_split_at_the_ledge() -> None:
    points, normals = _cup_on_a_hidden_box()
    cuts = split_stack(points, normals)
    assert len(cuts) == 1 and 0.065 < cuts[0] < 0.075, cuts
    # without the ledge the strips' leaning normals make no top and the stack stays whole
    assert split_stack(points, normals, StackSplit(ledge_tilt_rad=None)) == []


def test_the_head_of_a_tool_beside_its_handle_is_not_a_stack() -> None:
    # a flat handle 2 cm tall with a head 8 cm wide and 5 cm tall beside it on the table: the handle's top is a
    # ledge beside the head and the head's walls rise from it, but they run on down past it to the table
    rng = np.random.default_rng(5)
    handle = _box(-0.12, 0.0, -0.015, 0.015, 0.0, 0.02, 0.004, "xyYt")
    head = _box(0.0, 0.08, -0.04, 0.04, 0.0, 0.05, 0.004, "xyYt")
    points, normals = _join(handle, head)
    points = points + rng.normal(0.0, 1e-4, points.shape)
    assert split_stack(points, normals) == []
    # the through rule refuses it by itself (the head's top is a broad one, much of it over no wall) ...
    assert split_stack(points, normals, StackSplit(max_walled_share=1.0)) == []
    # ... and without it, the head is cut off its handle
    assert split_stack(points, normals, StackSplit(max_walled_share=1.0, ledge_max_through_share=1.0)) != []


def test_a_dome_is_not_cut_into_rings() -> None:
    # a ball's upper half: every band of it leans less than a ledge's tilt, but the surface above flattens
    rng = np.random.default_rng(6)
    p, n = _sphere(0.045, (0.0, 0.0, 0.045), 1500, rng)
    assert split_stack(p, n) == []
    assert split_stack(p, n, StackSplit(ledge_min_wall_share=0.0)) != []
