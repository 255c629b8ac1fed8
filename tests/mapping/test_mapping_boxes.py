"""Box fusion: same-type neighbours stay apart, one object seen from many sides stays one, the fused box,
boxless regression, and the overlap score's geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from semantic_map.errors import InputError
from semantic_map.mapping.boxes import box_score, quat_matrix
from semantic_map.mapping.fusion import InstanceFuser
from semantic_map.mapping.params import MapParams
from semantic_map.records import Box3D


def _seen(centres, size, n, rng, *, noise_m=0.03, jitter=0.1, yaw=0.0, yaw_sd_deg=5.0, flip=True):
    """Each object seen ``n`` times, shuffled: centre noise per axis, size jitter, orientation jitter."""
    out = []
    for i in rng.permutation(np.repeat(np.arange(len(centres)), n)):
        c = np.asarray(centres[i]) + rng.normal(0, noise_m, 3)
        s = np.asarray(size) * (1 + rng.uniform(-jitter, jitter, 3))
        sd = math.radians(yaw_sd_deg)
        rot = Rotation.from_euler("xyz", (rng.normal(0, sd / 3), rng.normal(0, sd / 3), yaw + rng.normal(0, sd)))
        if flip and rng.random() < 0.5:
            rot = rot * Rotation.from_euler("z", math.pi)  # the same box, reported turned by a half turn
        out.append((int(i), Box3D(tuple(c), tuple(s), tuple(rot.as_quat()))))
    return out


def _fuse(label, seen, params=None):
    f = InstanceFuser(params or MapParams())
    owner = {}
    for k, (i, b) in enumerate(seen):
        t, _ = f.fuse(label, *b.center_xyz, 0.9, float(k), None, b)
        owner.setdefault(t.id, set()).add(i)
    return f, owner


def _p90(f, centres):
    return float(np.percentile([min(math.dist(t.position, c) for t in f.tracks.values()) for c in centres], 90))


def test_a_row_of_touching_chairs_stays_six():
    centres = [(0.5 * k, 0.0, 0.43) for k in range(6)]
    f, owner = _fuse("chair", _seen(centres, (0.5, 0.5, 0.86), 40, np.random.default_rng(1)))
    assert len(f.tracks) == 6
    assert all(len(v) == 1 for v in owner.values())  # no track took sightings of two chairs
    assert _p90(f, centres) < 0.10


def test_bottles_fuse_under_the_radius_gate_without_boxes():
    # the same shelf without boxes: the default 0.4 m gate is what fused same-type neighbours
    f = InstanceFuser(MapParams())
    for _i, b in _seen([(0.2 * k, 0.0, 1.0) for k in range(6)], (0.08, 0.08, 0.25), 40, np.random.default_rng(2)):
        f.fuse("bottle", *b.center_xyz)
    assert len(f.tracks) < 6


def test_bottles_twenty_centimetres_apart_stay_one_each():
    centres = [(0.2 * k, 0.0, 1.0) for k in range(6)]
    f, owner = _fuse("bottle", _seen(centres, (0.08, 0.08, 0.25), 40, np.random.default_rng(2)))
    assert len(f.tracks) == 6
    assert all(len(v) == 1 for v in owner.values())
    assert _p90(f, centres) < 0.10


def test_one_monitor_seen_from_forty_poses_is_one_object_with_its_box():
    rng = np.random.default_rng(3)
    yaw = 0.3
    f, _ = _fuse("monitor", _seen([(1.0, 2.0, 0.97)], (0.56, 0.2, 0.45), 40, rng, yaw=yaw))
    assert len(f.tracks) == 1
    t = next(iter(f.tracks.values()))
    assert math.dist(t.position, (1.0, 2.0, 0.97)) < 0.03
    assert t.box is not None
    assert np.allclose([2 * h for h in t.box.half], (0.56, 0.2, 0.45), rtol=0.05)
    # orientation: the true one up to the box's half-turn symmetry
    err = Rotation.from_quat(t.box.quat_xyzw) * Rotation.from_euler("z", yaw).inv()
    angle = min(err.magnitude(), (err * Rotation.from_euler("z", math.pi)).magnitude())
    assert angle < math.radians(3)


def test_the_fused_orientation_is_scipys_mean():
    rng = np.random.default_rng(4)
    rots = Rotation.from_euler("xyz", rng.normal(0, 0.1, (30, 3))) * Rotation.from_euler("z", 0.7)
    f = InstanceFuser(MapParams(fusion_weighting="uniform"))
    for q in rots.as_quat():
        f.fuse("desk", 0, 0, 0, 1.0, 0.0, None, Box3D((0, 0, 0), (1.6, 0.8, 0.75), tuple(q)))
    (t,) = f.tracks.values()
    assert t.box is not None
    assert (Rotation.from_quat(t.box.quat_xyzw) * rots.mean().inv()).magnitude() < 1e-6


def test_boxless_detections_keep_the_gate():
    f = InstanceFuser(MapParams(fusion_gate_m=0.4))
    f.fuse("mug", 0.0, 0.0, 0.0)
    f.fuse("mug", 0.39, 0.0, 0.0)  # within the gate: fused
    f.fuse("mug", 1.0, 0.0, 0.0)  # beyond it: new
    assert len(f.tracks) == 2 and all(t.box is None for t in f.tracks.values())


def test_boxed_detections_ignore_the_gate():
    # 0.3 m apart, boxes 0.2 m: apart, so two, though within the 0.4 m gate; overlapping boxes 1 m wide
    # 0.9 m apart fuse, though beyond it
    f = InstanceFuser(MapParams(fusion_gate_m=0.4))
    f.fuse("mug", 0, 0, 0, box=Box3D((0, 0, 0), (0.2, 0.2, 0.2)))
    f.fuse("mug", 0.3, 0, 0, box=Box3D((0.3, 0, 0), (0.2, 0.2, 0.2)))
    f.fuse("desk", 0, 0, 0, box=Box3D((0, 0, 0), (2.0, 1.0, 0.8)))
    f.fuse("desk", 0.9, 0, 0, box=Box3D((0.9, 0, 0), (2.0, 1.0, 0.8)))
    assert sorted(t.label for t in f.tracks.values()) == ["desk", "mug", "mug"]


def test_a_boxed_detection_joins_a_boxless_object_within_the_gate():
    f = InstanceFuser()
    f.fuse("mug", 0, 0, 0)
    t, new = f.fuse("mug", 0.1, 0, 0, box=Box3D((0.1, 0, 0), (0.1, 0.1, 0.1)))
    assert not new and t.box is not None


def test_touching_and_separated_boxes_score_zero():
    eye = quat_matrix((0, 0, 0, 1))
    h = (0.25, 0.25, 0.25)
    assert box_score(0.5, 0, 0, h, eye, list(h), eye) == 0.0  # touching
    assert box_score(0.25, 0, 0, h, eye, list(h), eye) == pytest.approx(1 / 3)  # half overlap: 0.5 / 1.5
    # a 45° turned thin slab beside a cube: the bounding-box bound overlaps, the separating axis says apart
    q = Rotation.from_euler("z", -math.pi / 4).as_quat()  # long axis across the diagonal to the cube
    slab = (0.5, 0.02, 0.25)
    assert box_score(0.3, 0.3, 0.0, slab, quat_matrix(tuple(q)), list(h), eye) == 0.0


_size = st.floats(0.02, 1.0)
_coord = st.floats(-2.0, 2.0)


def _separation(
    ma: np.ndarray, mb: np.ndarray, sa: tuple[float, ...], sb: tuple[float, ...], d: np.ndarray, min_axis: float
) -> float:
    """The separating-axis theorem's oracle: the largest gap |axis · d| − projected half-extents over the 15
    axes (face normals of both boxes, edge cross products longer than ``min_axis``); < 0: they overlap on
    every axis. ``ma``, ``mb`` are the boxes' rotation matrices, ``sa``, ``sb`` their sizes, ``d`` centre b − a."""
    gap = -math.inf
    for ax in [*ma.T, *mb.T] + [np.cross(u, v) for u in ma.T for v in mb.T]:
        n = np.linalg.norm(ax)
        if n < min_axis:
            continue
        ax = ax / n
        r = sum(abs(ax @ ma[:, k]) * sa[k] / 2 + abs(ax @ mb[:, k]) * sb[k] / 2 for k in range(3))
        gap = max(gap, abs(ax @ d) - r)
    return gap


