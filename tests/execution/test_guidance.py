"""Where the Automaton steers a 1-D motion: past the threshold, counted as the transition does."""

from __future__ import annotations

import numpy as np

from costeer.execution import Observation
from costeer.execution.mappings import make_mapping
from costeer.execution.sources.guidance import goal_of
from costeer.execution.transitions import TransitionInputs, check_transition
from costeer.geometry import Pose

from .fakes import axis_motion, frame

LIFT_AXIS = frame("mug/lift", "mug", Pose.identity())


def _obs(entry_measured_z: float) -> Observation:
    state = axis_motion(0, LIFT_AXIS, "z", 0.06)
    entry = Pose.from_xyz_rpy([0.5, 0.0, 0.8])
    measured = Pose.from_xyz_rpy([0.5, 0.0, 0.8 + entry_measured_z])
    return Observation(time_s=0.0, tick=0, state=state, state_time_s=0.0,
                       mapping=make_mapping("axis_1d", "z"), T_w_actuated=entry,
                       T_w_measured=measured, T_w_target=Pose.identity(), T_w_entry=entry,
                       dt_s=0.01, T_w_entry_measured=measured)


def _fires_at(obs: Observation, point_m: np.ndarray) -> bool:
    """The displacement transition with the frame measured at ``point_m``."""
    at = Pose(np.eye(3), point_m)
    x = TransitionInputs(at, obs.T_w_target, obs.T_w_entry_measured, np.zeros(0), None, 0.0,
                         1.0, None)
    return check_transition(obs.state.transition, x) == "displacement"


def test_the_goal_fires_the_transition_when_the_hand_sat_above_its_set_point() -> None:
    for offset in (0.0, 0.004, 0.01):
        obs = _obs(offset)
        goal = goal_of(obs).point_m
        assert _fires_at(obs, goal)  # reached, it leaves the state
        # and only a hair past: 2 mm beyond the threshold counted from the measured entry
        assert abs(goal[2] - (0.8 + offset) - 0.062) < 1e-12
