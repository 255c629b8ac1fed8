"""Occupancy grid and exploration route: rasterisation oracle, collision-free paths, every room visited."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError
from semantic_map.sim.apartment import DriveParams, RecordParams, generate_apartment, small_apartment
from semantic_map.sim.apartment.mjcf import DOOR_FRAME_M
from semantic_map.sim.apartment.occupancy import ROBOT_TOP_M, _rasterise_rect, occupancy_grid
from semantic_map.sim.apartment.path import plan_route
from semantic_map.sim.apartment.record import frame_times


@settings(max_examples=40, deadline=None)
@given(cx=st.floats(0.5, 2.5), cy=st.floats(0.5, 2.5), w=st.floats(0.05, 1.5), d=st.floats(0.05, 1.5),
       yaw=st.floats(-math.pi, math.pi))  # fmt: skip
def test_rasterised_rectangle_matches_brute_force(cx: float, cy: float, w: float, d: float, yaw: float) -> None:
    mask = np.zeros((60, 60), dtype=bool)
    _rasterise_rect(mask, (0.0, 0.0), 0.05, cx, cy, w, d, yaw)
    rr, cc = np.mgrid[0:60, 0:60]
    X, Y = cc * 0.05 - cx, rr * 0.05 - cy
    u = math.cos(yaw) * X + math.sin(yaw) * Y
    v = -math.sin(yaw) * X + math.cos(yaw) * Y
    want = (np.abs(u) <= w / 2 + 1e-9) & (np.abs(v) <= d / 2 + 1e-9)
    assert np.array_equal(mask, want)


def _rect_distance(px: np.ndarray, py: np.ndarray, cx: float, cy: float, w: float, d: float, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    u = c * (px - cx) + s * (py - cy)
    v = -s * (px - cx) + c * (py - cy)
    du = np.maximum(np.abs(u) - w / 2, 0.0)
    dv = np.maximum(np.abs(v) - d / 2, 0.0)
    return np.hypot(du, dv)


@pytest.mark.parametrize("seed", [4, 6])
def test_route_is_collision_free_and_visits_every_room(seed: int) -> None:
    a = generate_apartment(seed, small_apartment() if seed == 6 else None)
    D = DriveParams()
    route = plan_route(a, D)
    pts = np.array(route.waypoints)
    # dense samples of the path, 2 cm apart
    samples = [np.linspace(p, q, max(2, math.ceil(np.linalg.norm(q - p) / 0.02))) for p, q in itertools.pairwise(pts)]
    s = np.concatenate(samples)
    px, py = s[:, 0], s[:, 1]
    dist = np.full(len(s), np.inf)
    for bx0, by0, bz0, bx1, by1, _ in a.walls:
        if bz0 >= ROBOT_TOP_M:  # the lintel over a door
            continue
        dist = np.minimum(dist, _rect_distance(px, py, (bx0 + bx1) / 2, (by0 + by1) / 2, bx1 - bx0, by1 - by0, 0.0))
    for door in a.doors:  # the jambs of the door frames
        for sx in (-1, 1):
            jx = door.position[0] + sx * (door.width_m / 2 - DOOR_FRAME_M / 2)
            t = a.params.wall_thickness_m + 0.02
            dist = np.minimum(dist, _rect_distance(px, py, jx, door.position[1], DOOR_FRAME_M, t, 0.0))
    for o in a.objects:
        if o.bottom_z < ROBOT_TOP_M:
            dist = np.minimum(dist, _rect_distance(px, py, o.position[0], o.position[1], o.size_m[0], o.size_m[1],
                                                   o.yaw_rad))  # fmt: skip
    for f in a.fixtures:
        if f.position[2] - f.size_m[2] / 2 < ROBOT_TOP_M:
            dist = np.minimum(dist, _rect_distance(px, py, f.position[0], f.position[1], f.size_m[0], f.size_m[1],
                                                   f.yaw_rad))  # fmt: skip
    # exact geometry: the base (a disc) never touches anything (one grid cell of discretisation slack)
    assert dist.min() > D.robot_radius_m + D.clearance_m - D.grid_m
    for room in a.rooms:
        x0, y0, x1, y1 = room.bounds_xy
        inside = (px > x0) & (px < x1) & (py > y0) & (py < y1)
        assert inside.any(), f"the path never enters {room.name}"
        door = a.doors[room.door]
        # the path enters the room only through its door opening
        y_wall = door.position[1]
        cross = np.flatnonzero(np.diff(np.sign(py - y_wall)) != 0)
        assert len(cross) >= 2
        assert all(abs(px[i] - door.position[0]) < door.width_m / 2 for i in cross if x0 < px[i] < x1)
        assert route.viewpoints[room.name], f"{room.name} has no viewpoint"
    traj = route.trajectory
    dt = np.diff(traj.t)
    moving = dt > 0
    speed = np.hypot(np.diff(traj.x), np.diff(traj.y))[moving] / dt[moving]
    yaw_rate = np.abs(np.diff(traj.yaw))[moving] / dt[moving]
    assert speed.max() <= D.speed_mps + 1e-9 and yaw_rate.max() <= D.yaw_rate_rps + 1e-9
    n_spins = sum(len(v) for v in route.viewpoints.values())
    assert len(route.spin_at) == n_spins
    assert traj.duration_s > n_spins * 2 * math.pi / D.yaw_rate_rps


def test_grid_marks_walls_and_keeps_the_corridor_free() -> None:
    a = generate_apartment(6, small_apartment())
    g = occupancy_grid(a)
    cx0, cy0, cx1, cy1 = a.corridor_xy
    assert g.free[g.cell((cx0 + cx1) / 2, (cy0 + cy1) / 2)]
    bx0, by0, _, bx1, by1, _ = a.walls[0]
    assert g.obstacle[g.cell((bx0 + bx1) / 2, (by0 + by1) / 2)]
    assert g.clearance_at((cx0 + cx1) / 2, (cy0 + cy1) / 2) == pytest.approx((cy1 - cy0) / 2 + 0.0, abs=0.06)


def test_frame_times() -> None:
    a = generate_apartment(6, small_apartment())
    traj = plan_route(a).trajectory
    t = frame_times(traj, RecordParams(camera_hz=2.0))
    assert t[0] == 0.0 and np.allclose(np.diff(t), 0.5) and t[-1] <= traj.duration_s
    k = frame_times(traj, RecordParams(), frames=7)
    assert len(k) == 7 and k[-1] == pytest.approx(traj.duration_s)
    assert list(frame_times(traj, RecordParams(), frames=1)) == [0.0]
    for bad in (0, -3, 2.5, True):
        with pytest.raises(InputError, match="frames must be a positive integer"):
            frame_times(traj, RecordParams(), frames=bad)  # type: ignore[arg-type]