@settings(max_examples=300, deadline=None)
@given(ca=st.tuples(_coord, _coord, _coord), sa=st.tuples(_size, _size, _size),
       cb=st.tuples(_coord, _coord, _coord), sb=st.tuples(_size, _size, _size),
       ya=st.floats(-math.pi, math.pi), yb=st.floats(-math.pi, math.pi))  # fmt: skip
def test_two_boxes_that_do_not_overlap_stay_two(ca, sa, cb, sb, ya, yb):
    qa = tuple(Rotation.from_euler("z", ya).as_quat())
    qb = tuple(Rotation.from_euler("z", yb).as_quat())
    a, b = Box3D(ca, sa, qa), Box3D(cb, sb, qb)
    # overlap by the separating-axis theorem, computed here independently (numpy, all 15 axes)
    ra, rb = Rotation.from_quat(qa).as_matrix(), Rotation.from_quat(qb).as_matrix()
    if _separation(ra, rb, sa, sb, np.subtract(cb, ca), min_axis=1e-9) < -1e-9:
        return
    for params in (MapParams(box_position_tolerance_m=0.0), MapParams()):
        f = InstanceFuser(params)
        f.fuse("bottle", *ca, box=a)
        f.fuse("bottle", *cb, box=b)
        tol = params.box_position_tolerance_m
        # the default tolerance lets boxes thinner than 2 tol along the separating axis fuse when near
        thin = min(sa) <= 2 * tol or min(sb) <= 2 * tol
        if tol == 0.0 or not thin:
            assert len(f.tracks) == 2


