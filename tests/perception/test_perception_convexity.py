"""Concave-boundary splitting: touching objects and a ball in a cup come apart, single objects stay whole.

The clouds are the surfaces a Kinect at the robot's head sees (points whose outward normal faces the camera),
with depth noise along the viewing ray (1.5 mm x depth², Kinect v1), voxel-downsampled and with normals
estimated as the pipeline does.
"""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.perception.convexity import ConvexSplit, split_concave
from semantic_map.perception.pointcloud import PerceptionConfig, estimate_normals, voxel_downsample

CAMERA = np.array([0.0, 0.0, 1.60])
TABLE_Z = 0.75
DENSITY = 1.5e6  # sampled points per m², about 5 per Kinect pixel at 1.2 m
PIXEL_RAD = np.radians(57.0) / 640  # the Kinect v1's angle per pixel

Surface = tuple[np.ndarray, np.ndarray]  # points, outward normals


def _box(cx: float, cy: float, lx: float, ly: float, h: float, z0: float = TABLE_Z) -> list[Surface]:
    out = []
    rng = np.random.default_rng(0)
    for axis, sign in ((0, 1), (0, -1), (1, 1), (1, -1), (2, 1)):
        if axis == 2:
            n = int(DENSITY * lx * ly)
            p = np.stack([rng.uniform(-lx / 2, lx / 2, n), rng.uniform(-ly / 2, ly / 2, n), np.full(n, h)], axis=1)
        else:
            span = ly if axis == 0 else lx
            n = int(DENSITY * span * h)
            t, z = rng.uniform(-span / 2, span / 2, n), rng.uniform(0, h, n)
            off = sign * (lx if axis == 0 else ly) / 2
            p = np.stack([np.full(n, off), t, z] if axis == 0 else [t, np.full(n, off), z], axis=1)
        normal = np.zeros(3)
        normal[axis] = sign
        out.append((p + np.array([cx, cy, z0]), np.tile(normal, (len(p), 1))))
    return out


def _disc(cx: float, cy: float, r: float, z: float, up: bool = True) -> Surface:
    rng = np.random.default_rng(1)
    n = int(DENSITY * np.pi * r * r)
    a, s = rng.uniform(0, 2 * np.pi, n), r * np.sqrt(rng.uniform(0, 1, n))
    p = np.stack([cx + s * np.cos(a), cy + s * np.sin(a), np.full(n, z)], axis=1)
    return p, np.tile([0.0, 0.0, 1.0 if up else -1.0], (n, 1))


def _tube(cx: float, cy: float, r: float, z0: float, z1: float, outward: bool = True) -> Surface:
    rng = np.random.default_rng(2)
    n = int(DENSITY * 2 * np.pi * r * (z1 - z0))
    a, z = rng.uniform(0, 2 * np.pi, n), rng.uniform(z0, z1, n)
    radial = np.stack([np.cos(a), np.sin(a), np.zeros(n)], axis=1)
    p = np.stack([cx + r * np.cos(a), cy + r * np.sin(a), z], axis=1)
    return p, radial if outward else -radial


