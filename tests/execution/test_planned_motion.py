"""Point-to-point states follow the motion planned at their entry (a fake planner, point robot).

The fake planner returns a detour (up 15 cm, then down onto the target) in a one-joint
"arm" whose joint value is the fraction of the path; the point robot turns joint commands
into hand targets along it. Whoever steers only sets the rate along the path.
"""

from __future__ import annotations

import itertools

import numpy as np

from costeer.execution import Arbiter, Automaton, EventLog, Executor
from costeer.geometry import Pose
from costeer.motion.online import JointPath, MotionPlan, MotionRequest

from .scenario import press_robot, press_sct
from .test_switching import Pressing, _run_recorded

UP_M = 0.15


class DetourPlanner:
    """Plans a detour above the straight line; records the requests."""

    def __init__(self, robot, ok: bool = True):  # type: ignore[no-untyped-def]
        self.robot, self.ok = robot, ok
        self.requests: list[MotionRequest] = []

    def plan(self, request: MotionRequest) -> MotionPlan:
        self.requests.append(request)
        if not self.ok:
            return MotionPlan(False, "no way through (fake)", None, 0.01)
        start, goal = self.robot.hand, request.T_w_link_goal
        s = np.linspace(0.0, 1.0, 41)

        def pose(x: float) -> Pose:
            T = start.interpolate(goal, x)
            return Pose(T.rotation, T.translation_m + np.array([0, 0, UP_M * np.sin(np.pi * x)]))

        poses = tuple(pose(float(x)) for x in s)
        lengths = [0.0] + [float(np.linalg.norm(b.translation_m - a.translation_m))
                           for a, b in itertools.pairwise(poses)]
        times = np.cumsum(lengths) / request.max_speed_m_s + np.arange(len(s)) * 1e-6
        self.robot.joint_pose = lambda q: pose(float(np.clip(q[0], 0.0, 1.0)))
        return MotionPlan(True, "ok", JointPath(("j",), s[:, None], poses, times), 0.01)


def _run(planner_ok=True):  # type: ignore[no-untyped-def]
    robot = press_robot()
    planner = DetourPlanner(robot, planner_ok)
    heights = []
    step = robot.step

    def recording_step(dt: float) -> None:
        step(dt)
        heights.append(float(robot.hand.translation_m[2]))

    robot.step = recording_step  # type: ignore[method-assign]
    arbiter = Arbiter(None, Automaton(), initial="auto")
    ex = Executor(press_sct(), robot, arbiter, log=EventLog(), motion=planner)
    return ex.run(), robot, ex, planner, heights


def test_the_reach_state_follows_the_planned_path_and_its_transition_fires() -> None:
    result, robot, ex, planner, heights = _run()
    assert result.success and result.goal_satisfied, result.fault
    assert len(planner.requests) == 1  # only the reach_full_pose state asks
    req = planner.requests[0]
    assert req.robot == "bot" and req.link == "hand" and req.joint_names == ("j",)
    assert robot.joint_commands > 10
    start_z = 0.5
    assert max(heights) > start_z + 0.8 * UP_M  # it went over, not straight
    planned = ex.log.of("motion_planned")
    assert len(planned) == 1 and planned[0]["state"] == 1
    left = [e for e in ex.log.of("state_left") if e["state"] == 1]
    assert left[0]["cause"] == "pose_reached"
    assert len(result.plan_s) == 1 and result.plan_s[0] == 0.01


def test_without_a_path_the_state_fails_at_once_and_says_why() -> None:
    result, _robot, ex, planner, heights = _run(planner_ok=False)
    assert not result.success
    assert result.fault.kind == "motion_not_planned" and result.fault.recoverable
    assert result.fault.state_index == 1
    assert "no way through (fake)" in result.fault.message
    assert len(planner.requests) == 1
    refused = ex.log.of("motion_not_planned")
    assert refused and refused[0]["reason"] == "no way through (fake)"
    entered = next(e for e in ex.log.of("state_entered") if e["state"] == 1)
    assert result.sim_time_s - entered["t"] < 0.05  # not after the state's timeout
    assert max(heights) < 0.5 + 0.01  # the arm did not move into the state


def test_hand_over_mid_path_in_both_directions_keeps_the_progress() -> None:
    robot = press_robot()
    planner = DetourPlanner(robot)
    user = Pressing({30: "autonomy", 60: "manual"})
    ex = Executor(press_sct(), robot, Arbiter(user, Automaton(), initial="user"),
                  motion=planner)
    result, points = _run_recorded(ex)
    assert result.success and result.switches == 2, result.fault
    entered = {e["state"]: e["tick"] for e in ex.log.of("state_entered")}
    assert entered[1] < 30 < 60 < entered[2]  # both switches inside the planned motion
    assert points[:, 2].max() > 0.5 + 0.8 * UP_M
    # seamless: no set-point jump larger than one tick at the fastest mapping speed
    assert np.linalg.norm(np.diff(points, axis=0), axis=1).max() <= 0.15 * 0.01 + 1e-9


def test_a_planner_error_is_logged_and_the_state_goes_straight() -> None:
    from costeer.errors import MotionError

    class Broken:
        def plan(self, request: MotionRequest) -> MotionPlan:
            raise MotionError("no model for this arm")

    robot = press_robot()
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  log=EventLog(), motion=Broken())
    result = ex.run()
    assert result.success, result.fault
    assert "no model for this arm" in ex.log.of("motion_not_planned")[0]["reason"]


def test_the_path_waits_for_a_lagging_joint_so_the_arm_stays_on_it() -> None:
    """A joint that cannot follow the path's pace (a saturated servo) holds the path's
    progress back: the set-point leads the measured joint by at most twice
    ``path_lead_rad``, so the arm passes where the path (the check's) goes."""
    from costeer.execution.monitors import SafetyLimits

    robot = press_robot()
    robot.joint_rate_rps = 0.12  # the path asks for about 0.4 per second
    planner = DetourPlanner(robot)
    gaps = []
    command = robot.command_joints

    def recording(q):  # type: ignore[no-untyped-def]
        command(q)
        gaps.append(float(np.max(np.abs(robot.q_set - robot.q))))

    robot.command_joints = recording  # type: ignore[method-assign]
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  log=EventLog(), motion=planner)
    result = ex.run()
    assert result.success, result.fault
    lead = SafetyLimits().path_lead_rad
    assert 1.5 * lead < max(gaps) <= 2 * lead + 0.01
