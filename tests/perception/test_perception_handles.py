"""A cup's handle beside its body (rule 3 of :func:`semantic_map.perception.amodal.join_pieces`): a handle bar
whose stubs the camera does not see is a DBSCAN segment of its own; the rule joins it to its cup, and with the
rule switched off it stays a separate segment. What is not a handle stays apart: a bar of the same size standing
on the table beside the cup, a ball lying in the cup, a box floating as high as a handle but wider than a bar.

The depth frames are rendered here: a Kinect v1 (640 x 480, f = 525 px) at the robot's head, 1.6 m over the
floor, looking down at the table (z = 0.75 m); the surfaces are sampled on a 1 mm grid, z-buffered per pixel
and given the Kinect's depth noise along the ray (1.5 mm x depth²); the table fills the rest of the image.
"""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.perception.amodal import AmodalJoin
from semantic_map.perception.pointcloud import CameraIntrinsics
from semantic_map.perception.visual import perceive_frame

K = CameraIntrinsics(width=640, height=480, fx=525.0, fy=525.0, cx=319.5, cy=239.5)
CAMERA = np.array([0.0, 0.0, 1.6])
TABLE_Z = 0.75
STEP = 0.001  # surface sampling grid (m)

Surface = tuple[np.ndarray, np.ndarray]  # points, outward normals


def _look_at(target: np.ndarray) -> np.ndarray:
    forward = (target - CAMERA) / np.linalg.norm(target - CAMERA)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    T = np.eye(4)
    T[:3, :3] = np.stack([right, down, forward], axis=1)  # optical x right, y down, z forward
    T[:3, 3] = CAMERA
    return T


T = _look_at(np.array([0.75, 0.0, TABLE_Z]))


def _grid(a: float, b: float) -> np.ndarray:
    return np.arange(a + STEP / 2, b, STEP)


def _box(cx: float, cy: float, lx: float, ly: float, z0: float, z1: float) -> list[Surface]:
    """The four sides and the top of an axis-aligned box (its bottom at ``z0``, its top at ``z1``)."""
    out = []
    z = _grid(z0, z1)
    for axis, sign in ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)):
        span = ly if axis == 0 else lx
        t, zz = (m.ravel() for m in np.meshgrid(_grid(-span / 2, span / 2), z))
        off = np.full_like(t, sign * (lx if axis == 0 else ly) / 2)
        p = np.stack([off, t, zz] if axis == 0 else [t, off, zz], axis=1)
        normal = np.zeros(3)
        normal[axis] = sign
        out.append((p + np.array([cx, cy, 0.0]), np.tile(normal, (len(p), 1))))
    u, v = (m.ravel() for m in np.meshgrid(_grid(-lx / 2, lx / 2), _grid(-ly / 2, ly / 2)))
    out.append((np.stack([cx + u, cy + v, np.full_like(u, z1)], axis=1), np.tile([0.0, 0.0, 1.0], (len(u), 1))))
    return out


def _tube(cx: float, cy: float, r: float, z0: float, z1: float, outward: bool = True) -> Surface:
    a, z = (m.ravel() for m in np.meshgrid(np.arange(0.0, 2 * np.pi, STEP / r), _grid(z0, z1)))
    radial = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=1)
    return np.stack([cx + r * np.cos(a), cy + r * np.sin(a), z], axis=1), radial if outward else -radial


def _annulus(cx: float, cy: float, r0: float, r1: float, z: float) -> Surface:
    u, v = (m.ravel() for m in np.meshgrid(_grid(-r1, r1), _grid(-r1, r1)))
    keep = (np.hypot(u, v) >= r0) & (np.hypot(u, v) <= r1)
    p = np.stack([cx + u[keep], cy + v[keep], np.full(int(keep.sum()), z)], axis=1)
    return p, np.tile([0.0, 0.0, 1.0], (len(p), 1))


def _ball(cx: float, cy: float, r: float, z_bottom: float) -> Surface:
    n = int(4 * np.pi * r * r / STEP**2)
    k = np.arange(n) + 0.5  # a Fibonacci sphere: evenly spread, deterministic
    polar, azimuth = np.arccos(1 - 2 * k / n), np.pi * (1 + 5**0.5) * k
    v = np.stack([np.cos(azimuth) * np.sin(polar), np.sin(azimuth) * np.sin(polar), np.cos(polar)], axis=1)
    return np.array([cx, cy, z_bottom + r]) + r * v, v


CUP_X, CUP_Y, CUP_R, CUP_H, WALL, BASE = 0.75, 0.0, 0.04, 0.09, 0.006, 0.012


def _cup(height: float = CUP_H) -> list[Surface]:
    top = TABLE_Z + height
    return [
        _tube(CUP_X, CUP_Y, CUP_R, TABLE_Z, top),
        _tube(CUP_X, CUP_Y, CUP_R - WALL, TABLE_Z + BASE, top, outward=False),
        _annulus(CUP_X, CUP_Y, 0.0, CUP_R - WALL, TABLE_Z + BASE),
        _annulus(CUP_X, CUP_Y, CUP_R - WALL, CUP_R, top),
    ]


def _grip(z0: float, z1: float, out_m: float = 0.024, side: float = 0.008) -> list[Surface]:
    """A handle's grip: an 8 mm bar from ``z0`` to ``z1``, ``out_m`` out of the cup's wall on its +y side (the
    side the camera sees from the left). Its stubs, hidden by the grip and too thin for this range, are left out."""
    return _box(CUP_X, CUP_Y + CUP_R + out_m, side, side, z0, z1)


