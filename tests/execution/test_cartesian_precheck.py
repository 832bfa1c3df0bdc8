"""Cartesian states are checked at their entry as ``plan --check`` checks them (issue 10, 4).

The executor asks the planner's ``check_cartesian`` with the check's path from the measured
pose; one that cannot be followed fails at once with ``motion_not_planned`` (recovery
starts) instead of driving on until ``not_tracking`` or the timeout. First the executor's
side with a recording planner on the point robot, then the real planner and simulator on
demo 1 with the microwave turned -20 deg, where the check accepts the insertion (state 13)
and the run follows it to the end.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from costeer.execution import Arbiter, Automaton, EventLog, Executor
from costeer.geometry import Pose
from costeer.motion.cartesian import CONTACT_ALLOWANCE_M
from costeer.motion.online import CartesianRequest, JointPath, MotionPlan, MotionRequest
from costeer.motion.path_posture import PostureGuide

from .scenario import CONTACT, press_robot, press_sct
from .test_planned_motion import DetourPlanner

ROOT = Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "library" / "kitchen"


class Checking(DetourPlanner):
    """Plans point-to-point motions like :class:`DetourPlanner`; refuses one Cartesian state."""

    def __init__(self, robot, refuse: int | None):  # type: ignore[no-untyped-def]
        super().__init__(robot)
        self.refuse = refuse
        self.checks: list[CartesianRequest] = []

    def check_cartesian(self, request: CartesianRequest) -> MotionPlan:
        self.checks.append(request)
        if len(self.checks) - 1 == self.refuse:
            return MotionPlan(False, "waypoint 3 out of reach (fake)", None, 0.02)
        return MotionPlan(True, "ok", None, 0.02)


def _run(refuse: int | None):  # type: ignore[no-untyped-def]
    robot = press_robot()
    planner = Checking(robot, refuse)
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  log=EventLog(), motion=planner)
    return ex.run(), ex, planner, robot


def test_each_cartesian_state_is_checked_at_entry_along_the_checks_own_path() -> None:
    result, ex, planner, _robot = _run(refuse=None)
    assert result.success, result.fault
    # states 2 (push into the wall) and 3 (back off along z) are Cartesian; 1 is planned
    assert [e["state"] for e in ex.log.of("path_checked")] == [2, 3]
    push, back = planner.checks
    assert isinstance(planner.requests[0], MotionRequest)
    # the push ends at the contact frame's position, keeping the entry rotation
    T_contact = press_robot().objects["box"] @ CONTACT.offset
    assert np.allclose(push.path_w[-1].translation_m, T_contact.translation_m, atol=1e-9)
    assert np.allclose(push.path_w[-1].rotation, push.path_w[0].rotation, atol=0.05)
    steps = [np.linalg.norm(b.translation_m - a.translation_m)
             for a, b in zip(push.path_w, push.path_w[1:], strict=False)]
    assert max(steps) <= 0.01 + 1e-9  # the check's 1 cm waypoints
    assert push.allowed == ("box",)  # a push may touch its own object
    # a graze of the check's posture as deep as plan --check allows does not fail the state
    assert push.contact_allowance_m == back.contact_allowance_m == CONTACT_ALLOWANCE_M
    # the back-off goes 5 cm along the contact frame's z from where the push ended
    d = back.path_w[-1].translation_m - back.path_w[0].translation_m
    assert np.linalg.norm(d) == pytest.approx(0.05, abs=0.01)


def test_a_cartesian_state_that_cannot_be_followed_fails_at_its_entry() -> None:
    result, ex, planner, _robot = _run(refuse=0)
    assert not result.success and len(planner.checks) == 1
    assert result.fault.kind == "motion_not_planned" and result.fault.recoverable
    assert result.fault.state_index == 2
    assert "waypoint 3 out of reach (fake)" in result.fault.message
    entered = next(e for e in ex.log.of("state_entered") if e["state"] == 2)
    refused = next(e for e in ex.log.of("motion_not_planned") if e["state"] == 2)
    assert refused["t"] == entered["t"]  # at the entry, not at a timeout
    assert "(pressed box)" not in result.final_facts


def test_a_planner_without_the_cartesian_check_drives_as_before() -> None:
    robot = press_robot()
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  log=EventLog(), motion=DetourPlanner(robot))
    result = ex.run()
    assert result.success and not ex.log.of("path_checked")


class Guiding(Checking):
    """Answers the first Cartesian check with a path of the point robot's one joint, 0 at the
    path's first waypoint to 1 at its goal; the others without one."""

    def check_cartesian(self, request: CartesianRequest) -> MotionPlan:
        self.checks.append(request)
        if len(self.checks) > 1:
            return MotionPlan(True, "ok", None, 0.02)
        poses = tuple(T @ request.T_link_actuated.inverse() for T in request.path_w)
        s = np.linspace(0.0, 1.0, len(poses))
        self.path = JointPath(("j",), s[:, None], poses, s, "cartesian")
        return MotionPlan(True, "ok", self.path, 0.02)


