"""A bag whose Detection3D messages carry boxes replays into boxed map objects of the right size and
orientation in the map frame, through a rotated TF."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from ros_fixtures import T0_NS, det_array, tf_msg, toy_bundle, write_bag
from scipy.spatial.transform import Rotation

from semantic_map.ros import replay
from semantic_map.ros.msgdefs import DETECTION3D_ARRAY, TF_MESSAGE


def _boxed_array(store, stamp_ns, dets):
    """``dets`` = (class id, position, size, yaw in the camera frame)."""
    arr = det_array(store, stamp_ns, "camera", [(c, 0.9, p) for c, p, _s, _y in dets])
    for d, (_c, _p, size, yaw) in zip(arr.detections, dets, strict=True):
        d.bbox.size.x, d.bbox.size.y, d.bbox.size.z = size
        q = Rotation.from_euler("z", yaw).as_quat()
        o = d.bbox.center.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in q)
    return arr


@pytest.mark.parametrize("suffix", [".mcap", ".bag"])
def test_boxes_replay_into_the_map_frame(tmp_path: Path, suffix: str) -> None:
    # map -> camera: at (10, 0, 1), turned 90° about z; two desks 0.3 m apart side by side (0.25 m thin along
    # the camera y that separates them:
    # apart) and a monitor, in the camera frame
    yaw_tf = math.pi / 2
    dets = [("desk", (2.0, 0.0, 0.0), (0.8, 0.25, 0.75), 0.0), ("desk", (2.0, 0.3, 0.0), (0.8, 0.25, 0.75), 0.0),
            ("monitor", (3.0, -1.0, 0.0), (0.56, 0.2, 0.45), 0.4)]  # fmt: skip
    msgs = [("/tf_static", TF_MESSAGE, T0_NS - 10_000, lambda s: tf_msg(s, "map", "camera", T0_NS, (10, 0, 1), yaw_tf))]
    for k in range(10):
        t = T0_NS + k * 100_000_000
        msgs.append(("/detections", DETECTION3D_ARRAY, t + 30, lambda s, t=t: _boxed_array(s, t, dets)))
    bag = write_bag(tmp_path / f"boxes{suffix}", msgs)
    smap = replay(bag, models=toy_bundle(), label_map="vocabulary" if suffix == ".bag" else None)
    objs = sorted(smap.objects, key=lambda o: (o.label, o.position))
    assert [o.label for o in objs] == ["desk", "desk", "monitor"]
    for o, (_c, p, size, yaw) in zip(objs, [dets[1], dets[0], dets[2]], strict=True):
        # camera -> map: (x, y) -> (10 - y, x)
        assert np.allclose(o.position, (10 - p[1], p[0], 1 + p[2]), atol=1e-9)
        assert o.box is not None and o.sightings == 10
        assert np.allclose(o.box.size_xyz_m, size)
        want = Rotation.from_euler("z", yaw_tf + yaw)
        err = Rotation.from_quat(o.box.quat_xyzw) * want.inv()
        assert min(err.magnitude(), (err * Rotation.from_euler("z", math.pi)).magnitude()) < 1e-6