_angle = st.floats(-math.pi, math.pi)


@settings(max_examples=400, deadline=None)
@given(d=st.tuples(_coord, _coord, _coord), sa=st.tuples(_size, _size, _size), sb=st.tuples(_size, _size, _size),
       ea=st.tuples(_angle, _angle, _angle), eb=st.tuples(_angle, _angle, _angle))  # fmt: skip
def test_the_score_is_zero_exactly_for_boxes_apart(d, sa, sb, ea, eb):
    """Any orientations (the score's shortcuts for near and far centres included): zero when an axis of the
    separating-axis theorem (computed here with numpy) keeps the boxes apart, positive when none does."""
    ra, rb = Rotation.from_euler("xyz", ea), Rotation.from_euler("xyz", eb)
    gap = _separation(ra.as_matrix(), rb.as_matrix(), sa, sb, np.asarray(d), min_axis=1e-6)
    if abs(gap) < 1e-6:
        return  # touching within rounding: either answer is right
    half_a = (sa[0] / 2, sa[1] / 2, sa[2] / 2)
    score = box_score(*d, half_a, quat_matrix(tuple(ra.as_quat())), [v / 2 for v in sb],
                      quat_matrix(tuple(rb.as_quat())))  # fmt: skip
    assert (score == 0.0) == (gap > 0.0)


