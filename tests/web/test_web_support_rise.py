"""The support-rise gate: its formula, that it keeps the training stacks, and a ball that fell into a cup, seen by
the robot, which the web reads as neither on nor under the cup only with the gate."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.sim.tabletop.trials import spatial_vector
from semantic_map.tabletop_data import Axis, default_dataset_dir, default_training_dir, load_tabletop_dataset
from semantic_map.vocabulary import load_tabletop_vocabulary
from semantic_map.web import TabletopWebModel
from semantic_map.web.robot_calibration import CALIBRATION_FILE, load_calibration, refit_on_percepts
from semantic_map.web.scene_evidence import SceneEvidence
from semantic_map.web.support_rise import SUPPORT_RISE_M, support_rise_log_gate

VOC = load_tabletop_vocabulary()
Z = VOC.entity_blocks["position_xyz"][0] + 2
H = VOC.entity_blocks["dimensions_whd"][0] + 1
FIXTURE = Path(__file__).parent / "data" / "ball_in_cup.json"


def _entities(tops_and_heights: list[tuple[float, float]]) -> np.ndarray:
    e = np.zeros((len(tops_and_heights), VOC.entity_length))
    for k, (top, height) in enumerate(tops_and_heights):
        e[k, Z], e[k, H] = top - 0.5 * height, height
    return e


def test_the_gate_is_a_logistic_of_the_rise_of_one_top_over_the_other() -> None:
    # tops 0.80, 0.80 + rise, 0.85, 0.79 (heights differ: only the tops count)
    e = _entities([(0.80, 0.04), (0.80 + SUPPORT_RISE_M, 0.02), (0.85, 0.10), (0.79, 0.01)])
    g = support_rise_log_gate(e, VOC)
    assert g[1, 0] == pytest.approx(np.log(0.5))  # exactly the rise: half the evidence
    assert g[2, 0] == pytest.approx(0.0, abs=1e-12)  # 5 cm above: all of it
    assert g[3, 0] < np.log(1e-5)  # below the other's top: none
    d = np.subtract.outer(e[:, Z] + 0.5 * e[:, H], e[:, Z] + 0.5 * e[:, H]) - SUPPORT_RISE_M
    assert np.allclose(g, -np.log1p(np.exp(-d / 0.001)))
    assert np.allclose(support_rise_log_gate(e, VOC, rise_m=0.0, scale_m=0.002)[0, 0], np.log(0.5))


def test_bad_gate_parameters_are_named() -> None:
    e = _entities([(0.8, 0.02)])
    with pytest.raises(InputError, match="support rise must be a finite number of metres >= 0"):
        support_rise_log_gate(e, VOC, rise_m=-0.001)
    with pytest.raises(InputError, match="support rise scale must be a finite number of metres > 0"):
        support_rise_log_gate(e, VOC, scale_m=0.0)
    with pytest.raises(InputError, match=r"entity vectors must be \(n, 91\)"):
        support_rise_log_gate(e[:, :66], VOC)


@pytest.mark.skipif(not (default_training_dir() / "manifest.json").is_file(), reason="training dataset missing")
def test_every_training_stack_keeps_its_evidence() -> None:
    """The formations the relation detectors learn "on" from all rise 5 mm or more over their supports: the gate
    leaves each of them at least 85 % of its evidence."""
    train = load_tabletop_dataset(default_training_dir())
    first, second = VOC.spatial_blocks["visual_first"][0], VOC.spatial_blocks["visual_second"][0]
    stacks = [f for f in train.formations if f.axes[Axis.VERTICAL] in ("on", "below")]
    assert len(stacks) >= 100
    for f in stacks:
        upper, lower = (first, second) if f.axes[Axis.VERTICAL] == "on" else (second, first)
        e = np.zeros((2, VOC.entity_length))
        for k, start in enumerate((upper, lower)):
            e[k, Z], e[k, H] = f.features[start + 2], f.features[start + 4]
        assert support_rise_log_gate(e, VOC)[0, 1] > np.log(0.85), f


@pytest.mark.skipif(not (default_dataset_dir() / CALIBRATION_FILE).is_file(), reason="robot calibration missing")
def test_a_ball_in_a_cup_is_neither_on_nor_under_it_for_the_web() -> None:
    """Two real robot-regime percepts: the ball's top lies 3 cm under the cup's rim. The detectors read the nearly
    stacked centres as the cup on the ball; without the gate the web, knowing a ball carries nothing, turns that
    into the ball on the cup; with it, "on" has no evidence and the web reads neither, as the truth has it. The
    detectors alone, lacking that knowledge, still read the cup on the ball."""
    doc = json.loads(FIXTURE.read_text())
    ball, cup = (np.asarray(doc["percepts"][k], dtype=np.float64) for k in ("ball", "cup"))
    assert ball[Z] + 0.5 * ball[H] < cup[Z] + 0.5 * cup[H] - 0.02
    n_visual = VOC.entity_blocks["shape_index_hist"][1]
    pairs = np.zeros((2, 2, VOC.spatial_length))
    pairs[0, 1] = spatial_vector(ball[:n_visual], cup[:n_visual])
    pairs[1, 0] = spatial_vector(cup[:n_visual], ball[:n_visual])
    evidence = SceneEvidence((0, 1), np.stack([ball, cup]), pairs, None)
    train = load_tabletop_dataset(default_training_dir())
    model = TabletopWebModel.from_dataset(train)
    refit_on_percepts(model, train.objects, load_calibration(default_dataset_dir() / CALIBRATION_FILE))
    seen = {}
    for rise in (None, SUPPORT_RISE_M):
        model.detectors.support_rise_m = rise
        for use_web in (True, False):
            interp = model.interpret(evidence, use_web)
            assert (interp.object(0).noun, interp.object(1).noun) == ("ball", "cup")
            seen[rise, use_web] = interp.value(0, "vertical", 1)
    assert seen[None, True] == "on" and seen[None, False] == "below"
    assert seen[SUPPORT_RISE_M, True] == "neither" and seen[SUPPORT_RISE_M, False] == "below"


def test_the_detectors_check_their_gate_parameters() -> None:
    from semantic_map.web.evidence import ConceptDetectors

    assert ConceptDetectors().support_rise_m == SUPPORT_RISE_M
    assert ConceptDetectors(support_rise_m=None).support_rise_m is None
    with pytest.raises(InputError, match="support rise scale must be a finite number of metres > 0"):
        ConceptDetectors(support_rise_scale_m=-1.0)