GRIP_LOW = TABLE_Z + BASE + 0.25 * (CUP_H - BASE)
GRIP_HIGH = TABLE_Z + BASE + 0.8 * (CUP_H - BASE)


def _render(surfaces: list[Surface], seed: int = 5) -> np.ndarray:
    """The depth image (optical z, m) of the surfaces over the table, with Kinect noise."""
    pts = np.concatenate([p for p, _ in surfaces])
    nrm = np.concatenate([n for _, n in surfaces])
    pts = pts[np.einsum("ij,ij->i", CAMERA - pts, nrm) > 0]
    opt = (pts - CAMERA) @ T[:3, :3]  # robot -> optical
    col = np.floor(opt[:, 0] / opt[:, 2] * K.fx + K.cx + 0.5).astype(np.int64)
    row = np.floor(opt[:, 1] / opt[:, 2] * K.fy + K.cy + 0.5).astype(np.int64)
    ok = (col >= 0) & (col < K.width) & (row >= 0) & (row < K.height)
    depth = np.full(K.height * K.width, np.inf)
    np.minimum.at(depth, row[ok] * K.width + col[ok], opt[ok, 2])
    # the table: where each pixel's ray meets z = TABLE_Z
    rx = (np.arange(K.width) + 0.5 - K.cx) / K.fx
    ry = (np.arange(K.height) + 0.5 - K.cy) / K.fy
    rays = np.stack(np.broadcast_arrays(rx[None, :], ry[:, None], 1.0), axis=-1).reshape(-1, 3) @ T[:3, :3].T
    table = (TABLE_Z - CAMERA[2]) / rays[:, 2]  # rays[:, 2] < 0: the ray's optical z is 1 per unit
    depth = np.minimum(depth, np.where(table > 0, table, np.inf))
    depth[~np.isfinite(depth)] = 0.0
    noise = np.random.default_rng(seed).normal(0.0, 0.0015, depth.shape) * depth**2
    return (depth + noise * (depth > 0)).reshape(K.height, K.width)


def _segments_of(surfaces: list[Surface], amodal: AmodalJoin) -> list[np.ndarray]:
    seen = perceive_frame(_render(surfaces), K, T, amodal=amodal)
    return [seen.segments[k].points for k in sorted(seen.segments)]


def _holding(segments: list[np.ndarray], x: float, y: float, z: float, reach: float = 0.006) -> list[int]:
    """Indices of the segments with a point within ``reach`` of (x, y, z)."""
    at = np.array([x, y, z])
    return [k for k, p in enumerate(segments) if np.min(np.linalg.norm(p - at, axis=1)) <= reach]


def test_a_handle_whose_stubs_are_unseen_joins_its_cup_and_stays_apart_with_the_rule_off() -> None:
    scene = [*_cup(), *_grip(GRIP_LOW, GRIP_HIGH)]
    grip_at = (CUP_X, CUP_Y + CUP_R + 0.02, 0.5 * (GRIP_LOW + GRIP_HIGH))
    cup_at = (CUP_X - CUP_R, CUP_Y, TABLE_Z + 0.5 * CUP_H)  # the wall facing the camera
    off = _segments_of(scene, AmodalJoin(join_handles=False))
    assert len(off) == 2  # DBSCAN (and rules 1, 2) leave the grip a segment of its own
    assert _holding(off, *grip_at) != _holding(off, *cup_at)
    on = _segments_of(scene, AmodalJoin())
    assert len(on) == 1
    assert _holding(on, *grip_at) == _holding(on, *cup_at) == [0]


@pytest.mark.parametrize(
    "name, other, loosened",
    [
        # the same bar reaching down to the table: a thin object standing beside the cup, not held by it
        ("a bar standing on the table", _grip(TABLE_Z, GRIP_HIGH), AmodalJoin(handle_lift_m=0.0)),
        # a box floating at the handle's height (on a stand the camera does not see), wider than a bar
        (
            "a wide floating box",
            _box(CUP_X, CUP_Y + CUP_R + 0.035, 0.03, 0.03, GRIP_LOW, GRIP_HIGH),
            AmodalJoin(max_handle_width_m=0.05),
        ),
    ],
)
def test_what_is_no_handle_stays_apart(name: str, other: list[Surface], loosened: AmodalJoin) -> None:
    scene = [*_cup(), *other]
    assert len(_segments_of(scene, AmodalJoin())) == 2, name
    # the bound it fails is what keeps it apart: loosened, the rule joins it to the cup
    assert len(_segments_of(scene, loosened)) == 1, name


def test_a_ball_lying_in_a_short_cup_stays_apart() -> None:
    # a 2.4 cm ball on the floor of a 6 cm cup: the cap seen through the mouth is bar-sized, floats over the
    # table and under the rim, within the gap — but its centre lies inside the cup's footprint (without that
    # test the rule joins it to the cup)
    scene = [*_cup(0.06), _ball(CUP_X, CUP_Y, 0.012, TABLE_Z + BASE)]
    assert len(_segments_of(scene, AmodalJoin(join_handles=False))) == 2
    assert len(_segments_of(scene, AmodalJoin())) == 2


def test_handle_parameters_are_refused_when_negative() -> None:
    from semantic_map.errors import InputError

    with pytest.raises(InputError, match="max_handle_width_m"):
        AmodalJoin(max_handle_width_m=-0.01)
