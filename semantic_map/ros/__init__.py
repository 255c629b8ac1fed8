"""ROS bag I/O through rosbags: replay of ROS 1 / ROS 2 (sqlite3, mcap) bags into a semantic map, TF,
label maps, and export of the map as a MarkerArray bag.

```python
from semantic_map.ros import replay, iter_detections
smap = replay("run.mcap", label_map="coco80", min_score=0.3)
```
Importing this package does not import rosbags; the functions do, when called.
"""

from .detections import PositionSource, SensorDetection
from .label_map import DOOR_LABEL, LabelMap, load_label_map
from .reader import BagMessage, BagReader, TopicSummary
from .replay import iter_detections, map_document, replay
from .stream import Pose, ReplayOptions
from .summary import DropReason, ReplayStats, format_summary
from .tf_buffer import RigidTransform, TfBuffer, TfLookup, TfStatus

__all__ = [
    "DOOR_LABEL",
    "BagMessage",
    "BagReader",
    "DropReason",
    "LabelMap",
    "Pose",
    "PositionSource",
    "ReplayOptions",
    "ReplayStats",
    "RigidTransform",
    "SensorDetection",
    "TfBuffer",
    "TfLookup",
    "TfStatus",
    "TopicSummary",
    "format_summary",
    "iter_detections",
    "load_label_map",
    "map_document",
    "replay",
]
