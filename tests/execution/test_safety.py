"""Safety: stale commands hold still, force and workspace limits, timeouts, slips, recovery."""

from __future__ import annotations

import json

import numpy as np
import pytest

from costeer.execution import (
    Arbiter,
    Automaton,
    CallbackRecovery,
    EventLog,
    Executor,
    ExecutorConfig,
    SafetyLimits,
    ScriptedSource,
    ScriptStep,
)
from costeer.geometry import Box, Pose
from costeer.motion.online import MotionPlan, StartRequest
from costeer.world.state import WorldState

from .fakes import PointRobot, atom, frame, lit, reach_position, sct_of
from .scenario import press_robot, press_sct


def test_no_fresh_command_holds_still_then_the_timeout_stops_and_reports(tmp_path) -> None:
    go = frozenset({"go"})
    user = ScriptedSource([ScriptStep(0.0, buttons=go)], end_s=0.5)  # the device goes silent
    robot = press_robot()
    path = tmp_path / "run.jsonl"
    positions = []


    with EventLog(path) as log:
        ex = Executor(press_sct(), robot, Arbiter(user, None), log=log)
        original_step = robot.step

        def step(duration_s: float) -> None:
            original_step(duration_s)
            positions.append((robot.t, robot.hand.translation_m.copy()))

        robot.step = step  # type: ignore[method-assign]
        result = ex.run()
    assert not result.success
    assert result.fault is not None and result.fault.kind == "timeout"
    assert result.fault.state_index == 1 and "reach_full_pose" in result.fault.message
    assert robot.mode == "hold"
    events = [json.loads(line) for line in path.read_text().splitlines()]
    stale = [e for e in events if e["event"] == "stale_command"]
    assert len(stale) == 1 and 0.5 < stale[0]["t"] <= 0.5 + 0.2 + 0.011
    # after the staleness limit (plus the robot's catch-up) the hand does not move
    later = np.array([p for t, p in positions if t > stale[0]["t"] + 0.1])
    assert len(later) > 100 and np.ptp(later, axis=0).max() < 1e-12
    moved = np.array([p for t, p in positions if t < 0.5])
    assert np.ptp(moved, axis=0).max() > 0.02  # it did move while commands were fresh
    assert [e["event"] for e in events][-2:] == ["fault", "finished"]
    assert events[-2]["kind"] == "timeout" and events[-2]["state"] == 1


def test_force_above_the_limit_stops_the_robot_and_reports() -> None:
    robot = press_robot(stiffness_n_m=20000.0)
    ex = Executor(press_sct(force_n=100.0), robot, Arbiter(None, Automaton(), initial="auto"),
                  config=ExecutorConfig(limits=SafetyLimits(max_force_n=30.0)))
    result = ex.run()
    assert result.fault is not None and result.fault.kind == "force_limit"
    assert result.fault.state_index == 2 and "exceeds 30 N" in result.fault.message
    assert robot.mode == "hold" and robot.target is None
    assert ex.log.of("fault")[0]["kind"] == "force_limit"
    assert not result.goal_satisfied


def test_a_blocked_arm_faults_not_tracking_long_before_the_timeout() -> None:
    robot = press_robot()
    original_step = robot.step

    def blocked_step(duration_s: float) -> None:  # a rigid obstacle at x = 0.42 m, no force
        original_step(duration_s)
        p = robot.hand.translation_m.copy()
        p[0] = min(p[0], 0.42)
        robot.hand = Pose(robot.hand.rotation, p)

    robot.step = blocked_step  # type: ignore[method-assign]
    limits = SafetyLimits(not_tracking_m=0.01, not_tracking_s=2.0)
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  config=ExecutorConfig(limits=limits))
    result = ex.run()
    assert result.fault is not None and result.fault.kind == "not_tracking"
    assert result.fault.state_index == 1 and result.fault.recoverable
    assert "behind its set-point without moving" in result.fault.message
    assert result.fault.time_s < 10.0  # the state's timeout is 20 s
    assert robot.mode == "hold"
    assert ex.log.of("fault")[0]["kind"] == "not_tracking"


@pytest.mark.parametrize("speed_mps", [0.5, 0.05])
def test_an_arm_that_keeps_moving_is_tracking_even_when_it_lags(speed_mps: float) -> None:
    robot = press_robot()
    robot.speed_mps = speed_mps  # 0.05 m/s: the set-point (0.15 m/s) runs 5 cm ahead
    lags = []
    original_step = robot.step

    def step(duration_s: float) -> None:
        if robot.target is not None:
            lags.append(float(np.linalg.norm(robot.target.translation_m
                                             - robot.hand.translation_m)))
        original_step(duration_s)

    robot.step = step  # type: ignore[method-assign]
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"))
    result = ex.run()
    assert result.success and result.fault is None
    if speed_mps < 0.1:
        assert max(lags) > 0.03  # it really lagged by more than the monitor's 1 cm


def test_workspace_limit_clamps_every_set_point() -> None:
    robot = press_robot()
    box = Box.from_bounds([0.0, -0.5, 0.0], [0.55, 0.5, 1.0])
    commanded = []
    original = robot.command_pose

    def spy(frame_name, T, **kw):  # type: ignore[no-untyped-def]
        commanded.append(T.translation_m.copy())
        original(frame_name, T, **kw)

    robot.command_pose = spy  # type: ignore[method-assign]
    ex = Executor(press_sct(timeout_s=2.0), robot, Arbiter(None, Automaton(), initial="auto"),
                  config=ExecutorConfig(limits=SafetyLimits(workspace=box)))
    result = ex.run()
    assert np.array(commanded)[:, 0].max() <= 0.55 + 1e-12
    assert result.fault is not None and result.fault.kind == "timeout"
    assert result.fault.state_index == 2  # the wall lies outside the workspace
    assert ex.log.of("workspace_limit")


