"""The committed datasets/tabletop: format, counts, truth consistency, and features that carry physics."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from semantic_map.sim.tabletop.objects import adjectives_of, build_catalogue
from semantic_map.tabletop_data import NEITHER, Axis, answer_pattern, load_tabletop_dataset, relation_axis
from semantic_map.vocabulary import load_tabletop_vocabulary

DIR = Path(__file__).resolve().parents[2] / "datasets" / "tabletop"
pytestmark = pytest.mark.skipif(not (DIR / "manifest.json").exists(), reason="datasets/tabletop not generated")
VOCAB = load_tabletop_vocabulary()


@pytest.fixture(scope="module")
def ds():  # type: ignore[no-untyped-def]
    return load_tabletop_dataset(DIR)


def test_counts_and_labels(ds) -> None:  # type: ignore[no-untyped-def]
    assert [o.id for o in ds.objects] == list(range(60))
    assert Counter(o.noun for o in ds.objects) == {n: 10 for n in VOCAB.nouns}
    assert Counter(o.split for o in ds.objects) == {"train": 45, "test": 15}
    cat = {s.id: s for s in build_catalogue(int(ds.manifest["seed"]))}
    for o in ds.objects:  # labels are those of the documented rule applied to the physical properties
        assert o.noun == cat[o.id].noun and dict(o.adjectives) == adjectives_of(cat[o.id])
    assert Counter(f.relation for f in ds.formations) == {r: 100 for r in VOCAB.spatial_relations}
    train = {o.id for o in ds.objects if o.split == "train"}
    assert all(f.first in train and f.second in train and f.first != f.second for f in ds.formations)
    canonical = [s for s in ds.scenes if s.canonical]
    assert [len(s.objects) for s in canonical] == [3, 3, 4, 5, 6]
    assert sum(len(s.pairs) for s in canonical) == 37
    assert sum(q.scene.startswith("canonical_") for q in ds.queries) >= 100
    c = ds.manifest["counts"]
    assert c["formations"]["kept"] == len(ds.formations) and c["queries"] == len(ds.queries)


def test_physics_prior_nothing_stays_on_a_ball(ds) -> None:  # type: ignore[no-untyped-def]
    noun = {o.id: o.noun for o in ds.objects}
    assert not [f for f in ds.formations if f.relation == "on" and noun[f.second] == "ball"]
    assert not [f for f in ds.formations if f.relation == "below" and noun[f.first] == "ball"]
    per = ds.manifest["counts"]["formations_per_relation"]
    assert per["on"]["discarded"] > 0 and per["below"]["discarded"] > 0


def test_formations_carry_the_truth_on_every_axis(ds) -> None:  # type: ignore[no-untyped-def]
    margin, slack = 0.04, 0.02  # the truth's margins; perceived centres are within a few mm of the true ones
    other_axis_active = 0
    for f in ds.formations:
        assert f.axes[relation_axis(f.relation)] == f.relation
        if f.axes[Axis.VERTICAL] != NEITHER:
            assert f.axes[Axis.LATERAL] == NEITHER and f.axes[Axis.DEPTH] == NEITHER
            continue
        for axis, k, (pos, neg) in ((Axis.LATERAL, 1, ("left", "right")), (Axis.DEPTH, 0, ("behind", "in_front_of"))):
            d = float(f.features[k])
            if abs(abs(d) - margin) > slack:
                assert f.axes[axis] == (pos if d > margin else neg if d < -margin else NEITHER), (f, axis, d)
        other_axis_active += len(f.relations) - 1
    assert other_axis_active > 100  # many side-by-side pairs also stand in front or behind (and vice versa)


def test_scene_truth_and_query_answers_are_consistent(ds) -> None:  # type: ignore[no-untyped-def]
    scenes = {s.id: s for s in ds.scenes}
    for s in ds.scenes:
        test = {o.id for o in ds.objects if o.split == "test"}
        assert {o.id for o in s.objects} <= test
        for p in s.pairs:
            if p.axes[Axis.VERTICAL] != NEITHER:
                assert p.axes[Axis.LATERAL] == NEITHER and p.axes[Axis.DEPTH] == NEITHER
            assert np.allclose(p.features[:3], -p.features_reversed[:3])
            assert np.array_equal(p.features[3:69], p.features_reversed[69:])
    assert any(s.holds(a, "on", b) for s in ds.scenes for a in s.nouns for b in s.nouns if a != b)
    for q in ds.queries:
        s = scenes[q.scene]
        assert q.answer == answer_pattern(s.nouns, s.holds, q.first, q.relation, q.second, q.asked)
    assert 0 < sum(not q.answer for q in ds.queries) < len(ds.queries)


def test_features_carry_the_physics(ds) -> None:  # type: ignore[no-untyped-def]
    E = {o.id: o.entity for o in ds.objects}
    for e in E.values():
        for lo, hi in ((6, 26), (26, 46), (46, 66)):
            assert e[lo:hi].sum() == pytest.approx(1.0, abs=1e-5)

    def group(key: str, value: str) -> np.ndarray:
        return np.array([E[o.id] for o in ds.objects if o.adjectives[key] == value])

    assert group("noisy|silent", "noisy")[:, 66].min() > group("noisy|silent", "silent")[:, 66].max()
    assert group("tall|short", "tall")[:, 4].min() > group("tall|short", "short")[:, 4].max()
    hard, soft = group("hard|soft", "hard"), group("hard|soft", "soft")
    assert np.median(hard[:, 81]) > np.median(soft[:, 81])  # impact peak of the index-finger force
    assert np.median(soft[:, 85]) > np.median(hard[:, 85])  # the fingers close further into soft objects
    balls = np.array([E[o.id] for o in ds.objects if o.noun == "ball"])
    boxes = np.array([E[o.id] for o in ds.objects if o.noun == "box"])
    assert balls[:, 63:66].sum(axis=1).min() > 0.5 > boxes[:, 63:66].sum(axis=1).max()
    moved = np.array([o.effects["move_left"][:3] for o in ds.objects if o.noun != "ball"])
    assert np.allclose(moved[:, 1], 0.10, atol=0.03) and np.all(np.abs(moved[:, 0]) < 0.03)
    pushed = np.array([o.effects["push_forward"][0] for o in ds.objects])
    assert np.all(pushed > 0.03)


LARGE = DIR.parent / "tabletop_large"


@pytest.mark.skipif(not (LARGE / "manifest.json").exists(), reason="datasets/tabletop_large not generated")
def test_the_large_dataset_is_the_catalogue_of_50_per_noun() -> None:
    big = load_tabletop_dataset(LARGE)
    n = big.manifest["parameters"]["objects_per_noun"]
    assert n == 50 and [o.id for o in big.objects] == list(range(300))
    cat = {s.id: s for s in build_catalogue(int(big.manifest["seed"]), objects_per_noun=n)}
    for o in big.objects:  # the manifest's size rebuilds the catalogue: nouns, splits and the rule's labels
        spec = cat[o.id]
        assert o.noun == spec.noun and o.split == spec.split and dict(o.adjectives) == adjectives_of(spec)
    assert Counter(o.split for o in big.objects) == {"train": 225, "test": 75}
    assert Counter(f.relation for f in big.formations) == {r: 100 for r in VOCAB.spatial_relations}
    train = {o.id for o in big.objects if o.split == "train"}
    assert all(f.first in train and f.second in train for f in big.formations)
