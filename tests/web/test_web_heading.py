"""Heading invariance of the noun and adjective evidence, and the nouns' shared calibration law."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semantic_map.errors import InputError, SemanticMapError
from semantic_map.tabletop_data import load_tabletop_dataset
from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web import ConceptDetectors, SceneEvidence
from semantic_map.web.heading import AzimuthFeatures, azimuth_spectrum, heading_invariant

VOC = load_tabletop_vocabulary()
A0, A1 = VOC.entity_blocks["normal_azimuth_hist"]


def _histograms(rng: np.random.Generator, n: int, bins: int = 20) -> np.ndarray:
    h = rng.random((n, bins)) ** 3
    return h / h.sum(axis=1, keepdims=True)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 19))
def test_spectrum_is_invariant_to_a_turn_by_whole_bins(seed: int, shift: int) -> None:
    h = _histograms(np.random.default_rng(seed), 3)
    np.testing.assert_allclose(azimuth_spectrum(np.roll(h, shift, axis=1)), azimuth_spectrum(h), atol=1e-12)


def test_spectrum_tells_one_face_from_two_opposite_faces_and_from_an_even_spread() -> None:
    one, two, even = np.zeros(20), np.zeros(20), np.full(20, 1 / 20)
    one[3] = 1.0
    two[[3, 13]] = 0.5
    s = azimuth_spectrum(np.stack([one, two, even]))
    assert s.shape == (3, 10)
    np.testing.assert_allclose(s[0], 1.0)  # a single peak has every harmonic
    np.testing.assert_allclose(s[1, 1::2], 1.0, atol=1e-12)  # opposite faces: the even harmonics only
    np.testing.assert_allclose(s[1, 0::2], 0.0, atol=1e-12)
    np.testing.assert_allclose(s[2], 0.0, atol=1e-12)  # an even spread has none


def test_heading_invariant_modes() -> None:
    rng = np.random.default_rng(1)
    x = rng.random((4, VOC.entity_length))
    x[:, A0:A1] = _histograms(rng, 4)
    same, drop = heading_invariant(x, (A0, A1), "histogram")
    np.testing.assert_array_equal(same, x)
    assert drop.size == 0
    unchanged, drop = heading_invariant(x, (A0, A1), AzimuthFeatures.NONE)
    np.testing.assert_array_equal(unchanged, x)
    np.testing.assert_array_equal(drop, np.arange(A0, A1))
    spec, drop = heading_invariant(x, (A0, A1), "spectrum")
    k = (A1 - A0) // 2
    np.testing.assert_allclose(spec[:, A0 : A0 + k], azimuth_spectrum(x[:, A0:A1]))
    np.testing.assert_array_equal(drop, np.arange(A0 + k, A1))
    outside = np.r_[0:A0, A1 : VOC.entity_length]
    np.testing.assert_array_equal(spec[:, outside], x[:, outside])
    with pytest.raises(InputError, match=r"got 'sideways'"):
        heading_invariant(x, (A0, A1), "sideways")
    with pytest.raises(InputError, match="azimuth must be one of"):
        ConceptDetectors(azimuth="sideways")


@pytest.fixture(scope="module")
def dataset():  # type: ignore[no-untyped-def]
    try:
        return load_tabletop_dataset()
    except (SemanticMapError, OSError) as exc:
        pytest.skip(f"committed tabletop dataset unavailable: {exc}")


def _fit(dataset, **kwargs: object) -> ConceptDetectors:  # type: ignore[no-untyped-def]
    train = [o for o in dataset.objects if o.split == "train"]
    return ConceptDetectors(**kwargs).fit(train, dataset.formations)  # type: ignore[arg-type]


def _turned(dataset, shift: int) -> tuple[SceneEvidence, SceneEvidence]:  # type: ignore[no-untyped-def]
    """A scene's evidence and the same with every object's azimuth histogram turned by ``shift`` bins."""
    scene = dataset.scenes[3]
    ev = SceneEvidence.from_scene(scene)
    ent = ev.entity.copy()
    ent[:, A0:A1] = np.roll(ent[:, A0:A1], shift, axis=1)
    return ev, SceneEvidence(ev.object_ids, ent, ev.pair_features)


@pytest.mark.parametrize("mode", ["none", "spectrum"])
def test_turning_objects_leaves_noun_and_adjective_evidence_unchanged(dataset, mode: str) -> None:  # type: ignore[no-untyped-def]
    det = _fit(dataset, azimuth=mode)
    ev, turned = _turned(dataset, 4)
    a, b = det.unaries(ev), det.unaries(turned)
    np.testing.assert_allclose(b.noun, a.noun, atol=1e-9)
    np.testing.assert_allclose(b.adjective, a.adjective, atol=1e-9)


def test_the_robot_frame_histogram_changes_with_heading(dataset) -> None:  # type: ignore[no-untyped-def]
    det = _fit(dataset, azimuth="histogram")
    ev, turned = _turned(dataset, 4)
    assert np.abs(det.unaries(turned).noun - det.unaries(ev).noun).max() > 1e-3


def test_default_drops_the_azimuth_columns(dataset) -> None:  # type: ignore[no-untyped-def]
    det = _fit(dataset)
    assert det.azimuth is AzimuthFeatures.NONE
    assert not np.isin(np.arange(A0, A1), det.entity_columns_).any()
    assert np.isin(np.arange(A0, A1), _fit(dataset, azimuth="histogram").entity_columns_).all()


def test_shared_noun_law_keeps_the_nearest_prototype_most_probable(dataset) -> None:  # type: ignore[no-untyped-def]
    """Objects far from every prototype (a badly seen one in clutter): under the prototype noun detector's shared
    law the noun unary ranks the nouns by prototype distance; one law per noun need not."""
    rng = np.random.default_rng(7)
    objs = [o for o in dataset.objects if o.split == "test"]
    x = np.stack([np.asarray(o.entity, dtype=np.float64) for o in objs])
    # five wild views of the same objects (per-noun laws reorder only a few of them: one or two per view)
    x = np.concatenate([x] + [x + rng.normal(0.0, 1.0, x.shape) * x.std(axis=0) for _ in range(5)])
    ids = tuple(range(len(x)))
    ev = SceneEvidence(ids, x, np.zeros((len(x), len(x), VOC.spatial_length)))
    disagree = []
    for shared in (True, False):
        fam = {
            "nouns": {"normalisation": "two_sigma", "clip": 0.75, "shared_calibration": shared},
        }
        det = _fit(dataset, families=fam)  # the prototype noun detector, shared law or one per noun
        noun = det.unaries(ev).noun
        dist = det.nouns_.distances(det._entity(x))
        disagree.append(int((noun.argmax(axis=1) != dist.argmin(axis=1)).sum()))
    assert disagree[0] == 0
    assert disagree[1] > 0
