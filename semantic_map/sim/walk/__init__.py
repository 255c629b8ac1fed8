"""A scripted walk: a mobile base with a camera loops through rooms and detects the objects it sees.

A sensor simulation without MuJoCo (visibility by field of view and room, Gaussian noise, misses,
clutter), quick enough for the example bags, the tests and the benchmarks:

```python
from semantic_map.sim.walk import Scene, WalkParams, write_walk_bag
record = write_walk_bag("walk.mcap", scene, WalkParams(seed=0))   # .mcap, .db3, .bag or a ROS 2 folder
```

:mod:`.scene` holds the scene records, the walk and what the camera sees; :mod:`.bag` writes it through
:mod:`semantic_map.ros.writer`. Importing this package does not import rosbags or mujoco.
"""

from __future__ import annotations

from .bag import CLUTTER_CLASS, WalkRecord, write_walk_bag
from .scene import (
    CameraModel,
    Scene,
    SceneDoor,
    SceneObject,
    SceneRoom,
    WalkParams,
    camera_transform,
    odom_drift,
    point_in_polygon,
    room_of,
    scene_targets,
    see,
    walk_trajectory,
)

__all__ = [
    "CLUTTER_CLASS",
    "CameraModel",
    "Scene",
    "SceneDoor",
    "SceneObject",
    "SceneRoom",
    "WalkParams",
    "WalkRecord",
    "camera_transform",
    "odom_drift",
    "point_in_polygon",
    "room_of",
    "scene_targets",
    "see",
    "walk_trajectory",
    "write_walk_bag",
]
