"""MuJoCo tabletop world: warnings, physics of formations, and feature sanity from simulated sensors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from semantic_map.sim.tabletop.camera import DepthCamera
from semantic_map.sim.tabletop.formations import FormationConfig, run_formation_attempt
from semantic_map.sim.tabletop.mjcf import Placement, WorldConfig, quat_wxyz_from_yaw
from semantic_map.sim.tabletop.objects import ObjectSpec, adjectives_of, build_catalogue
from semantic_map.sim.tabletop.relations import true_axes
from semantic_map.sim.tabletop.robot import Robot
from semantic_map.sim.tabletop.sound import audio_features
from semantic_map.sim.tabletop.trials import TrialConfig, home_placement, look, look_at_objects
from semantic_map.sim.tabletop.world import TabletopWorld
from semantic_map.tabletop_data import NEITHER, Axis

CAT = build_catalogue(0)
TABLE = WorldConfig().table_height_m
CFG = TrialConfig()


def _first(noun: str, **adj: str) -> ObjectSpec:
    for s in CAT:
        a = adjectives_of(s)
        if s.noun == noun and all(a[k.replace("_", "|")] == v for k, v in adj.items()):
            return s
    raise LookupError(noun)


def _on_table(s: ObjectSpec, x: float, y: float, yaw: float = 0.0) -> Placement:
    return Placement(s, (x, y, TABLE + s.height_m / 2 + 0.001), quat_wxyz_from_yaw(yaw))


def test_one_of_each_noun_compiles_and_steps_without_warnings() -> None:
    specs = [
        next(s for s in CAT if s.noun == n and s.rattles) for n in ("box", "ball", "cylinder", "cup", "plate", "tool")
    ]
    xs, ys = (0.5, 0.7, 0.9), (0.2, -0.2)
    world = TabletopWorld([_on_table(s, xs[k % 3], ys[k // 3]) for k, s in enumerate(specs)], tools=True)
    world.settle(1.0)
    assert world.warnings() == {}
    assert int(np.sum([world.data.warning[i].number for i in range(len(world.data.warning))])) == 0
    for s in specs:  # everything came to rest on the table
        assert world.touches_table(s.id)
        assert np.linalg.norm(world.velocity(s.id)[:3]) < 0.01


def test_a_box_on_a_ball_does_not_stay_but_on_a_box_it_does() -> None:
    box = _first("box", tall_short="short")
    ball = _first("ball", thin_thick="thick")
    support = next(s for s in CAT if s.noun == "box" and s.id != box.id and s.min_extent_m > 0.045)
    for base, stays in ((ball, False), (support, True)):
        top = Placement(box, (0.66 + 0.006, 0.004, TABLE + base.height_m + 0.002 + box.height_m / 2))
        world = TabletopWorld([_on_table(base, 0.66, 0.0), top])
        world.settle(1.5)
        assert world.warnings() == {}
        assert (true_axes(world, box.id, base.id)[Axis.VERTICAL] == "on") is stays, base.noun
        assert (true_axes(world, base.id, box.id)[Axis.VERTICAL] == "below") is stays


def test_formation_attempts_on_a_ball_are_discarded() -> None:
    ball = _first("ball", thin_thick="thick")
    box = _first("box", tall_short="short")
    train = [box, ball]  # attempt draws both in some order; "on" with the ball below must fail
    outcomes = {}
    for j in range(6):
        a = run_formation_attempt("on", j, train, 0, CFG, FormationConfig())
        outcomes[(a.first, a.second)] = [*outcomes.get((a.first, a.second), []), a.kept]
    assert not any(outcomes.get((box.id, ball.id), [False]))


def test_formation_attempt_is_repeatable() -> None:
    train = [s for s in CAT if s.split == "train"]
    a = run_formation_attempt("left", 3, train, 0, CFG, FormationConfig())
    b = run_formation_attempt("left", 3, train, 0, CFG, FormationConfig())
    assert a.kept and b.kept and a.features is not None and b.features is not None
    assert (a.first, a.second) == (b.first, b.second) and np.array_equal(a.features, b.features)
    assert a.features[1] > 0.04  # first is left of second: larger y


def test_lateral_relations_follow_the_robot_frame() -> None:
    a, b = _first("cup"), _first("cylinder")
    world = TabletopWorld([_on_table(a, 0.55, 0.15), _on_table(b, 0.8, -0.1)])
    world.settle(0.5)
    axes = true_axes(world, a.id, b.id)
    assert axes == {Axis.VERTICAL: NEITHER, Axis.LATERAL: "left", Axis.DEPTH: "in_front_of"}
    assert true_axes(world, b.id, a.id)[Axis.LATERAL] == "right"


def _visual(spec: ObjectSpec, rng_seed: int = 0) -> np.ndarray:
    world = TabletopWorld([home_placement(spec, CFG)], CFG.world)
    world.settle(0.5)
    with DepthCamera(world, CFG.noise) as cam:
        return look(cam, np.random.default_rng(rng_seed), CFG, spec.id)


def test_shape_index_mass_ball_near_plus_one_box_near_zero() -> None:
    ball = _visual(_first("ball", thin_thick="thick"))
    box = _visual(_first("box", thin_thick="thick"))
    si_ball, si_box = ball[46:66], box[46:66]
    assert si_ball[-3:].sum() > 0.7  # shape index in [0.7, 1]
    assert si_box[9:11].sum() > 0.4  # shape index in [-0.1, 0.1): the flat faces
    assert si_ball[9:11].sum() < 0.05 and si_box[-3:].sum() < 0.1


def test_tall_object_is_measured_taller() -> None:
    tall, short = _first("cylinder", tall_short="tall"), _first("cylinder", tall_short="short")
    h_tall, h_short = _visual(tall)[4], _visual(short)[4]
    assert h_tall > h_short + 0.02
    assert h_tall == pytest.approx(tall.height_m, abs=0.015)


def test_two_objects_in_one_frame_get_their_own_segments() -> None:
    a, b = _first("box"), _first("ball")
    world = TabletopWorld([_on_table(a, 0.62, 0.12), _on_table(b, 0.7, -0.12)])
    world.settle(0.5)
    with DepthCamera(world, CFG.noise) as cam:
        seen = look_at_objects(cam, np.random.default_rng(0), CFG, [a.id, b.id])
    assert set(seen) == {a.id, b.id}
    assert seen[a.id][1] > seen[b.id][1] + 0.15  # the box is the left one (larger y)


def _grasp(spec: ObjectSpec) -> tuple[np.ndarray, np.ndarray]:
    world = TabletopWorld([home_placement(spec, CFG)], CFG.world, tools=True)
    world.settle(0.3)
    trace = Robot(world).grasp(spec.id)
    assert world.warnings() == {}
    return trace.force_n, trace.joint_m


def test_soft_finger_trace_differs_from_hard() -> None:
    hard = _first("box", hard_soft="hard")
    soft = replace(hard, stiffness_n_per_m=1500.0, dampratio=1.0)  # the same box, made soft
    f_h, q_h = _grasp(hard)
    f_s, q_s = _grasp(soft)
    assert adjectives_of(soft)["hard|soft"] == "soft"
    assert q_s.max() > q_h.max() + 0.002  # the fingers sink millimetres into the soft box
    assert f_h.max() > f_s.max() + 0.5  # the hard box gives an impact peak
    assert f_h[-1] == pytest.approx(CFG.world.gripper_force_n, rel=0.1)


def test_noisy_object_sounds_louder_than_silent() -> None:
    noisy = _first("box", noisy_silent="noisy")
    silent = replace(noisy, rattles=0)
    out = []
    for s in (noisy, silent):
        world = TabletopWorld([home_placement(s, CFG)], CFG.world, tools=True)
        world.settle(0.3)
        out.append(audio_features(Robot(world), s, np.random.default_rng(0)))
        assert world.warnings() == {}
    assert out[0][0] > 3 * out[1][0]


def test_shared_render_context_draws_like_an_own_one() -> None:
    a, b = _first("cup"), _first("tool")
    other = TabletopWorld([_on_table(_first("plate"), 0.6, 0.0)], tools=True)
    with DepthCamera(other) as cam:  # make sure the shared context exists and belongs to another model
        cam.render(None)
    world = TabletopWorld([_on_table(a, 0.6, 0.12), _on_table(b, 0.75, -0.1)])
    world.settle(0.2)
    with DepthCamera(world) as shared, DepthCamera(world, own_context=True) as own:
        f1, f2 = shared.render(None), own.render(None)
        f3 = shared.render(None, labels=False)
    assert np.array_equal(f1.depth_m, f2.depth_m) and np.array_equal(f1.object_ids, f2.object_ids)
    assert set(np.unique(f1.object_ids)) == {-1, a.id, b.id}
    assert np.array_equal(f3.depth_m, f1.depth_m) and np.all(f3.object_ids == -1)


def test_formation_attempts_carry_the_physical_truth_on_every_axis() -> None:
    # "left" attempts stand up to 18 cm apart in depth: their depth axis must follow where the pair stands
    # (read independently from the perceived relative position, first - second, when clear of the margin).
    train = [s for s in CAT if s.noun in ("box", "cylinder")][:6]
    margin, slack = 0.04, 0.02
    depth_states = []
    for j in range(4):
        a = run_formation_attempt("left", j, train, 0, CFG, FormationConfig())
        assert a.kept and a.axes is not None and a.features is not None
        assert a.axes[Axis.LATERAL] == "left" and a.axes[Axis.VERTICAL] == NEITHER
        dx = float(a.features[0])
        if abs(abs(dx) - margin) > slack:
            expected = "in_front_of" if dx < -margin else "behind" if dx > margin else NEITHER
            assert a.axes[Axis.DEPTH] == expected, (j, dx)
        depth_states.append(a.axes[Axis.DEPTH])
    assert set(depth_states) - {NEITHER}, "no left formation also stood in front or behind"
