"""The correction case of Table IV on the real dataset: a ball seen as (slightly) on another ball is dismissed
by the web, because no training formation kept anything standing on a ball."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.tabletop_data import default_dataset_dir, load_tabletop_dataset
from semantic_map.web import TabletopWebModel, read_interpretation

DATA = default_dataset_dir()
pytestmark = pytest.mark.skipif(not (DATA / "manifest.json").is_file(), reason="tabletop dataset not generated yet")


@pytest.fixture(scope="module")
def model_and_dataset() -> tuple[TabletopWebModel, object]:
    ds = load_tabletop_dataset(DATA)
    return TabletopWebModel.from_dataset(ds), ds


def _two_balls(ds: object) -> tuple[object, int, int]:
    for scene in ds.scenes:  # type: ignore[attr-defined]
        balls = [k for k, o in enumerate(scene.objects) if o.noun == "ball"]
        if len(balls) >= 2:
            return scene, balls[0], balls[1]
    pytest.skip("no scene with two balls")


def test_training_formations_never_put_anything_on_a_ball(model_and_dataset: tuple[TabletopWebModel, object]) -> None:
    model, _ = model_and_dataset
    web = model.web
    ball = web.nouns_.index("ball")
    on = web.relations_.index("on")
    assert web.relation_triple_counts_[:, on, ball].sum() == 0  # the data carry physics' prior
    first, second = web.clique_tables().relation_pair["vertical"]
    assert second[0, ball] < -2.0 and first[ball, 1] < -2.0  # "X on ball" / "ball below X" suppressed
    g = web.to_networkx()
    # the web inference uses holds it as an inhibitory clique: never seen, though chance expects it
    assert g.edges["on", "ball"]["count"] == 0 and g.edges["on", "ball"]["pmi"] < -2.0


def test_ball_seen_on_a_ball_is_dismissed(model_and_dataset: tuple[TabletopWebModel, object]) -> None:
    model, ds = model_and_dataset
    scene, a, b = _two_balls(ds)
    u = model.unaries(scene)
    i, j = min(a, b), max(a, b)
    # the percept: "i on j" slightly more likely than not (Table IV: 18 % on against 15-18 % for the others)
    u.relation["vertical"][i, j] = np.log([0.45, 0.15, 0.40])
    alone = model.mrf_for(False)
    sg0 = alone.build(u, None)
    before = read_interpretation(sg0, alone.run(sg0))
    sg = model.mrf.build(u, model.web)
    after = read_interpretation(sg, model.mrf.run(sg))
    first, second = scene.objects[i].id, scene.objects[j].id  # type: ignore[attr-defined]
    assert after.converged
    assert before.value(first, "vertical", second) == "on"  # the prototypes alone accept it
    assert after.value(first, "vertical", second) == "neither"  # the web dismisses it
    assert after.belief(first, "on", second) < 0.1 < 0.4 < before.belief(first, "on", second)
    assert after.object(first).noun == after.object(second).noun == "ball"  # by overruling the relation


def test_stacked_and_beside_at_once_is_resolved_by_the_web(model_and_dataset: tuple[TabletopWebModel, object]) -> None:
    """A tall object next to a short one: the projective percept says "on" (it is higher) and "left" (it stands
    aside). The prototypes take both; the web keeps the stronger one only, as no formation stood on another
    and beside it — and without that learned exclusion it would not."""
    from semantic_map.web import HybridMRF

    model, ds = model_and_dataset
    scene = next(s for s in ds.scenes if not any(o.noun == "ball" for o in s.objects))  # type: ignore[attr-defined]
    u = model.unaries(scene)
    u.relation["vertical"][0, 1] = np.log([0.55, 0.05, 0.40])  # "0 on 1": more likely than not
    u.relation["lateral"][0, 1] = np.log([0.90, 0.02, 0.08])  # "0 left of 1": clearly
    first, second = scene.objects[0].id, scene.objects[1].id  # type: ignore[attr-defined]

    def decide(mrf: HybridMRF, use_web: bool) -> tuple[str, str]:
        sg = mrf.build(u, model.web if use_web else None)
        it = read_interpretation(sg, mrf.run(sg))
        assert it.converged
        return it.value(first, "vertical", second), it.value(first, "lateral", second)

    assert decide(model.mrf_for(False), False) == ("on", "left")  # the prototypes accept both
    assert decide(model.mrf, True) == ("neither", "left")  # the web drops the weaker
    assert decide(HybridMRF(relation_exclusion=False), True) == ("on", "left")  # the mechanism is the exclusion