class DroppingRobot(PointRobot):
    """Holds ``cup`` in the hand until ``drop_s``, then lets it fall 5 cm and stay there."""

    def __init__(self, drop_s: float, **kw):  # type: ignore[no-untyped-def]
        super().__init__(**kw)
        self.drop_s = drop_s
        self.attached["cup"] = Pose.from_xyz_rpy([0.0, 0.0, 0.1])

    def step(self, duration_s: float) -> None:
        super().step(duration_s)
        if self.t >= self.drop_s and "cup" in self.attached:
            T = self.hand @ self.attached.pop("cup")
            self.objects["cup"] = Pose(T.rotation, T.translation_m - [0, 0, 0.05])


def _carry_sct():  # type: ignore[no-untyped-def]
    target = frame("world/shelf", "world", Pose.from_xyz_rpy([0.3, 0.3, 0.5]))
    states = [reach_position(0, target, block="carry")]
    facts = [atom("(grasped cup bot)")]
    return sct_of(states, [("carry", 0, 0, (lit("(at cup shelf)"),))], facts)


def test_slip_fails_the_state_and_recovery_replans_from_the_estimated_state() -> None:
    robot = DroppingRobot(0.5, objects={"box": press_robot().objects["box"]},
                          wall=press_robot().wall)
    calls = []

    def estimate(believed: WorldState):  # type: ignore[no-untyped-def]
        calls.append(believed.sorted_facts())
        if len(calls) == 1:
            return frozenset({atom("(free bot)")})  # the cup is on the floor, the hand is free
        return believed.facts  # later (verifying the press): what the belief says holds

    def replan(state: WorldState, exclude=()):  # type: ignore[no-untyped-def]
        assert state.sorted_facts() == ["(free bot)"]
        return press_sct()

    ex = Executor(_carry_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  recovery=CallbackRecovery(estimate, replan))
    result = ex.run()
    assert result.success and result.recoveries == 1
    assert calls[0] == ["(grasped cup bot)"]
    rec = ex.log.of("recovery")[0]
    assert rec["kind"] == "slipped" and "cup moved" in rec["why"] and rec["state"] == 0
    assert ex.log.of("replanned")[0]["states"] == 4
    assert result.final_facts == ("(free bot)", "(pressed box)")


def test_slip_without_recovery_stops_and_reports() -> None:
    robot = DroppingRobot(0.5)
    ex = Executor(_carry_sct(), robot, Arbiter(None, Automaton(), initial="auto"))
    result = ex.run()
    assert result.fault is not None and result.fault.kind == "slipped"
    assert robot.mode == "hold"


def test_recovery_without_a_plan_reports_the_original_fault() -> None:
    robot = DroppingRobot(0.5)
    ex = Executor(_carry_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  recovery=CallbackRecovery(lambda b: frozenset(), lambda s, e: None))
    result = ex.run()
    assert result.fault is not None and result.fault.kind == "slipped"
    assert ex.log.of("replan_failed")


class _StartPlanner:
    """A motion planner that answers only the start check (``reason`` empty: clear)."""

    def __init__(self, reason: str = ""):
        self.reason = reason
        self.requests: list[StartRequest] = []

    def plan(self, request):  # type: ignore[no-untyped-def]
        return MotionPlan(False, "not asked", unsupported=True)

    def check_start(self, request: StartRequest) -> MotionPlan:
        self.requests.append(request)
        return MotionPlan(not self.reason, self.reason or "ok")


def test_a_start_inside_the_scene_stops_before_any_motion_naming_the_pair(tmp_path) -> None:
    robot = press_robot()
    hand = robot.hand
    reason = ("the robot starts in collision: panda_leftfinger_collision_3 / "
              "world:lab_microwave/door_panel (-1.1 cm) at the measured start")
    planner = _StartPlanner(reason)
    path = tmp_path / "run.jsonl"
    with EventLog(path) as log:
        ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                      log=log, motion=planner)
        result = ex.run()
    assert not result.success and result.states == 0
    fault = result.fault
    assert fault is not None and fault.kind == "start_in_collision" and not fault.recoverable
    assert "world:lab_microwave/door_panel" in str(fault) and "did not move" in str(fault)
    assert robot.commands == 0 and robot.mode == "hold" and robot.hand.isclose(hand)
    (request,) = planner.requests  # the measured configuration, asked once
    assert request.robot == robot.info.instance and request.held == ()
    events = [json.loads(line) for line in path.read_text().splitlines()]
    assert [e["event"] for e in events] == ["started", "fault", "finished"]
    assert events[1]["kind"] == "start_in_collision"


def test_a_clear_start_is_logged_and_the_run_goes_on() -> None:
    planner = _StartPlanner()
    ex = Executor(press_sct(), press_robot(), Arbiter(None, Automaton(), initial="auto"),
                  motion=planner)
    result = ex.run()
    assert result.success, result.fault
    assert len(planner.requests) == 1 and ex.log.of("start_checked")
