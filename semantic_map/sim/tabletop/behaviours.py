"""The 13 behaviours of the paper's robot as forces and motions in the simulated world.

Directions follow the robot frame: *left* is +y, *right* −y, *forward* +x (away from the robot), *backward*
−x. After each behaviour the object is left alone for ``settle_s`` so it comes to rest (or keeps rolling
against the fence) before the camera looks again.

=============== ==========================================================================================
push_<dir>      the pusher meets the object low (``push_height_m``) and slides it ``push_distance_m``
move_<dir>      the hand lifts the object a little, carries it ``move_distance_m`` and sets it down
grasp           two fingers close on it, lift it ``grasp_lift_m``, hold, put it back and open
knock_down      a fast push (``knock_speed_m_s``) forward high on the object (``knock_height_frac``)
throw           the hand lifts it ``throw_lift_m`` and lets go moving at ``throw_velocity_m_s``
drop            the hand lifts it ``drop_lift_m`` and lets go at rest
shake           lift, shake (see :mod:`.sound`), put back
=============== ==========================================================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...vocabulary import load_tabletop_vocabulary
from .robot import Robot
from .sound import ShakeConfig, shake

__all__ = ["BehaviourConfig", "apply_behaviour"]

_DIRECTIONS = {"left": (0.0, 1.0), "right": (0.0, -1.0), "forward": (1.0, 0.0), "backward": (-1.0, 0.0)}


@dataclass(frozen=True)
class BehaviourConfig:
    """Parameters of the behaviours (m, m/s, s)."""

    push_distance_m: float = 0.10
    push_speed_m_s: float = 0.2
    push_height_m: float = 0.02  # above the table, capped at 60 % of the object's height
    move_distance_m: float = 0.10
    move_lift_m: float = 0.03
    move_speed_m_s: float = 0.2
    grasp_lift_m: float = 0.08
    grasp_hold_s: float = 0.3
    knock_speed_m_s: float = 0.6
    knock_height_frac: float = 0.85
    knock_distance_m: float = 0.08
    throw_lift_m: float = 0.12
    throw_velocity_m_s: tuple[float, float, float] = (0.5, 0.0, 0.6)
    drop_lift_m: float = 0.20
    settle_s: float = 0.7


def apply_behaviour(robot: Robot, object_id: int, verb: str, config: BehaviourConfig | None = None) -> None:
    """Apply ``verb`` to the object and let the world settle."""
    c = config or BehaviourConfig()
    w = robot.world
    if verb not in load_tabletop_vocabulary().verbs:
        raise InputError(f"unknown behaviour {verb!r}; expected one of {load_tabletop_vocabulary().verbs}")
    w.sync()
    lo, hi = w.aabb(object_id)
    height = float(hi[2] - lo[2])
    rest, _ = w.pose(object_id)
    kind, _, direction = verb.partition("_")
    if kind == "push":
        robot.push(
            object_id, _DIRECTIONS[direction], c.push_distance_m, min(c.push_height_m, 0.6 * height), c.push_speed_m_s
        )
    elif kind == "move":
        dx, dy = _DIRECTIONS[direction]
        up = rest + np.array([0.0, 0.0, c.move_lift_m])
        over = up + np.array([dx, dy, 0.0]) * c.move_distance_m
        down = over - np.array([0.0, 0.0, c.move_lift_m - 0.002])
        robot.carry(object_id, [rest, up, over, down], c.move_speed_m_s)
        robot.release(object_id)
    elif verb == "grasp":
        robot.grasp(object_id, lift_m=c.grasp_lift_m, hold_s=c.grasp_hold_s)
    elif verb == "knock_down":
        robot.push(object_id, (1.0, 0.0), c.knock_distance_m, c.knock_height_frac * height, c.knock_speed_m_s)
    elif verb == "throw":
        top = rest + np.array([0.0, 0.0, c.throw_lift_m])
        robot.carry(object_id, [rest, top], 0.3)
        robot.release(object_id, c.throw_velocity_m_s)
    elif verb == "drop":
        top = rest + np.array([0.0, 0.0, c.drop_lift_m])
        robot.carry(object_id, [rest, top], 0.3)
        w.step(w.steps_for(0.2))
        robot.release(object_id)
    elif verb == "shake":
        shake(robot, object_id, ShakeConfig())
    w.settle(c.settle_s)