def _ball(cx: float, cy: float, r: float, z_bottom: float) -> Surface:
    rng = np.random.default_rng(3)
    n = int(DENSITY * 4 * np.pi * r * r)
    v = rng.standard_normal((n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return np.array([cx, cy, z_bottom + r]) + r * v, v


def _cup(cx: float, cy: float, r: float, h: float, wall: float = 0.006, base: float = 0.012) -> list[Surface]:
    z0 = TABLE_Z
    return [
        _tube(cx, cy, r, z0, z0 + h),  # outer wall
        _tube(cx, cy, r - wall, z0 + base, z0 + h, outward=False),  # inner wall
        _disc(cx, cy, r - wall, z0 + base),  # floor
        _rim(cx, cy, r - wall, r, z0 + h),
    ]


def _rim(cx: float, cy: float, r_in: float, r_out: float, z: float) -> Surface:
    rng = np.random.default_rng(4)
    n = int(DENSITY * np.pi * (r_out**2 - r_in**2))
    a, s = rng.uniform(0, 2 * np.pi, n), np.sqrt(rng.uniform(r_in**2, r_out**2, n))
    return np.stack([cx + s * np.cos(a), cy + s * np.sin(a), np.full(n, z)], axis=1), np.tile([0.0, 0.0, 1.0], (n, 1))


# a tool lying on the table: a thin handle along -x, a taller head at +x
_TOOL = _box(0.61, 0.0, 0.09, 0.018, 0.018) + _box(0.675, 0.0, 0.04, 0.05, 0.05)


def _seen(surfaces: list[Surface], seed: int = 7) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(voxel cloud, normals, surface index per voxel): the nearest point of each Kinect pixel (a z-buffer over
    the front-facing points), Kinect depth noise along the ray, the pipeline's voxel size and normals."""
    rng = np.random.default_rng(seed)
    pts = np.concatenate([p for p, _ in surfaces])
    nrm = np.concatenate([n for _, n in surfaces])
    who = np.concatenate([np.full(len(p), k) for k, (p, _) in enumerate(surfaces)])
    facing = np.einsum("ij,ij->i", CAMERA - pts, nrm) > 0
    pts, who = pts[facing], who[facing]
    ray = pts - CAMERA
    depth = np.linalg.norm(ray, axis=1)
    pixel = np.floor(np.stack([np.arctan2(ray[:, 1], ray[:, 0]), np.arcsin(ray[:, 2] / depth)], axis=1) / PIXEL_RAD)
    order = np.lexsort((depth, pixel[:, 1], pixel[:, 0]))
    _, first = np.unique(pixel[order], axis=0, return_index=True)
    keep = order[first]  # the nearest point along each pixel's ray
    cloud, who, depth = pts[keep], who[keep], depth[keep, None]
    cloud = cloud + (cloud - CAMERA) / depth * rng.normal(0.0, 0.0015, (len(cloud), 1)) * depth**2
    cfg = PerceptionConfig()
    vox = voxel_downsample(cloud, cfg.voxel_m)
    from scipy.spatial import cKDTree

    _, near = cKDTree(cloud).query(vox, k=1)
    return vox, estimate_normals(vox, CAMERA, cfg), who[np.asarray(near)]


def _purity(pieces: np.ndarray, owner: np.ndarray) -> float:
    """Share of points whose piece is the majority piece of their object."""
    ok = 0
    for o in np.unique(owner):
        ok += int(np.bincount(pieces[owner == o]).max())
    return ok / len(owner)


def _assert_splits_in_two(dish: list[Surface], other: list[Surface], name: str) -> None:
    """The dish and ``other``, seen by the camera, split into two pieces that follow the objects."""
    surfaces, group = _grouped(dish, other)
    pts, nrm, who = _seen(surfaces)
    owner = np.asarray(group)[who]
    pieces = split_concave(pts, nrm)
    assert pieces.max() == 1, name
    assert _purity(pieces, owner) > 0.85, name


def _grouped(*objects: list[Surface]) -> tuple[list[Surface], list[int]]:
    surfaces: list[Surface] = []
    group: list[int] = []
    for k, obj in enumerate(objects):
        surfaces += obj
        group += [k] * len(obj)
    return surfaces, group


def test_a_ball_in_a_cup_splits_into_two_pieces() -> None:
    surfaces, group = _grouped(_cup(0.65, 0.0, 0.04, 0.06), [_ball(0.65, 0.0, 0.0325, TABLE_Z + 0.012)])
    pts, nrm, who = _seen(surfaces)
    owner = np.asarray(group)[who]
    pieces = split_concave(pts, nrm)
    assert pieces.max() == 1
    cup, ball = (np.bincount(pieces[owner == k], minlength=2) / np.sum(owner == k) for k in (0, 1))
    assert cup.argmax() != ball.argmax()
    # the ball's piece is the ball (and the sliver of cup floor around it); the cup's is its walls and rim
    assert ball.max() > 0.8 and cup.max() > 0.7


def test_two_touching_boxes_of_different_heights_split_into_two_pieces() -> None:
    surfaces, group = _grouped(_box(0.68, 0.0, 0.06, 0.06, 0.09), _box(0.62, 0.0, 0.06, 0.06, 0.045))
    pts, nrm, who = _seen(surfaces)
    owner = np.asarray(group)[who]
    pieces = split_concave(pts, nrm)
    assert pieces.max() == 1
    assert _purity(pieces, owner) > 0.9


@pytest.mark.parametrize(
    "name",
    ["box", "ball", "cup", "short cup", "plate", "tool"],
)
def test_a_single_object_under_kinect_noise_stays_one_piece(name: str) -> None:
    objects = {
        "box": _box(0.65, 0.0, 0.07, 0.05, 0.08),
        "ball": [_ball(0.65, 0.0, 0.035, TABLE_Z)],
        "cup": _cup(0.65, 0.0, 0.04, 0.09),
        "short cup": _cup(0.65, 0.0, 0.04, 0.065),
        "tool": _TOOL,
        "plate": [
            _disc(0.65, 0.0, 0.062, TABLE_Z + 0.009),
            _tube(0.65, 0.0, 0.07, TABLE_Z, TABLE_Z + 0.024),
            _tube(0.65, 0.0, 0.062, TABLE_Z + 0.009, TABLE_Z + 0.024, outward=False),
            _rim(0.65, 0.0, 0.062, 0.07, TABLE_Z + 0.024),
        ],
    }
    for seed in (7, 8):
        pts, nrm, _ = _seen(objects[name], seed)
        assert split_concave(pts, nrm).max() == 0, (name, seed)


@pytest.mark.parametrize("name", ["short cup", "tool"])
def test_without_the_merge_rules_concave_objects_fall_apart(name: str) -> None:
    # the cut alone breaks a cup at its floor and a tool between handle and head; the merge rules keep them whole
    obj = _cup(0.65, 0.0, 0.04, 0.065) if name == "short cup" else _TOOL
    pts, nrm, _ = _seen(obj)
    never = ConvexSplit(max_concave_share=0.0, min_object_points=0, thin_m=0.0, top_clearance_m=-1.0)
    assert split_concave(pts, nrm, never).max() >= 1


def test_bad_parameters_and_inputs_are_named() -> None:
    with pytest.raises(InputError, match="adjacency_m"):
        ConvexSplit(adjacency_m=0.0)
    with pytest.raises(InputError, match="max_concave_share"):
        ConvexSplit(max_concave_share=1.5)
    with pytest.raises(InputError, match=r"\(N, 3\)"):
        split_concave(np.zeros((10, 3)), np.zeros((9, 3)))


def _hidden_dish(cx: float, cy: float, keep_y_below: float) -> list[Surface]:
    """A dish 14 cm across and 2.4 cm tall whose far part (y > ``keep_y_below``) a nearer object hides: its rim
    is an arc and its floor a disc cut by a chord."""
    whole = [
        _disc(cx, cy, 0.062, TABLE_Z + 0.009),
        _tube(cx, cy, 0.07, TABLE_Z, TABLE_Z + 0.024),
        _tube(cx, cy, 0.062, TABLE_Z + 0.009, TABLE_Z + 0.024, outward=False),
        _rim(cx, cy, 0.062, 0.07, TABLE_Z + 0.024),
    ]
    return [(p[p[:, 1] < keep_y_below], n[p[:, 1] < keep_y_below]) for p, n in whole]


@pytest.mark.parametrize("hidden", [0.3, 0.4])
def test_a_partly_hidden_dish_stays_one_piece(hidden: float) -> None:
    # a share ``hidden`` of the dish's width is out of view
    dish = _hidden_dish(0.65, 0.0, 0.07 - 2 * 0.07 * hidden)
    for seed in (7, 8):
        pts, nrm, _ = _seen(dish, seed)
        assert split_concave(pts, nrm).max() == 0, seed


@pytest.mark.parametrize("name", ["ball on it", "cup on it", "box beside it"])
def test_an_object_on_or_beside_a_partly_hidden_dish_still_splits(name: str) -> None:
    floor = TABLE_Z + 0.009
    other = {
        "ball on it": [_ball(0.65, -0.01, 0.03, floor)],
        "cup on it": [
            (p + np.array([0.0, 0.0, 0.009]), n) for p, n in _cup(0.65, -0.015, 0.03, 0.07, wall=0.005, base=0.01)
        ],
        "box beside it": _box(0.65, -0.115, 0.08, 0.09, 0.07),
    }[name]
    _assert_splits_in_two(_hidden_dish(0.65, 0.0, 0.035), other, name)


def test_content_and_container_never_join_however_weak_their_crease() -> None:
    # where a cup stands on a dish's floor the contact may fold too little to count as concave; the pieces still
    # stay apart, since the cup stands in the dish and rises over its rim (the noise-cut rule must not join them)
    from semantic_map.perception.convexity import _joins

    dish, _ = _disc(0.65, 0.0, 0.07, TABLE_Z + 0.024)
    cup, _ = _tube(0.65, 0.0, 0.03, TABLE_Z + 0.009, TABLE_Z + 0.08)
    assert not _joins(cup, dish, 0.0, ConvexSplit())
    assert not _joins(dish, cup, 0.0, ConvexSplit())


def _dish(cx: float, cy: float) -> list[Surface]:
    """A whole dish 14 cm across and 2.4 cm tall: floor, outer and inner rim walls, rim top."""
    return _hidden_dish(cx, cy, 1.0)


def _points(surfaces: list[Surface]) -> np.ndarray:
    """All the surfaces' points (every side, no occlusion), at the pipeline's voxel size."""
    return voxel_downsample(np.concatenate([p for p, _ in surfaces]), PerceptionConfig().voxel_m)


@pytest.mark.parametrize("name", ["box", "standing tool", "cup"])
def test_an_object_set_against_a_dish_never_joins_it_on_a_weak_crease(name: str) -> None:
    # a box, a tool on its side or a cup stands on the table against the dish's rim: the contact may fold too little
    # to count as concave, but the object towers beside the low dish on its own foot, so the pieces stay apart
    from semantic_map.perception.convexity import _joins

    dish = _points(_dish(0.65, 0.0))
    other = {
        "box": _points(_box(0.65, -0.115, 0.08, 0.09, 0.07)),
        "standing tool": _points(_box(0.65, -0.09, 0.16, 0.04, 0.055)),
        "cup": _points(_cup(0.65, -0.105, 0.035, 0.09)),
    }[name]
    cfg = ConvexSplit()
    assert not _joins(other, dish, 0.0, cfg, TABLE_Z), name
    assert not _joins(dish, other, 0.0, cfg, TABLE_Z), name
    # without the rule (max_rise_over_low 0) the weak crease would count as a noise cut
    assert _joins(other, dish, 0.0, ConvexSplit(max_rise_over_low=0.0), TABLE_Z), name


def test_a_weak_crease_still_joins_parts_of_one_low_object_and_a_tool_lying_on_a_dish() -> None:
    # the rule needs the higher piece to rise over the lower by more than the lower's height *and* to stand on
    # the table beside it: a dish's rim arc and its floor, or a tool lying across a dish's rim, still join on a
    # noise cut (the later steps, not this one, tell a tool lying on a dish apart)
    from semantic_map.perception.convexity import _joins

    dish = _dish(0.65, 0.0)
    floor, rim = dish[0][0], _points(dish[1:])
    tool_on_rim = _points(_box(0.65, 0.0, 0.18, 0.03, 0.03, z0=TABLE_Z + 0.024))
    cfg = ConvexSplit()
    assert _joins(rim, floor, 0.0, cfg, TABLE_Z)
    assert _joins(floor, rim, 0.0, cfg, TABLE_Z)
    assert _joins(rim[rim[:, 1] > 0.03], tool_on_rim, 0.0, cfg, TABLE_Z)


@pytest.mark.parametrize("hidden", [0.0, 0.3])
def test_a_lone_dish_whole_or_partly_hidden_stays_whole_with_the_beside_rule(hidden: float) -> None:
    dish = _hidden_dish(0.65, 0.0, 0.07 - 2 * 0.07 * hidden if hidden else 1.0)
    for seed in (7, 8, 9):
        pts, nrm, _ = _seen(dish, seed)
        assert split_concave(pts, nrm, ConvexSplit(max_rise_over_low=1.0)).max() == 0, seed


@pytest.mark.parametrize("name", ["box", "cup"])
def test_an_object_beside_a_whole_dish_splits_off(name: str) -> None:
    other = {"box": _box(0.65, -0.115, 0.08, 0.09, 0.07), "cup": _cup(0.65, -0.105, 0.035, 0.09)}[name]
    _assert_splits_in_two(_dish(0.65, 0.0), other, name)


def test_a_thin_piece_towering_beside_a_dish_rim_arc_stays_apart_but_a_low_handle_still_joins() -> None:
    # the thin rule joins rim arcs, wall arcs and handles; a tool on its side set against a dish is thin too, but it
    # is the higher piece and stands on its own foot beside the rim arc, so it stays apart. A low thin handle beside
    # its taller head is not the higher piece and still joins.
    from semantic_map.perception.convexity import _joins

    rim = _points(_dish(0.65, 0.0)[1:])
    rim_arc = rim[rim[:, 1] < -0.03]
    tool = _points(_box(0.65, -0.081, 0.16, 0.02, 0.055))
    cfg = ConvexSplit()
    assert not _joins(tool, rim_arc, 0.5, cfg, TABLE_Z)
    assert _joins(tool, rim_arc, 0.5, ConvexSplit(max_rise_over_low=0.0), TABLE_Z)
    handle = _points(_box(0.55, 0.0, 0.12, 0.02, 0.02))
    head = _points(_box(0.65, 0.0, 0.08, 0.06, 0.05))
    assert _joins(handle, head, 0.5, cfg, TABLE_Z)


def test_bad_beside_rule_parameters_are_named() -> None:
    with pytest.raises(InputError, match="max_rise_over_low"):
        ConvexSplit(max_rise_over_low=-1.0)
    with pytest.raises(InputError, match="foot_share"):
        ConvexSplit(foot_share=1.5)


@pytest.mark.parametrize("dy, gap", [(0.0, 0.003), (0.04, 0.0)])
def test_a_ball_touching_a_dish_at_a_few_voxels_is_no_noise_cut(dy: float, gap: float) -> None:
    # a 4 cm ball on the table at the dish's rim, on the camera's side: DBSCAN joins them, the cut parts them, and
    # their few shared edges (a contact, not the seam a noise cut leaves across one surface) keep them apart;
    # without the seam test (min_seam_edges 0) the ball joins the dish as a noise cut
    surfaces, group = _grouped(_dish(0.65, 0.0), [_ball(0.65 - 0.07 - 0.02 - gap, dy, 0.02, TABLE_Z)])
    pts, nrm, who = _seen(surfaces)
    owner = np.asarray(group)[who]
    pieces = split_concave(pts, nrm)
    assert pieces.max() == 1 and _purity(pieces, owner) > 0.95
    assert split_concave(pts, nrm, ConvexSplit(min_seam_edges=0)).max() == 0
