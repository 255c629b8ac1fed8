"""Import mujoco with ``MUJOCO_GL=egl`` (CPU offscreen rendering) unless the caller chose a backend."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

import mujoco

__all__ = ["mujoco"]
