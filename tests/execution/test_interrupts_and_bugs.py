"""A signal or a bug inside the executor: the robot holds, the log says why and ends."""

from __future__ import annotations

import json
import signal

import pytest

from costeer.errors import Interrupted
from costeer.execution import Arbiter, Automaton, EventLog, Executor

from .scenario import press_robot, press_sct


def _failing_step(robot, at_s: float, exc: BaseException):  # type: ignore[no-untyped-def]
    original = robot.step

    def step(duration_s: float) -> None:
        if robot.t >= at_s:
            raise exc
        original(duration_s)

    return step


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupt_holds_the_robot_logs_stopped_and_finished_and_propagates(
        tmp_path, signum) -> None:
    robot = press_robot()
    robot.step = _failing_step(robot, 0.5, Interrupted(signum))  # type: ignore[method-assign]
    path = tmp_path / "run.jsonl"
    with EventLog(path) as log:
        ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"), log=log)
        with pytest.raises(Interrupted) as err:
            ex.run()
    assert err.value.exit_code == 128 + signum
    assert robot.mode == "hold"
    events = [json.loads(line) for line in path.read_text().splitlines()]
    assert [e["event"] for e in events][-2:] == ["stopped", "finished"]
    assert signal.Signals(signum).name in events[-2]["message"]
    assert events[-1]["success"] is False and events[-1]["fault"].startswith("stopped")


def test_a_plain_ctrl_c_is_stopped_too() -> None:
    robot = press_robot()
    robot.step = _failing_step(robot, 0.2, KeyboardInterrupt())  # type: ignore[method-assign]
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"))
    with pytest.raises(KeyboardInterrupt):
        ex.run()
    assert robot.mode == "hold" and [e["event"] for e in ex.log.events][-2:] == [
        "stopped", "finished"]


def test_a_bug_holds_the_robot_and_logs_its_traceback() -> None:
    robot = press_robot()
    robot.step = _failing_step(robot, 0.3, ZeroDivisionError("a bug"))  # type: ignore[method-assign]
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"))
    result = ex.run()
    assert result.fault is not None and result.fault.kind == "internal_error"
    assert robot.mode == "hold"
    bug = ex.log.of("internal_error")
    assert len(bug) == 1 and bug[0]["message"] == "ZeroDivisionError: a bug"
    assert "Traceback" in bug[0]["traceback"] and "ZeroDivisionError" in bug[0]["traceback"]
    assert ex.log.events[-1]["event"] == "finished" and not ex.log.of("fault")
