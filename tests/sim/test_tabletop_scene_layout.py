"""Test-scene layouts: the clean grid stays as it was; the realistic free layout reaches the relation margins,
sets objects against each other and drops balls into cups, with the truth still that of physics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.sim.tabletop.formations import horizontal_half_extents
from semantic_map.sim.tabletop.generate import default_test_objects, scene_seed
from semantic_map.sim.tabletop.layout import Layout, SceneConfig, Slot, ball_fits_cup, fits, place_slots, yaw_of
from semantic_map.sim.tabletop.mjcf import Placement, WorldConfig
from semantic_map.sim.tabletop.relations import RelationConfig, true_axes
from semantic_map.sim.tabletop.scenes import random_scene, realistic_scene_config
from semantic_map.sim.tabletop.world import TabletopWorld
from semantic_map.tabletop_data import NEITHER, Axis

TEST = default_test_objects(0)
REL = RelationConfig()
DATASET = Path(__file__).resolve().parents[2] / "datasets" / "tabletop"


def _by_noun(noun: str) -> list:  # type: ignore[type-arg]
    return [s for s in TEST if s.noun == noun]


def _offsets(placements: list[Placement]) -> np.ndarray:
    xy = np.array([p.pos[:2] for p in placements])
    i, j = np.triu_indices(len(xy), 1)
    return np.abs(xy[i] - xy[j])


def _near_margin(d: np.ndarray) -> np.ndarray:
    """Per pair: whether the depth or lateral offset lies within 1 cm of its margin (the grid's cells and
    jitter keep clear of that band even before the clearance redraw)."""
    return (np.abs(d[:, 0] - REL.depth_margin_m) < 0.01) | (np.abs(d[:, 1] - REL.lateral_margin_m) < 0.01)


def test_free_placement_puts_offsets_near_the_margins_the_grid_never_does() -> None:
    specs = [_by_noun(n)[0] for n in ("box", "ball", "cylinder", "cup", "tool")]
    free_cfg = realistic_scene_config()
    grid_cfg = SceneConfig()
    near_free = near_grid = pairs = 0
    for k in range(60):
        free = place_slots(specs, [Slot(s.noun, free=True) for s in specs], np.random.default_rng(k), free_cfg)
        grid = place_slots(
            specs, [Slot(s.noun, (c // 3, c % 3)) for c, s in enumerate(specs)], np.random.default_rng(k), grid_cfg
        )
        assert free is not None and grid is not None
        assert fits(free, [Slot(s.noun, free=True) for s in specs], free_cfg)
        near_free += int(_near_margin(_offsets(free)).sum())
        near_grid += int(_near_margin(_offsets(grid)).sum())
        pairs += len(_offsets(free))
    assert near_grid == 0
    assert near_free > 0.05 * pairs  # free pairs do sit where the truth is ambiguous to a sensor


def test_touching_slot_sets_footprints_the_touch_gap_apart() -> None:
    box, ball = _by_noun("box")[0], _by_noun("ball")[0]
    cfg = realistic_scene_config()
    slots = [Slot("box", free=True), Slot("ball", free=True, touch=0)]
    for k in range(20):
        p = place_slots([box, ball], slots, np.random.default_rng(k), cfg)
        assert p is not None
        (hxa, hya), (hxb, hyb) = (horizontal_half_extents(q.spec, yaw_of(q)) for q in p)
        gx = abs(p[0].pos[0] - p[1].pos[0]) - hxa - hxb
        gy = abs(p[0].pos[1] - p[1].pos[1]) - hya - hyb
        assert max(gx, gy) == pytest.approx(cfg.touch_gap_m, abs=1e-5)  # separated on one axis by the gap


def test_a_ball_in_a_cup_is_not_on_it_but_a_ball_on_a_box_is() -> None:
    cfg = realistic_scene_config()
    ball = min(_by_noun("ball"), key=lambda s: s.width_m)
    cup = next(c for c in _by_noun("cup") if ball_fits_cup(ball, c, cfg))
    box = max(_by_noun("box"), key=lambda s: s.min_extent_m)
    assert not ball_fits_cup(max(_by_noun("ball"), key=lambda s: s.width_m), cup, cfg)
    for support, inside, expected in ((cup, True, NEITHER), (box, False, "on")):
        slot = Slot("ball", inside=0) if inside else Slot("ball", on=0)
        p = place_slots([support, ball], [Slot(support.noun, free=True), slot], np.random.default_rng(3), cfg)
        assert p is not None
        world = TabletopWorld(p, cfg.trial.world)
        world.settle(cfg.settle_s)
        axes = true_axes(world, ball.id, support.id, cfg.relations)
        assert axes[Axis.VERTICAL] == expected
        if inside:
            assert axes[Axis.LATERAL] == NEITHER and axes[Axis.DEPTH] == NEITHER
            assert world.aabb(ball.id)[0][2] < world.centre(cup.id)[2]  # it fell in


def test_realistic_scene_is_deterministic_and_its_truth_is_physics() -> None:
    cfg = realistic_scene_config()
    a = random_scene("s", TEST, scene_seed(150, 0), 3, 3, cfg)
    b = random_scene("s", TEST, scene_seed(150, 0), 3, 3, cfg)
    assert [o.id for o in a.objects] == [o.id for o in b.objects]
    assert all(np.array_equal(x.entity, y.entity) for x, y in zip(a.objects, b.objects, strict=True))
    assert [dict(p.axes) for p in a.pairs] == [dict(p.axes) for p in b.pairs]
    pos = {o.id: np.array(o.position) for o in a.objects}
    for p in a.pairs:  # horizontal truth is the margin rule on the settled centres
        if p.axes[Axis.VERTICAL] != NEITHER:
            continue
        dy = pos[p.first][1] - pos[p.second][1]
        assert (p.axes[Axis.LATERAL] == "left") == (dy > REL.lateral_margin_m)
        assert (p.axes[Axis.LATERAL] == "right") == (dy < -REL.lateral_margin_m)


def test_scene_config_rejects_bad_probabilities_and_slots() -> None:
    with pytest.raises(InputError, match="touch_probability"):
        SceneConfig(touch_probability=1.5)
    with pytest.raises(InputError, match="neither a cell"):
        place_slots([TEST[0]], [Slot(TEST[0].noun)], np.random.default_rng(0), SceneConfig())
    assert SceneConfig(layout="free").layout is Layout.FREE  # type: ignore[arg-type]
    realistic = realistic_scene_config()
    assert realistic.trial.world == WorldConfig() and not realistic.require_clearance
    assert realistic.trial.noise.noise_std_at_1m_m > SceneConfig().trial.noise.noise_std_at_1m_m


@pytest.mark.skipif(not (DATASET / "scenes.json").exists(), reason="datasets/tabletop not generated")
def test_default_grid_config_still_reproduces_the_committed_scene() -> None:
    from semantic_map.tabletop_data import load_tabletop_dataset

    ds = load_tabletop_dataset(DATASET)
    committed = next(s for s in ds.scenes if s.id == "scene_0_000")
    new = random_scene("scene_0_000", TEST, scene_seed(0, 0), 3, 6, SceneConfig())
    assert [o.id for o in new.objects] == [o.id for o in committed.objects]
    for x, y in zip(new.objects, committed.objects, strict=True):
        np.testing.assert_allclose(x.entity, y.entity, atol=2e-6)
    assert [dict(p.axes) for p in new.pairs] == [dict(p.axes) for p in committed.pairs]
