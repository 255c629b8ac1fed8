"""MuJoCo simulations that feed semantic_map.

- :mod:`semantic_map.sim.tabletop`: the tabletop world of the concept web (seed 000): 60 objects whose
  physics grounds the adjectives, behaviours, grasps, shakes, formations and a simulated depth camera.
- :mod:`semantic_map.sim.apartment`: the apartment world for mapping (seed 001).
- :mod:`semantic_map.sim.walk`: a scripted walk through rooms without MuJoCo (the example bags, tests and
  benchmarks); :mod:`semantic_map.sim.mobile_base`: the base both walks drive (trajectory, frames).

The world modules import mujoco; ``MUJOCO_GL=egl`` (set for you when unset) renders offscreen on the CPU.
"""
