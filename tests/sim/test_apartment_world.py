"""The apartment world: floor plan invariants, the compiled MuJoCo model, tags, camera frames, collisions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.ros.tf_buffer import RigidTransform
from semantic_map.sim.apartment import ApartmentParams, generate_apartment, small_apartment
from semantic_map.sim.apartment.floorplan import CORRIDOR
from semantic_map.vocabulary import load_places_vocabulary

SEEDS = (0, 1, 2)


def _inside(poly: tuple[tuple[float, float], ...], x: float, y: float, tol: float = 1e-6) -> bool:
    xs, ys = [p[0] for p in poly], [p[1] for p in poly]
    return min(xs) - tol <= x <= max(xs) + tol and min(ys) - tol <= y <= max(ys) + tol


@pytest.mark.parametrize("seed", SEEDS)
def test_floor_plan_rooms_doors_objects(seed: int) -> None:
    a = generate_apartment(seed)
    types = [r.place_type for r in a.rooms]
    assert types.count("office") >= 2 and types.count("kitchen") >= 2
    t, (cx0, cy0, cx1, cy1) = a.params.wall_thickness_m, a.corridor_xy
    boxes = [r.bounds_xy for r in a.rooms]
    for i, (ax0, ay0, ax1, ay1) in enumerate(boxes):  # rooms never overlap, walls between them
        for bx0, by0, bx1, by1 in boxes[i + 1:]:
            assert ax1 + t <= bx0 + 1e-6 or bx1 + t <= ax0 + 1e-6 or ay1 + t <= by0 + 1e-6 or by1 + t <= ay0 + 1e-6
        assert ay0 >= cy1 + t - 1e-6 or ay1 <= cy0 - t + 1e-6  # beside the corridor
    for room in a.rooms:
        d = a.doors[room.door]
        assert d.room == room.name
        x0, _, x1, _ = room.bounds_xy
        assert x0 + d.width_m / 2 < d.position[0] < x1 - d.width_m / 2 and cx0 < d.position[0] < cx1
        # the door sits in the wall between the room and the corridor, its normal pointing into the room
        wall_y = cy1 + t / 2 if room.side == 1 else cy0 - t / 2
        assert d.position[1] == pytest.approx(wall_y)
        assert d.normal_xy == (0.0, float(room.side))
        for o in room.place.objects:
            assert _inside(room.polygon_xy, o.position[0], o.position[1])
        assert a.room_at(*room.place.objects[0].position[:2]) == room.name
    assert a.room_at((cx0 + cx1) / 2, (cy0 + cy1) / 2) == CORRIDOR
    vocab = load_places_vocabulary()
    assert all(o.label in vocab.type_index for o in a.objects)
    keys = [o.key for o in a.objects]
    assert len(set(keys)) == len(keys)


def test_floor_plan_is_deterministic_and_seed_dependent() -> None:
    a, b, c = generate_apartment(11), generate_apartment(11), generate_apartment(12)
    assert a == b
    assert [o.position for o in a.objects] != [o.position for o in c.objects]


@pytest.mark.parametrize("bad", [-1, 1.5, "3", True, None])
def test_bad_seed(bad: object) -> None:
    with pytest.raises(InputError, match="seed must be a non-negative integer"):
        generate_apartment(bad)  # type: ignore[arg-type]


def test_bad_params() -> None:
    with pytest.raises(InputError, match="offices"):
        ApartmentParams(offices=(0, 2))
    with pytest.raises(InputError, match="corridor_width_m"):
        ApartmentParams(corridor_width_m=0.8)


@pytest.mark.parametrize("seed", SEEDS)
def test_scene_compiles_and_steps_without_warnings_or_collisions(seed: int) -> None:
    from semantic_map.sim.apartment.mjcf import body_tags
    from semantic_map.sim.apartment.path import plan_route
    from semantic_map.sim.apartment.world import ApartmentWorld

    a = generate_apartment(seed, small_apartment() if seed == 2 else None)
    w = ApartmentWorld(a)
    assert w.model.nbody >= len(a.objects) + len(a.doors) + 1
    # the ground truth travels with the model
    tags = body_tags(w.model)
    for o in a.objects:
        tag = tags[f"obj:{o.key}"]
        assert tag["label"] == o.label and tag["room"] == o.room
        assert tag["concept"] == (o.concept or "-") and tag["group"] == ("-" if o.group is None else str(o.group))
    assert {tags[f"door:{d.id}"]["room"] for d in a.doors} == {r.name for r in a.rooms}
    route = plan_route(a)
    traj = route.trajectory
    for t in np.linspace(0.0, traj.duration_s, 60):
        x, y, yaw = traj.at(float(t))
        w.set_pose(x, y, yaw)
        w.open_doors_near(x, y, w.drive.door_open_radius_m)
        w.forward()
        assert w.robot_contacts() == 0, f"robot touches the scene at t={t:.1f} s ({x:.2f}, {y:.2f})"
        w.step(2)
    assert w.warnings() == {}


def test_camera_pose_matches_the_tf_chain() -> None:
    from semantic_map.sim.apartment.world import ApartmentWorld
    from semantic_map.sim.mobile_base import OPTICAL_FROM_LINK_XYZW

    a = generate_apartment(3, small_apartment())
    w = ApartmentWorld(a)
    cam = w.camera_params
    x, y, yaw = 2.0, 0.9, 0.7
    w.set_pose(x, y, yaw)
    w.forward()
    T_map_base = RigidTransform((x, y, 0.0), (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)))
    p = cam.pitch_rad
    T_base_link = RigidTransform(cam.mount_xyz_m, (0.0, math.sin(p / 2), 0.0, math.cos(p / 2)))
    T = T_map_base.compose(T_base_link).compose(RigidTransform((0.0, 0.0, 0.0), OPTICAL_FROM_LINK_XYZW))
    M = w.T_map_from_optical()
    np.testing.assert_allclose(M[:3, 3], T.translation_m, atol=1e-9)
    np.testing.assert_allclose(M[:3, :3], T.rotation_matrix, atol=1e-9)
    # the optical z axis looks forward along the robot's heading, pitched down
    z = M[:3, 2]
    assert z[2] == pytest.approx(-math.sin(p))
    assert math.atan2(z[1], z[0]) == pytest.approx(yaw)


def test_rendered_depth_back_projects_onto_the_object() -> None:
    """A pixel of an object's segment, back-projected with its depth, lies on that object's box."""
    from semantic_map.sim.apartment.camera import RgbdCamera
    from semantic_map.sim.apartment.sensing import back_project
    from semantic_map.sim.apartment.world import ApartmentWorld

    a = generate_apartment(3, small_apartment())
    w = ApartmentWorld(a)
    room = a.rooms[0]
    d = a.doors[room.door]
    x, y = d.position[0], d.position[1] + room.side * 1.2
    w.set_pose(x, y, math.atan2(room.side, 0.0))
    w.forward()
    with RgbdCamera(w) as cam:
        f = cam.render()
    ids, counts = np.unique(f.target[f.target >= 0], return_counts=True)
    assert len(ids) >= 3, "the camera looks into a furnished room"
    checked = 0
    for t in ids[np.argsort(-counts)][:5]:
        if t >= w.n_objects:
            continue
        o = a.objects[int(t)]
        vs, us = np.nonzero(f.target == t)
        pts = back_project(us.astype(float), vs.astype(float), f.depth_m[vs, us].astype(float), f.fx, f.fy, f.cx, f.cy)
        T = f.T_map_from_optical
        pw = pts @ T[:3, :3].T + T[:3, 3]
        c, s = math.cos(o.yaw_rad), math.sin(o.yaw_rad)
        dx, dy = pw[:, 0] - o.position[0], pw[:, 1] - o.position[1]
        local = np.stack([c * dx + s * dy, -s * dx + c * dy, pw[:, 2] - o.position[2]], axis=1)
        half = np.asarray(o.size_m) / 2 + 0.03  # depth quantisation and pixel footprint
        assert np.mean(np.all(np.abs(local) <= half, axis=1)) > 0.98, o.label
        checked += 1
    assert checked >= 2
