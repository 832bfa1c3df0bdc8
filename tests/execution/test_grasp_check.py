"""A grasp is verified at the grasp: fingers that close to their target met nothing."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.execution import Arbiter, Automaton, CallbackRecovery, Executor
from costeer.execution.grasp_check import fingers_on_nothing
from costeer.world.state import WorldState

from .fakes import PointRobot, atom, fingers, lit, sct_of


def _grasp_sct():  # type: ignore[no-untyped-def]
    """Open the hand, then close it on the cup: the block asserts the hold."""
    states = [fingers(0, [0.04, 0.04], block="approach"),
              fingers(1, [0.0, 0.0], block="grasp")]
    return sct_of(states, [("approach", 0, 0, (lit("(free bot)", False),)),
                           ("grasp", 1, 1, (lit("(grasped cup bot)"),))],
                  [atom("(free bot)")])


def _run(stop: list[float]):  # type: ignore[no-untyped-def]
    robot = PointRobot()
    robot.finger_stop = np.array(stop)  # where the cup stops each finger (0: nothing there)
    estimates: list[list[str]] = []

    def estimate(believed: WorldState):  # type: ignore[no-untyped-def]
        estimates.append(believed.sorted_facts())
        return frozenset({atom("(free bot)")})

    ex = Executor(_grasp_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  recovery=CallbackRecovery(estimate, lambda s, e: None))
    return ex, ex.run(), robot, estimates


def test_fingers_stopped_by_the_object_hold_it() -> None:
    ex, result, _, estimates = _run([0.012, 0.012])
    assert result.success and result.final_facts == ("(grasped cup bot)",)
    assert ex.log.of("grasp_checked")[0]["held"] is True and not estimates


@pytest.mark.parametrize(("stop", "empty"), [([0.0, 0.0], "f1, f2"), ([0.015, 0.0], "f2")])
def test_a_finger_that_closes_on_nothing_fails_the_grasp_and_opens_again(
        stop: list[float], empty: str) -> None:
    ex, result, robot, estimates = _run(stop)
    assert result.fault is not None and result.fault.kind == "grasp_missed"
    assert result.fault.state_index == 1 and f"{empty} closed to the target" in \
        result.fault.message
    # the hold was never asserted, and recovery read the scene with the fingers open again
    assert estimates == [[]] and "(grasped cup bot)" not in result.final_facts
    assert ex.log.of("grasp_checked")[0]["held"] is False
    released = ex.log.of("fingers_released")[0]["fingers"]
    assert released == pytest.approx([0.04, 0.04], abs=0.002)
    assert robot.finger_target.tolist() == [0.04, 0.04]


def test_a_target_beyond_the_limit_counts_as_the_limit_and_an_unbounded_finger_is_not_judged():
    lower, upper = np.array([0.0, 0.0]), np.array([1.51, 1.51])
    # asked to close to 1.6, past the limit: at the limit is empty, 0.3 short is held
    assert fingers_on_nothing(np.array([1.51, 1.2]), np.array([1.6, 1.6]), lower, upper) == (0,)
    unbounded = np.array([np.inf, 1.51])
    assert fingers_on_nothing(np.array([1.6, 1.51]), np.array([1.6, 1.51]), lower,
                              unbounded) == (1,)