def test_partial_views_of_a_big_object_stay_that_object():
    # a 2 m conference table seen whole, then its ends seen alone (a 0.3 x 0.6 x 0.5 m box 0.8 m from its
    # centre: IoU 0.06, too far for the centre rule); a second table touching it end to end stays two
    f = InstanceFuser()
    table = (2.0, 1.0, 0.75)
    for _ in range(5):
        f.fuse("conference_table", 0.0, 0.0, 0.375, box=Box3D((0.0, 0.0, 0.375), table))
        f.fuse("conference_table", 2.0, 0.0, 0.375, box=Box3D((2.0, 0.0, 0.375), table))
    assert len(f.tracks) == 2
    for x in (-0.8, 0.8, 1.2, 2.8):
        f.fuse("conference_table", x, 0.1, 0.4, box=Box3D((x, 0.1, 0.4), (0.3, 0.6, 0.5)))
    assert len(f.tracks) == 2
    assert sorted(t.sightings for t in f.tracks.values()) == [7, 7]
    for t, x in zip(sorted(f.tracks.values(), key=lambda t: t.x), (0.0, 2.0), strict=True):
        # a part moves neither the fused position nor the fused box: they are the whole views'
        assert t.position == pytest.approx((x, 0.0, 0.375)) and t.box is not None
        assert t.box.half == pytest.approx([1.0, 0.5, 0.375])


def test_box_params_are_validated():
    with pytest.raises(InputError, match="box_iou_threshold"):
        MapParams(box_iou_threshold=0.0)
    with pytest.raises(InputError, match=r"box_containment_threshold must lie in \(0, 1\], got 1.5"):
        MapParams(box_containment_threshold=1.5)
    with pytest.raises(InputError, match="box_position_tolerance_m"):
        MapParams(box_position_tolerance_m=-0.1)


def test_box3d_is_validated():
    with pytest.raises(InputError, match="size_xyz_m"):
        Box3D((0, 0, 0), (0.1, 0.0, 0.1))
    with pytest.raises(InputError, match="quat_xyzw"):
        Box3D((0, 0, 0), (0.1, 0.1, 0.1), (0, 0, 0, 0))
    assert Box3D((0, 0, 0), (1, 1, 1), (0, 0, 0, -2)).quat_xyzw == (0.0, 0.0, 0.0, 1.0)


def _boxed_map():
    from semantic_map import Detection, SemanticMap

    smap = SemanticMap()
    rng = np.random.default_rng(5)
    for i, b in _seen([(0.5 * k, 0.0, 0.43) for k in range(3)], (0.5, 0.5, 0.86), 10, rng):
        smap.add(Detection("chair", b.center_xyz, 0.9, float(i), box=b))
    smap.add(Detection("mug", (2.0, 0.0, 0.8), 0.8, 1.0))  # boxless
    return smap


def test_json_round_trip_with_boxes():
    from semantic_map import SemanticMap

    smap = _boxed_map()
    text = smap.to_json()
    doc = __import__("json").loads(text)
    assert doc["format"] == "semantic_map.map/2"
    chairs = [o for o in doc["objects"] if o["label"] == "chair"]
    assert len(chairs) == 3 and all(o["box"] and np.allclose(o["box"]["size_m"], (0.5, 0.5, 0.86), rtol=0.08)
                                    for o in chairs)  # fmt: skip
    assert [o["box"] for o in doc["objects"] if o["label"] == "mug"] == [None]
    back = SemanticMap.from_json(text)
    assert back.to_json() == text
    assert [o.box for o in back.objects] == [o.box for o in smap.objects]
    # fusion goes on where it stopped: a new sighting lands in the same chair
    from semantic_map import Detection

    b = smap.objects[0].box
    assert b is not None
    assert back.add(Detection("chair", b.center_xyz, 0.9, 99.0, box=b)) == smap.objects[0].id


def test_a_version_1_map_is_read():
    import json

    from semantic_map import SemanticMap

    smap = SemanticMap()
    from semantic_map import Detection

    smap.add(Detection("mug", (2.0, 0.0, 0.8), 0.8, 1.0))
    doc = json.loads(smap.to_json())
    doc["format"] = "semantic_map.map/1"
    for o in doc["objects"]:
        del o["box"]
    back = SemanticMap.from_json(json.dumps(doc))
    assert [o.position for o in back.objects] == [(2.0, 0.0, 0.8)] and back.objects[0].box is None
