"""MuJoCo simulations that feed semantic_map.

- :mod:`semantic_map.sim.tabletop`: the tabletop world of the concept web (seed 000): 60 objects whose
  physics grounds the adjectives, behaviours, grasps, shakes, formations and a simulated depth camera.

The apartment world for mapping (seed 001) joins this package later. Submodules import mujoco; set
``MUJOCO_GL=egl`` (done for you when unset) for CPU offscreen rendering.
"""
