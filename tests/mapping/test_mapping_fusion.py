import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.mapping import FusionWeighting, InstanceFuser, MapParams
from semantic_map.mapping.fusion import inverse3


def test_forty_sightings_of_one_monitor_make_one_monitor():
    rng = np.random.default_rng(3)
    fuser = InstanceFuser(MapParams(fusion_weighting=FusionWeighting.UNIFORM))
    pts = np.array([1.0, 2.0, 0.8]) + rng.normal(0.0, 0.05, (40, 3))
    ids = {fuser.fuse("monitor", *map(float, p), 0.9, float(k))[0].id for k, p in enumerate(pts)}
    assert ids == {0}
    (track,) = fuser.tracks.values()
    assert track.sightings == 40
    np.testing.assert_allclose(track.position, pts.mean(axis=0), rtol=0, atol=1e-12)
    assert (track.first_stamp, track.last_stamp) == (0.0, 39.0)


def test_score_weighted_running_mean_is_exact():
    rng = np.random.default_rng(4)
    fuser = InstanceFuser(MapParams())  # SCORE weighting is the default
    pts = np.array([0.0, 0.0, 1.0]) + rng.normal(0.0, 0.05, (25, 3))
    scores = rng.uniform(0.2, 1.0, 25)
    scores[3] = 0.0  # floored at min_weight
    for p, s in zip(pts, scores, strict=True):
        track, _ = fuser.fuse("mug", *map(float, p), float(s), 1.0)
    weights = np.maximum(scores, MapParams().min_weight)
    np.testing.assert_allclose(track.position, np.average(pts, axis=0, weights=weights), atol=1e-12)
    assert track.max_score == pytest.approx(scores.max())
    assert track.mean_score == pytest.approx(scores.mean())
    assert track.weight == pytest.approx(weights.sum())


def test_objects_beyond_the_gate_stay_apart_and_labels_never_mix():
    fuser = InstanceFuser(MapParams(fusion_gate_m=0.4))
    a, new_a = fuser.fuse("chair", 0.0, 0.0, 0.0)
    b, new_b = fuser.fuse("chair", 0.41, 0.0, 0.0)
    c, new_c = fuser.fuse("desk", 0.0, 0.0, 0.0)
    assert new_a and new_b and new_c and len({a.id, b.id, c.id}) == 3
    d, new_d = fuser.fuse("chair", 0.3, 0.0, 0.0)  # nearer to b (0.11) than to a (0.3)
    assert not new_d and d.id == b.id


def test_per_label_gate_override():
    fuser = InstanceFuser(MapParams(fusion_gate_m=0.4, label_gate_m={"dining_table": 1.0}))
    t1, _ = fuser.fuse("dining_table", 0.0, 0.0, 0.75)
    t2, created = fuser.fuse("dining_table", 0.8, 0.0, 0.75)
    assert not created and t2.id == t1.id
    fuser.fuse("chair", 0.0, 0.0, 0.0)
    _, created = fuser.fuse("chair", 0.8, 0.0, 0.0)
    assert created


def test_inverse_covariance_fusion_matches_linear_algebra():
    fuser = InstanceFuser(MapParams(fusion_weighting=FusionWeighting.INVERSE_COVARIANCE, default_sigma_m=0.1))
    covs = [np.diag([0.01, 0.04, 0.09]), np.array([[0.02, 0.005, 0], [0.005, 0.01, 0], [0, 0, 0.03]]), None]
    pts = [np.array([1.0, 1.0, 0.0]), np.array([1.1, 0.9, 0.05]), np.array([0.95, 1.05, -0.02])]
    info = np.zeros((3, 3))
    vec = np.zeros(3)
    for p, c in zip(pts, covs, strict=True):
        cov = np.eye(3) * 0.01 if c is None else c
        info += np.linalg.inv(cov)
        vec += np.linalg.inv(cov) @ p
        track, _ = fuser.fuse("box", *map(float, p), 1.0, 0.0, None if c is None else tuple(c.ravel()))
    np.testing.assert_allclose(track.position, np.linalg.solve(info, vec), atol=1e-12)
    with pytest.raises(InputError, match=r"singular|non-positive"):
        fuser.fuse("box", 1.0, 1.0, 0.0, 1.0, 0.0, (1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0))


def test_inverse3():
    m = np.array([[4.0, 1.0, 0.5], [0.3, 3.0, 0.2], [0.1, 0.7, 2.0]])
    np.testing.assert_allclose(np.array(inverse3(list(m.ravel()))).reshape(3, 3), np.linalg.inv(m), atol=1e-14)
