"""Import mujoco with ``MUJOCO_GL=egl`` (CPU offscreen rendering) unless the caller chose a backend."""

from __future__ import annotations

import os

from ...extras import Extra, import_extra

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

mujoco = import_extra("mujoco", Extra.SIM, "semantic_map.sim.tabletop")

__all__ = ["mujoco"]
