"""Relation detectors and web cliques learned from every formation's truth on all three axes."""

from __future__ import annotations

from types import MappingProxyType

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.tabletop_data import NEITHER, Axis, Formation, TabletopObject
from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web import ConceptDetectors, ConceptWeb, SceneEvidence, TrainingFormation, TrainingObject

VOC = load_tabletop_vocabulary()
MARGIN = 0.04  # the truth's margin (sim/tabletop/relations.py RelationConfig)


def _objects(rng: np.random.Generator) -> list[TabletopObject]:
    out = []
    for k in range(24):
        noun = VOC.nouns[k % len(VOC.nouns)]
        adj = {f"{p[0]}|{p[1]}": p[(k // (i + 1)) % 2] for i, p in enumerate(VOC.adjective_pairs)}
        entity = rng.normal(0.0, 0.1, VOC.entity_length)
        effects = {v: rng.normal(0.0, 0.1, VOC.effect_length) for v in VOC.verbs}
        out.append(TabletopObject(k, noun, MappingProxyType(adj), "train", entity, MappingProxyType(effects)))
    return out


def _truth(d: np.ndarray, stacked: bool) -> dict[Axis, str]:
    if stacked:
        return {Axis.VERTICAL: "on" if d[2] > 0 else "below", Axis.LATERAL: NEITHER, Axis.DEPTH: NEITHER}
    lat = "left" if d[1] > MARGIN else "right" if d[1] < -MARGIN else NEITHER
    dep = "in_front_of" if d[0] < -MARGIN else "behind" if d[0] > MARGIN else NEITHER
    return {Axis.VERTICAL: NEITHER, Axis.LATERAL: lat, Axis.DEPTH: dep}


def _formations(rng: np.random.Generator, objects: list[TabletopObject]) -> list[Formation]:
    """Designed pairs stand at least 15 cm apart on their own axis, anywhere within +-18 cm on the other;
    stacks sit within 1 cm. Only the other-axis offsets of side-by-side pairs show where 4 cm lies."""
    out = []
    for k in range(240):
        rel = VOC.spatial_relations[k % 6]
        a, b = objects[(3 * k) % 24], objects[(5 * k + 1) % 24]
        sign = 1.0 if rel in ("on", "left", "behind") else -1.0
        if rel in ("on", "below"):
            d = np.array([*rng.uniform(-0.01, 0.01, 2), sign * 0.08])
        elif rel in ("left", "right"):
            d = np.array([rng.uniform(-0.18, 0.18), sign * rng.uniform(0.15, 0.3), rng.uniform(-0.02, 0.02)])
        else:
            d = np.array([sign * rng.uniform(0.15, 0.3), rng.uniform(-0.18, 0.18), rng.uniform(-0.02, 0.02)])
        features = np.concatenate([d, rng.normal(0.0, 0.1, VOC.spatial_length - 3)])
        out.append(Formation(a.id, b.id, rel, features, _truth(d, rel in ("on", "below"))))
    return out


@pytest.fixture(scope="module")
def training() -> tuple[list[TabletopObject], list[Formation]]:
    rng = np.random.default_rng(3)
    objects = _objects(rng)
    return objects, _formations(rng, objects)


def _depth_decision(det: ConceptDetectors, dx_m: float) -> str:
    """The depth state the unaries alone decide for a pair side by side (12 cm apart) at depth offset dx."""
    d = np.array([dx_m, 0.12, 0.0])
    pf = np.zeros((2, 2, VOC.spatial_length))
    pf[0, 1, :3], pf[1, 0, :3] = d, -d
    u = det.unaries(SceneEvidence((0, 1), np.zeros((2, VOC.entity_length)), pf))
    return ("in_front_of", "behind", NEITHER)[int(np.argmax(u.relation["depth"][0, 1]))]


def test_relation_calibration_learns_the_depth_margin_from_side_by_side_pairs(training) -> None:  # type: ignore[no-untyped-def]
    objects, formations = training
    det = ConceptDetectors().fit(objects, formations)
    # 7 cm is beyond the 4 cm margin, 2 cm within it; designed "in front" pairs stand >= 15 cm apart: only
    # the depth truth of the left/right formations tells where "in front" begins
    assert _depth_decision(det, -0.07) == "in_front_of"
    assert _depth_decision(det, 0.07) == "behind"
    assert _depth_decision(det, -0.02) == NEITHER and _depth_decision(det, 0.02) == NEITHER
    # the designed labels alone: the only depth non-members are the stacks (within 1 cm), so a side-by-side
    # pair 2 cm apart in depth already reads "in front"
    designed = ConceptDetectors(formation_labels="designed").fit(objects, formations)
    assert _depth_decision(designed, -0.02) == "in_front_of"


def test_detectors_count_every_true_relation_as_membership(training) -> None:  # type: ignore[no-untyped-def]
    _, formations = training
    proto, member, known = ConceptDetectors()._relation_labels(formations)
    rels = VOC.spatial_relations
    for f, p, m in zip(formations, proto, member, strict=True):
        assert {r for r, x in zip(rels, m, strict=True) if x} == set(f.relations)
        assert {r for r, x in zip(rels, p, strict=True) if x} == {f.relation}
    assert known[~np.array([f.relation in ("on", "below") for f in formations])].all()
    stacked = np.array([f.relation in ("on", "below") for f in formations])
    horizontal = np.array([r not in ("on", "below") for r in rels])
    assert known[np.ix_(stacked, horizontal)].sum() == 0 and known[:, ~horizontal].all()  # stacks: no horizontal
    assert ConceptDetectors(stacked_negatives=True)._relation_labels(formations)[2].all()
    proto_a, member_a, _ = ConceptDetectors(prototype_labels="axes")._relation_labels(formations)
    assert np.array_equal(proto_a, member_a)
    proto_d, member_d, known_d = ConceptDetectors(formation_labels="designed")._relation_labels(formations)
    assert np.array_equal(proto_d, proto) and np.array_equal(member_d, proto) and not known_d.all()


def test_web_counts_formations_on_every_axis_by_their_truth() -> None:
    axes = {"vertical": NEITHER, "lateral": "left", "depth": "in_front_of"}
    f = TrainingFormation("box", "left", "cup", axes)
    web = ConceptWeb(augment_inverse=False).fit([TrainingObject("box", ()), TrainingObject("cup", ())], [f])
    box, cup = VOC.nouns.index("box"), VOC.nouns.index("cup")
    assert web.axis_triple_counts_["depth"][box, 0, cup] == 1  # in front, not "neither"
    assert web.axis_triple_counts_["lateral"][box, 0, cup] == 1
    assert web.relation_triple_counts_[box, VOC.spatial_relations.index("in_front_of"), cup] == 1
    assert web.vertical_joint_counts_["depth"][2, 0] == 1  # (not stacked, in front): told by the truth
    designed = ConceptWeb(augment_inverse=False, formation_labels="designed")
    designed.fit([TrainingObject("box", ()), TrainingObject("cup", ())], [f])
    assert designed.axis_triple_counts_["depth"][box, 2, cup] == 1  # unknown: read as "neither"
    assert designed.vertical_joint_counts_["depth"].sum() == 0
    inv = f.inverse()
    assert (inv.first, inv.relation, inv.second) == ("cup", "right", "box") and inv.axes is not None
    assert inv.axes["depth"] == "behind" and inv.axes["vertical"] == NEITHER


def test_training_formation_axes_are_checked() -> None:
    with pytest.raises(InputError, match="designed relation"):
        TrainingFormation("box", "left", "cup", {"vertical": NEITHER, "lateral": "right", "depth": NEITHER})
    with pytest.raises(InputError, match="'depth' must hold"):
        TrainingFormation("box", "left", "cup", {"vertical": NEITHER, "lateral": "left", "depth": "up"})