def test_the_checked_postures_go_to_the_controller_along_the_path() -> None:
    robot = press_robot()
    planner = Guiding(robot, None)
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  log=EventLog(), motion=planner)
    seen: list[tuple[int, Pose, np.ndarray | None]] = []
    command_pose = robot.command_pose

    def spy(frame, T, **kw):  # type: ignore[no-untyped-def]
        command_pose(frame, T, **kw)
        seen.append((ex.log.of("state_entered")[-1]["state"], T, robot.posture))

    robot.command_pose = spy  # type: ignore[method-assign]
    result = ex.run()
    assert result.success, result.fault
    guided = [(T, q) for state, T, q in seen if state == 2]
    assert guided and all(q is not None for _, q in guided)
    guide = PostureGuide(planner.path)
    for T, q in guided:  # the checked configuration at the set-point, tick by tick
        assert np.allclose(q, guide.at(T))
    assert guided[0][1][0] < 0.2 and guided[-1][1][0] > 0.8  # along the whole push
    assert [e["postures"] for e in ex.log.of("path_checked")] == [len(planner.checks[0].path_w),
                                                                   0]
    # a state checked without a path keeps the controller's own posture (home)
    assert all(q is None for state, _, q in seen if state == 3)


@pytest.mark.slow
def test_demo1_turned_minus_20_deg_runs_the_insertion_the_check_accepts(tmp_path):
    old = "pose: {xyz: [0.80, 0.05, 0.72], rpy: [0, 0, 3.1416]}"
    text = (KITCHEN / "demo1.yaml").read_text()
    assert old in text
    world = tmp_path / "minus20.yaml"
    world.write_text(text.replace(old, "pose: {xyz: [0.80, 0.05, 0.72], "
                                       f"rpy: [0, 0, {3.1416 - math.radians(20):.4f}]}}"))
    log = tmp_path / "log.jsonl"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MUJOCO_GL": "egl"}
    p = subprocess.run([sys.executable, "-m", "costeer", "run", "--world", str(world),
                        "--autonomy", "auto", "--no-recover", "--json", "--log", str(log)],
                       env=env, capture_output=True, text=True, timeout=900)
    # the check accepts the insertion (tests/motion/test_check_is_execution.py): the run
    # checks every Cartesian state at its entry, the insertion too, and completes
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert not out["failures"], out["failures"]
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert not [e for e in events if e["event"] == "motion_not_planned"]
    checked = {e["state"] for e in events if e["event"] == "path_checked"}
    assert {3, 4, 9, 11, 13} <= checked


def test_the_entry_check_follows_the_set_points_path_when_the_arm_lags_it() -> None:
    """The controller follows the set-point: the path checked at a state's entry starts at
    the set-point the state begins at (on its line), keeps that set-point's rotation, and has
    the measured pose's catch-up before it (demo 2's place: the arm 1 cm and 1.5 deg behind
    at the line's start, the mug on the measured line in the microwave's base)."""
    from costeer.execution.active import ActiveState
    from costeer.execution.precheck import cartesian_request

    robot = press_robot()
    state = press_sct().states[2]  # the push along the contact frame's z
    T_contact = robot.objects["box"] @ CONTACT.offset
    T_set = T_contact @ Pose.from_xyz_rpy([0.0, 0.0, -0.08])  # 8 cm back on the line
    robot.hand = T_set @ Pose.from_xyz_rpy([0.01, 0.0, -0.005], [0.0, 0.0, 0.05])  # lagging
    snap = robot.state(ActiveState.frames_needed(state, robot.info.hand_frame))
    active = ActiveState.enter(state, robot.info.hand_frame, snap.frames, T_set,
                               np.zeros(3), 0.0)
    request = cartesian_request(state, active, snap, robot.info, (), None)
    assert request is not None
    first, goal = request.path_w[0], request.path_w[-1]
    assert first.distance_to(T_set) == pytest.approx((0.0, 0.0), abs=1e-9)  # catch up first
    assert np.allclose(goal.translation_m, T_contact.translation_m, atol=1e-9)
    assert np.allclose(goal.rotation, T_set.rotation, atol=1e-9)  # the set-point's rotation
    along = [T_contact.inverse() @ T for T in request.path_w]
    assert all(abs(T.translation_m[0]) < 1e-9 and abs(T.translation_m[1]) < 1e-9
               for T in along)  # every waypoint on the line
