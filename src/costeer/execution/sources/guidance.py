"""What a state asks for: the command that drives the actuated frame to its transition.

Both the Automaton (exactly) and the simulated user (through noisy, delayed perception)
steer with :func:`goal_of` and :func:`steer`. A goal is where the actuated frame must go
for the state's transition to fire: the target position or pose; for a force transition a
point a little beyond the target along the push direction (contact must build force); for a
1-D motion the point ``threshold`` along the axis from where the frame was measured at entry,
plus the lag of the measured frame behind its set-point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.execution.command import Command
from costeer.execution.mappings import Axis1D, CoupledRotation, NoMotion, PathStartStop
from costeer.execution.observation import Observation
from costeer.geometry import Pose

__all__ = ["FORCE_OVERSHOOT_M", "Goal", "cap_speed", "goal_of", "steer"]

FORCE_OVERSHOOT_M = 0.03
"""How far past the target a force transition pushes [m] (contact stops the frame first)."""
FORCE_APPROACH_SPEED = 0.25
"""Fraction of full speed used within ``FORCE_OVERSHOOT_M`` of a force target."""


@dataclass(frozen=True, eq=False)
class Goal:
    """Where the state wants the actuated frame: a point, or a full pose for path states."""

    point_m: np.ndarray
    """Goal position of the actuated frame in the world [m]."""
    pose: Pose | None = None
    """Goal pose (path states), else None."""
    pushing: bool = False
    """True for a force transition: keep pushing until the force is felt."""


def goal_of(obs: Observation) -> Goal:
    """The goal of the observed state (see the module docstring)."""
    tr = obs.state.transition
    target = obs.T_w_target
    if isinstance(obs.mapping, Axis1D):
        a = obs.mapping.direction_w(obs.context())
        d = float(tr.threshold or 0.0) + 0.002  # a hair past the threshold
        start = obs.T_w_entry.translation_m
        if obs.T_w_entry_measured is not None:  # the transition counts from where the
            # frame really was: a hand that sat 4 mm above its set-point when a lift began
            # stopped 4 mm short of the threshold, for the 60 s timeout
            d += max(0.0, float((obs.T_w_entry_measured.translation_m - start) @ a))
        # ... and to where it is now: a Jaco wrist sagging 2 mm under a lifted mug (servos
        # softer than the Panda's) left the measured lift 1 mm short, for the timeout.
        d += max(0.0, float((obs.T_w_actuated.translation_m
                             - obs.T_w_measured.translation_m) @ a))
        return Goal(start + a * d)
    if tr.force is not None:
        push_w = -target.axis(tr.force.axis)  # the reaction is along +axis: push along -axis
        return Goal(target.translation_m + push_w * FORCE_OVERSHOOT_M, None, True)
    if isinstance(obs.mapping, PathStartStop):
        return Goal(target.translation_m, target)
    return Goal(target.translation_m)


def steer(obs: Observation, goal: Goal, time_s: float, gain_per_m: float | None = None,
          saturation: float = 1.0) -> Command:
    """The command that moves the actuated frame towards ``goal`` this tick.

    With ``gain_per_m`` None the command asks for exactly the step that lands on the goal
    (capped at full speed), undoing the mapping's deadband: the Automaton. With a gain, the
    stick is proportional to the error, as a person steers; ``saturation`` caps its length.
    """
    mapping = obs.mapping
    if isinstance(mapping, NoMotion):
        return Command.zero(time_s)
    if isinstance(mapping, CoupledRotation):  # pour: push along the input axis until done
        u = obs.T_w_target.axis(mapping.input_axis)
        return Command(obs.R_w_input.T @ (u * saturation), frozenset(), time_s)
    here = obs.T_w_actuated.translation_m
    error_w = goal.point_m - here
    if isinstance(mapping, PathStartStop):
        if gain_per_m is None:
            return Command(np.zeros(3), frozenset({"go"}), time_s)
        direction = error_w if np.linalg.norm(error_w) > 1e-4 else np.array([1.0, 0, 0])
        stick = direction / np.linalg.norm(direction) * saturation
        return Command(obs.R_w_input.T @ stick, frozenset(), time_s)
    if isinstance(mapping, Axis1D):
        a = mapping.direction_w(obs.context())
        error_w = a * float(error_w @ a)
    step_full_m = mapping.shaping.max_speed_m_s * obs.dt_s
    if gain_per_m is None:
        wanted = error_w / step_full_m  # fraction of full speed that lands on the goal
        n = float(np.linalg.norm(wanted))
        limit = 1.0
        if goal.pushing and np.linalg.norm(goal.point_m - obs.T_w_target.translation_m) > 0:
            to_target = float(np.linalg.norm(obs.T_w_target.translation_m - here))
            if to_target < 1.5 * _overshoot(goal, obs):
                limit = FORCE_APPROACH_SPEED
        if n > limit:
            wanted *= limit / n
        stick = mapping.shaping.unshape(wanted)
    else:
        stick = error_w * gain_per_m
        n = float(np.linalg.norm(stick))
        if n > saturation:
            stick *= saturation / n
    return Command(obs.R_w_input.T @ stick, frozenset(), time_s)


def _overshoot(goal: Goal, obs: Observation) -> float:
    return float(np.linalg.norm(goal.point_m - obs.T_w_target.translation_m))


def cap_speed(axes: np.ndarray, limit: float) -> np.ndarray:
    """``axes`` shortened to length ``limit`` if longer (the direction is kept): a person's
    command in a state that ends on a force (see :data:`FORCE_APPROACH_SPEED`)."""
    n = float(np.linalg.norm(axes))
    return axes * (limit / n) if n > limit else axes
