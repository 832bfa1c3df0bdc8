"""A press ends with the button home: the force reached and the fingertip stopped (or the
force risen well past its value), not the force alone (the transition rule, fast)."""

from __future__ import annotations

import numpy as np

from costeer.execution.transitions import (
    PRESS_HOME_FACTOR,
    PRESS_STILL_MPS,
    PRESS_WINDOW_S,
    PressWatch,
    TransitionInputs,
    check_transition,
)
from costeer.geometry import Pose
from costeer.sct.model import ForceCondition, TransitionSpec


def _inputs(force_n: float, advance_mps: float | None) -> TransitionInputs:
    I = Pose.identity()
    return TransitionInputs(I, I, I, np.zeros(2), None, 0.0, 1.0, force_n, advance_mps)


SPEC = TransitionSpec("position_reached", force=ForceCondition("z", 4.0))


def test_the_force_alone_ends_a_force_state_that_is_no_press():
    assert check_transition(SPEC, _inputs(4.0, 0.025)) == "force"
    assert check_transition(SPEC, _inputs(3.9, 0.0)) is None


def test_a_press_with_the_fingertip_still_advancing_goes_on():
    assert check_transition(SPEC, _inputs(4.2, 0.025), press=True) is None
    assert check_transition(SPEC, _inputs(4.2, None), press=True) is None


def test_a_press_ends_when_the_fingertip_stops_or_the_force_rises_past_the_stop():
    assert check_transition(SPEC, _inputs(4.2, PRESS_STILL_MPS / 2), press=True) == "force"
    assert check_transition(SPEC, _inputs(4.0 * PRESS_HOME_FACTOR, 0.025), press=True) == "force"
    assert check_transition(SPEC, _inputs(3.9, 0.0), press=True) is None  # no force: no end


def test_press_watch_measures_the_advance_along_the_push():
    watch = PressWatch()
    push = np.array([0.0, 0.0, -1.0])
    dt = 0.01
    speeds = [watch.advance_mps(k * dt, np.array([0.3, 0.1, -0.025 * k * dt]), push)
              for k in range(10)]
    n_missing = round(PRESS_WINDOW_S / dt)
    assert all(s is None for s in speeds[:n_missing])
    assert all(s is not None and abs(s - 0.025) < 1e-9 for s in speeds[n_missing:])
    # the fingertip stops: the mean over the window falls to zero once it has passed
    for k in range(10, 10 + n_missing + 1):
        last = watch.advance_mps(k * dt, np.array([0.3, 0.1, -0.025 * 9 * dt]), push)
    assert last is not None and abs(last) < 1e-12
