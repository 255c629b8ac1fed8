"""The RGB-D camera: one offscreen pass renders segmentation and metric depth together (CPU, EGL).

MuJoCo's segmentation mode colours each geom by its scene index; the depth buffer of the same pass is
read alongside, so one render (about as costly as a depth-only one) gives both. Depth is the z-depth along
the optical axis in metres (0: no return, outside ``[min_depth_m, max_depth_m]``); ``target`` is the
world's target per pixel (-1: walls, floor, fixtures, sky). Pixel (u, v) looks along
``((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1)`` in the optical frame (x right, y down, z forward).
Depth noise is not applied here: the detector adds it to the pixels it uses (``CameraParams``).
An RGB image is rendered only on request (``render_rgb``): it costs several times more.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...errors import SimulationError
from ._mujoco import mujoco
from .world import ApartmentWorld

__all__ = ["Frame", "RgbdCamera"]

_GL: dict[str, Any] = {}


def _gl_context(width: int, height: int) -> Any:
    """One EGL context per process, made current (large enough for every camera)."""
    ctx = _GL.get("ctx")
    if ctx is None or _GL["size"][0] < width or _GL["size"][1] < height:
        from mujoco.rendering.classic import gl_context

        if gl_context.GLContext is None:
            raise SimulationError("no OpenGL context for offscreen rendering; set MUJOCO_GL=egl (CPU Mesa works)")
        size = (max(width, 640), max(height, 480))
        try:
            ctx = gl_context.GLContext(*size)
        except Exception as exc:  # EGL errors come in many types
            raise SimulationError(f"cannot create an offscreen OpenGL context ({exc}); try MUJOCO_GL=egl") from None
        _GL["ctx"], _GL["size"] = ctx, size
    ctx.make_current()
    return ctx


@dataclass(frozen=True)
class Frame:
    """One render: depth (m, float32, 0 = no return) and target index per pixel (int32, -1 = none)."""

    depth_m: np.ndarray
    target: np.ndarray
    T_map_from_optical: np.ndarray
    fx: float
    fy: float
    cx: float
    cy: float


class RgbdCamera:
    """Renders the world's ``rgbd`` camera; ``with RgbdCamera(world) as cam: frame = cam.render()``."""

    def __init__(self, world: ApartmentWorld) -> None:
        self.world = world
        c = world.camera_params
        self.width, self.height = c.width, c.height
        _gl_context(self.width, self.height)
        m = world.model
        self._ctx: Any = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_50.value)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._ctx)
        self._ctx.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._scene = mujoco.MjvScene(m, maxgeom=max(1000, 2 * m.ngeom))
        self._opt = mujoco.MjvOption()
        self._opt.geomgroup[:] = 1
        self._opt.geomgroup[3] = 0  # the robot's own body
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = world.camera_id
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        self.fx = self.fy = float(c.fx_px)
        self.cx, self.cy = self.width / 2, self.height / 2
        extent = float(m.stat.extent)
        zn, zf = np.float32(m.vis.map.znear * extent), np.float32(m.vis.map.zfar * extent)
        c_coef = -(zf + zn) / (zf - zn)
        d_coef = -(np.float32(2) * zf * zn) / (zf - zn)
        self._c = float(np.float32(-0.5) * c_coef - np.float32(0.5))
        self._d = float(np.float32(-0.5) * d_coef)
        self._rgb = np.empty((self.height, self.width, 3), dtype=np.uint8)
        self._raw = np.empty((self.height, self.width), dtype=np.float32)
        self.frames = 0

    def close(self) -> None:
        if self._ctx is not None:
            _gl_context(self.width, self.height)
            self._ctx.free()
            self._ctx = None

    def __enter__(self) -> RgbdCamera:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _update(self, segment: bool) -> None:
        if self._ctx is None:
            raise SimulationError("the camera is closed")
        _gl_context(self.width, self.height)
        m, d = self.world.model, self.world.data
        mujoco.mjv_updateScene(m, d, self._opt, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL.value, self._scene)
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = segment
        self._scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = segment
        mujoco.mjr_render(self._rect, self._scene, self._ctx)

    def render(self) -> Frame:
        """Depth and targets of the current state (call ``world.forward()`` after moving the robot)."""
        self._update(segment=True)
        mujoco.mjr_readPixels(self._rgb, self._raw, self._rect, self._ctx)
        rgb = self._rgb[::-1]  # OpenGL rows run bottom-up
        with np.errstate(divide="ignore"):
            depth = np.float32(self._d) / (self._raw[::-1] + np.float32(self._c))  # float32: < 0.1 mm at 8 m
        segid = rgb[..., 0].astype(np.int32)
        segid |= rgb[..., 1].astype(np.int32) << 8
        if rgb[..., 2].any():
            segid |= rgb[..., 2].astype(np.int32) << 16
        n = self._scene.ngeom
        lut = np.full(n + 1, -1, dtype=np.int32)
        geom_target = self.world.geom_target
        geom_type = int(mujoco.mjtObj.mjOBJ_GEOM)
        for k in range(n):
            g = self._scene.geoms[k]
            if g.segid >= 0 and g.objtype == geom_type:
                lut[g.segid + 1] = geom_target[g.objid]
        target = lut[np.minimum(segid, n)]
        c = self.world.camera_params
        invalid = (segid == 0) | (depth < c.min_depth_m) | (depth > c.max_depth_m)
        depth[invalid] = 0.0
        target[invalid] = -1
        self.frames += 1
        return Frame(depth, target, self.world.T_map_from_optical(), self.fx, self.fy, self.cx, self.cy)

    def render_rgb(self) -> np.ndarray:
        """An RGB image (H, W, 3) uint8 of the current state (slow on the CPU)."""
        self._update(segment=False)
        mujoco.mjr_readPixels(self._rgb, None, self._rect, self._ctx)
        return np.flipud(self._rgb).copy()
