"""The robot side's approval gate and the station's answers, over real LCM, with the real
motion planner and the motions the station's check plans for demo 1.

A motion request as the executor makes it at a state's entry: from the approved motion's own
start it runs as approved (no request); with the arm displaced 0.2 rad it is planned anew,
the robot holds and asks, and the station's answer decides; after a recovery's replan even
an unchanged start asks; with local replanning allowed it never asks.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.execution import EventLog
from costeer.geometry import Pose
from costeer.motion.online import MotionRequest
from costeer.motion.targets import planning_tolerances
from costeer.remote import Bus
from costeer.remote.approval import ApprovalGate, ApprovingPlanner
from costeer.remote.guard import GuardedRobot
from costeer.remote.motion_msg import reviewed_motions
from costeer.remote.station_approval import ReplanAnswers, send_local_replan

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def demo(kitchen, cats_dir) -> Iterator[dict[str, Any]]:
    from costeer.motion.feasibility import check_sct
    from costeer.pipeline import load_inputs, plan_task
    from costeer.run import motion_planner
    from costeer.sim import Simulation, build_scene

    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    task = plan_task(world, library, world.goal)
    motions = reviewed_motions(check_sct(task.sct, world), task.sct, world)
    sim = Simulation(build_scene(world))
    yield {"sct": task.sct, "motions": motions, "sim": sim,
           "planner": motion_planner(world, sim)}


def _plan(motions: list[t.motion_path_t], local_replan: bool = False) -> t.plan_t:
    plan = t.plan_t()
    plan.plan_id, plan.level, plan.approved = "plan-test", "supervised", True
    plan.num_motions, plan.motions, plan.local_replan = len(motions), motions, local_replan
    return plan


def _request(demo: dict[str, Any], msg: t.motion_path_t, dq0: float = 0.0) -> MotionRequest:
    """The executor's request at the entry of ``msg``'s state, the arm ``dq0`` rad off on
    its first joint from where the approved motion starts."""
    info = demo["sim"].robot().info
    index = {n: i for i, n in enumerate(msg.joint_names)}
    knots = np.asarray(msg.knots_q, float)
    q = np.array([knots[0, index[n]] for n in info.joint_names])
    q[0] += dq0
    end = msg.T_world_link[-1]
    tol = planning_tolerances(demo["sct"].states[msg.state_index].transition)
    return MotionRequest(msg.robot, msg.link, info.joint_names, q,
                         Pose.from_xyz_quat(end.position_m, end.quat_wxyz),
                         position_tol_m=tol.position_tol_m, angle_tol_rad=tol.angle_tol_rad,
                         relax_position_m=tol.relax_position_m,
                         relax_angle_rad=tol.relax_angle_rad, finger_names=info.finger_joints,
                         fingers=np.zeros(len(info.finger_joints)),
                         state_index=msg.state_index, seed=msg.state_index)


class _Station:
    """The station's answers in a thread of the test, on the same network."""

    def __init__(self, url: str, policy: str):
        self.bus = Bus(url)
        self.said: list[str] = []
        self.answers = ReplanAnswers(self.bus, policy, self.said.append)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while not self._stop.is_set():
            self.bus.poll(0.02)
            self.answers.tick()

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)


def _gate(demo, url: str, **kw) -> tuple[ApprovingPlanner, EventLog]:
    log = EventLog()
    robot = GuardedRobot(demo["sim"].robot(), url)  # its link thread not started
    gate = ApprovalGate(url, robot, log, _plan(demo["motions"], **kw), repeat_s=0.5)
    names = {s.index: s.operation for s in demo["sct"].states}
    return ApprovingPlanner(demo["planner"], gate, names), log


def test_the_approved_motion_runs_as_approved_from_its_own_start(demo, networks) -> None:
    planner, log = _gate(demo, networks[0])
    msg = demo["motions"][0]
    request = _request(demo, msg)
    plan = planner.plan(request)
    assert plan.ok and plan.reason == "as approved" and plan.path.method == "approved"
    assert [e["event"] for e in log.events] == ["motion_as_approved"]
    np.testing.assert_allclose(plan.path.q[0], request.q, atol=1e-9)  # no jump at the start
    d_m, _ = plan.path.T_w_link[-1].distance_to(request.T_w_link_goal)
    assert d_m < 1e-6  # where the reviewed motion ends


@pytest.mark.parametrize("policy", ["approve", "reject"])
def test_a_displaced_arm_holds_and_the_station_decides(demo, networks, policy) -> None:
    station = _Station(networks[0], policy)
    try:
        planner, log = _gate(demo, networks[0])
        request = _request(demo, demo["motions"][0], dq0=0.2)
        plan = planner.plan(request)
    finally:
        station.close()
    kinds = [e["event"] for e in log.events]
    assert kinds[0] == "held_for_approval" and "0.200 rad" in log.events[0]["reason"]
    assert kinds[1] == ("motion_approved" if policy == "approve" else "motion_rejected")
    assert planner.gate.robot.awaiting == ""  # released
    if policy == "approve":
        assert plan.ok and plan.path.method != "approved"  # the new motion, planned here
        np.testing.assert_allclose(plan.path.q[0], request.q, atol=1e-6)
    else:
        assert not plan.ok and "rejected" in plan.reason and plan.path is None
    assert any("robot holds for approval" in s for s in station.said)


def test_after_a_recovery_replan_even_the_same_start_asks(demo, networks) -> None:
    station = _Station(networks[0], "approve")
    try:
        planner, log = _gate(demo, networks[0])
        planner.gate.observe("replanned", {})
        plan = planner.plan(_request(demo, demo["motions"][0]))
    finally:
        station.close()
    assert plan.ok
    assert log.events[0]["event"] == "held_for_approval"
    assert log.events[0]["reason"] == "a recovery replanned the SCT"


def test_with_local_replanning_allowed_it_replans_without_asking(demo, networks) -> None:
    planner, log = _gate(demo, networks[0])
    send_local_replan(Bus(networks[0]), True)  # the switch, set from the station
    for _ in range(100):
        planner.gate.poll()
        if planner.gate.local_replan:
            break
        time.sleep(0.02)
    plan = planner.plan(_request(demo, demo["motions"][0], dq0=0.2))
    assert plan.ok
    kinds = [e["event"] for e in log.events]
    assert kinds == ["local_replan_set", "motion_replanned_locally"]
    assert "held_for_approval" not in kinds
