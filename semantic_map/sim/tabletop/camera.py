"""The Kinect-like depth camera: one offscreen render gives metric depth and per-pixel object ids.

One EGL context, one ``MjrContext`` and one ``MjvScene`` per process (created on first use) serve every
world: the worlds of this package hold no meshes, textures, height fields or skins, so the rendering context
made for one model draws any other (a test checks the frames are identical).

Depth is the z-depth along the optical axis in metres; the sensor adds Gaussian noise with standard deviation
``noise_std_at_1m_m * depth**2`` (the quadratic growth of a structured-light sensor) and drops returns outside
``[min_range_m, max_range_m]`` (depth 0 = no return).

The optical frame is OpenCV's: x right, y down, z forward. ``T_robot_from_optical`` (4x4) maps it to the
robot frame (REP-103).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...errors import SimulationError
from ...perception.pointcloud import CameraIntrinsics
from . import _mujoco
from .world import TabletopWorld

mujoco = _mujoco.mujoco

__all__ = ["DepthCamera", "DepthFrame", "SensorNoise"]

_GL: dict[str, Any] = {}


def _gl_context(width: int, height: int) -> Any:
    ctx = _GL.get("ctx")
    if ctx is None or _GL["size"][0] < width or _GL["size"][1] < height:
        from mujoco.rendering.classic import gl_context

        if gl_context.GLContext is None:
            raise SimulationError("no OpenGL context available for offscreen rendering; set MUJOCO_GL=egl")
        ctx = gl_context.GLContext(max(width, 640), max(height, 480))
        _GL["ctx"] = ctx
        _GL["size"] = (max(width, 640), max(height, 480))
    ctx.make_current()
    return ctx


@dataclass(frozen=True)
class SensorNoise:
    """Depth-sensor model (defaults: a little quieter than a Kinect v1)."""

    noise_std_at_1m_m: float = 0.001
    min_range_m: float = 0.4
    max_range_m: float = 4.0


@dataclass(frozen=True)
class DepthFrame:
    """One frame: depth (m, 0 = no return), object id per pixel (-1: table/background), camera model."""

    depth_m: np.ndarray
    object_ids: np.ndarray
    intrinsics: CameraIntrinsics
    T_robot_from_optical: np.ndarray

    @property
    def camera_position(self) -> np.ndarray:
        return self.T_robot_from_optical[:3, 3].copy()


def _shared_render_context(model: Any, width: int, height: int, own: bool) -> tuple[Any, Any]:
    """(MjrContext, MjvScene): the process-wide pair, or a fresh pair for this model when ``own``."""
    _gl_context(width, height)
    if own:
        ctx = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50.value)
        return ctx, mujoco.MjvScene(model, maxgeom=2000)
    if "mjr" not in _GL:
        _GL["mjr"] = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50.value)
        _GL["scene"] = mujoco.MjvScene(model, maxgeom=2000)
    return _GL["mjr"], _GL["scene"]


class DepthCamera:
    """Renders the world's ``kinect`` camera offscreen (depth + segmentation in one pass).

    ``own_context=True`` makes a rendering context for this world alone (freed by :meth:`close`).
    """

    def __init__(self, world: TabletopWorld, noise: SensorNoise | None = None, own_context: bool = False) -> None:
        self.world = world
        self.noise = noise or SensorNoise()
        c = world.config
        self.width, self.height = c.image_width, c.image_height
        m = world.model
        self._own = own_context
        self._ctx, self._scene = _shared_render_context(m, self.width, self.height, own_context)
        self._closed = False
        self._opt = mujoco.MjvOption()  # geom groups 0-2 visible: fence, cages, rattles, tools hidden
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "kinect")
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        fy = (self.height / 2) / math.tan(math.radians(float(m.cam_fovy[self._cam.fixedcamid])) / 2)
        self.intrinsics = CameraIntrinsics(self.width, self.height, fy, fy, self.width / 2, self.height / 2)
        extent = float(m.stat.extent)
        self._near = np.float32(m.vis.map.znear * extent)
        self._far = np.float32(m.vis.map.zfar * extent)
        self._rgb = np.empty((self.height, self.width, 3), dtype=np.uint8)
        self._raw = np.empty((self.height, self.width), dtype=np.float32)

    def close(self) -> None:
        if not self._closed and self._own:
            _gl_context(self.width, self.height)
            self._ctx.free()
        self._closed = True

    def __enter__(self) -> DepthCamera:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def T_robot_from_optical(self) -> np.ndarray:
        d = self.world.data
        cid = self._cam.fixedcamid
        R = d.cam_xmat[cid].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = d.cam_xpos[cid]
        return T

    def render(self, rng: np.random.Generator | None = None, labels: bool = True) -> DepthFrame:
        """Render one frame; ``rng`` draws the sensor noise (None: noiseless). Without ``labels`` only depth is
        read back (object ids all -1), which is faster."""
        if self._closed:
            raise SimulationError("the depth camera is closed")
        _gl_context(self.width, self.height)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._ctx)
        self._ctx.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self.world.sync()
        m, d = self.world.model, self.world.data
        mujoco.mjv_updateScene(m, d, self._opt, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL.value, self._scene)
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
        self._scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        mujoco.mjr_render(self._rect, self._scene, self._ctx)
        mujoco.mjr_readPixels(self._rgb if labels else None, self._raw, self._rect, self._ctx)
        # reversed-Z depth buffer -> metric z-depth (as mujoco.Renderer does)
        zf, zn = self._far, self._near
        c_coef = np.float32(-0.5) * (-(zf + zn) / (zf - zn)) - np.float32(0.5)
        d_coef = np.float32(-0.5) * (-(np.float32(2) * zf * zn) / (zf - zn))
        raw = np.flipud(self._raw).astype(np.float64)
        with np.errstate(divide="ignore"):
            depth = d_coef / (raw + c_coef)
        if labels:
            seg = np.flipud(self._rgb)
            segid = (
                seg[..., 0].astype(np.int32)
                | (seg[..., 1].astype(np.int32) << 8)
                | (seg[..., 2].astype(np.int32) << 16)
            )
            # segid 0: background; segid k: scene geom k-1
            ngeom = self._scene.ngeom
            lut = np.full(ngeom + 1, -1, dtype=np.int64)
            geom_object = self.world.geom_object
            for k in range(ngeom):
                g = self._scene.geoms[k]
                if g.objtype == mujoco.mjtObj.mjOBJ_GEOM and g.segid >= 0 and g.objid < len(geom_object):
                    lut[g.segid + 1] = geom_object[g.objid]
            object_ids = lut[np.clip(segid, 0, ngeom)]
            valid = (segid > 0) & np.isfinite(depth)
        else:
            object_ids = np.full(depth.shape, -1, dtype=np.int64)
            valid = np.isfinite(depth)
        if rng is not None and self.noise.noise_std_at_1m_m > 0:
            depth = depth + rng.standard_normal(depth.shape, dtype=np.float32) * (
                self.noise.noise_std_at_1m_m * depth**2
            )
        valid &= (depth >= self.noise.min_range_m) & (depth <= self.noise.max_range_m)
        depth = np.where(valid, depth, 0.0).astype(np.float32)
        object_ids = np.where(valid, object_ids, -1)
        return DepthFrame(depth, object_ids, self.intrinsics, self.T_robot_from_optical())
