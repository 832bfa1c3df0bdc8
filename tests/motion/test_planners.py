"""Planner classes: manipulation (held frames / free joints), posture, end-pose."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.errors import MotionError
from costeer.geometry import Pose
from costeer.motion import KinematicModel, LinkFrame, RelaxationSchedule
from costeer.motion.planners import (
    EndPoseGoal,
    EndPosePlanner,
    EndPoseRequest,
    ManipulationPlanner,
    PosturePlanner,
    PostureRequest,
    ReachRequest,
    base_pose,
)

from .conftest import reachable_targets


def test_reach_from_current_posture(panda, hand):
    q0 = panda.nominal_q
    ((_q, T),) = reachable_targets(panda, hand, 1, 31)
    plan = ManipulationPlanner(panda).plan(ReachRequest(hand, T, q0))
    assert plan.ok, plan.summary()
    assert np.allclose(plan.trajectory.knots_q[0], q0)
    d, a = panda.fk(plan.q_final, hand).distance_to(T)
    assert d <= np.sqrt(3) * 1e-3 + 2e-5 and a <= 1e-2 + 2e-4


def test_reach_with_only_some_joints_free_keeps_the_others(panda, hand):
    q0 = panda.nominal_q
    free = ("panda_joint2", "panda_joint4", "panda_joint6")
    # The target is reachable with the free joints alone, by construction.
    q_goal = np.array(q0, dtype=float)
    for name, dq in zip(free, (0.06, -0.08, 0.05), strict=True):
        q_goal[panda.index(name)] += dq
    target = panda.fk(panda.clip(q_goal), hand)
    reach_m = np.linalg.norm(target.translation_m - panda.fk(q0, hand).translation_m)
    assert reach_m > 0.05  # a real reach of several cm, not a wiggle
    plan = ManipulationPlanner(panda).plan(ReachRequest(hand, target, q0, free_joints=free,
                                                        angle_tol_rad=0.05))
    assert plan.ok, plan.summary()
    for q in plan.trajectory.knots_q:
        for name in ("panda_joint1", "panda_joint3", "panda_joint5", "panda_joint7"):
            assert q[panda.index(name)] == pytest.approx(q0[panda.index(name)], abs=1e-6)


def test_held_frame_stays_put_during_the_reach(panda, hand):
    q0 = panda.nominal_q
    held = LinkFrame("panda_link1", Pose.from_xyz_rpy([0.0, 0.1, 0.0]))
    T = panda.fk(q0, hand)
    target = Pose(T.rotation, T.translation_m + np.array([0.0, 0.05, -0.05]))
    plan = ManipulationPlanner(panda).plan(ReachRequest(hand, target, q0, hold=(held,)))
    assert plan.ok, plan.summary()
    X0 = panda.fk(q0, held)
    for q in plan.trajectory.knots_q:
        d, a = panda.fk(q, held).distance_to(X0)
        assert d <= np.sqrt(3) * 1e-3 + 1e-4 and a <= 1e-2 + 2e-4


def test_holding_the_elbow_pose_conflicts_with_a_wrist_reach(panda, hand):
    # link4's pose fixes joints 1-4: three wrist joints cannot reach a 6-D goal
    q0 = panda.nominal_q
    T = panda.fk(q0, hand)
    target = Pose(T.rotation, T.translation_m + np.array([0.0, 0.05, -0.05]))
    plan = ManipulationPlanner(panda).plan(ReachRequest(hand, target, q0,
                                                        hold=(LinkFrame("panda_link4"),)))
    assert not plan.ok
    assert set(plan.conflict.constraints) == {"reach", "hold_panda_link4"}


def test_reach_relaxed_reports_the_amount(panda, hand):
    q0 = panda.nominal_q
    # straight ahead at shoulder height, 0.96 m from the arm base: just out of reach
    target = Pose.from_xyz_rpy([1.12, -0.30, 0.95], [0.0, np.pi / 2, 0.0])
    planner = ManipulationPlanner(panda, relax=RelaxationSchedule(max_steps=20))
    plan = planner.plan(ReachRequest(hand, target, q0))
    assert plan.ok, plan.summary()
    (r,) = plan.relaxations
    assert r.position_m > 0.0
    assert "relaxed 'reach'" in plan.summary()


def test_unreachable_reach_is_explained(panda, hand):
    plan = ManipulationPlanner(panda).plan(ReachRequest(
        hand, Pose.from_xyz_rpy([3.0, 0.0, 1.0]), panda.nominal_q))
    assert not plan.ok
    assert plan.conflict is not None and plan.conflict.constraints == ("reach",)
    assert "no plan" in plan.summary()


def test_posture_goal(jaco):
    q0 = jaco.nominal_q
    goal = {"j2s6s200_joint_1": 0.8, "j2s6s200_joint_2": 3.2, "j2s6s200_joint_6": -1.0}
    plan = PosturePlanner(jaco).plan(PostureRequest(goal, q0, duration_s=3.0))
    assert plan.ok
    assert plan.trajectory.times_s[-1] == pytest.approx(3.0)
    for name, value in goal.items():
        assert plan.q_final[jaco.index(name)] == pytest.approx(value, abs=1e-5)


def test_end_pose_finds_a_base_placement():
    model = KinematicModel.for_robot("panda_wheelchair", planar_base=True)
    hand = LinkFrame("panda_hand")
    q0 = model.nominal_q
    # 1.8 m ahead: out of the arm's reach from where the wheelchair stands
    target = Pose.from_xyz_rpy([1.8, -0.2, 0.9], [0.0, np.pi / 2, 0.0])
    request = EndPoseRequest((EndPoseGoal(hand, target),), q0)
    plan = EndPosePlanner(model).plan(request)
    assert plan.ok, plan.summary()
    placements = {tuple(np.round(base_pose(model, q, request.base_joints).translation_m, 6))
                  for q in plan.trajectory.knots_q}
    assert len(placements) == 1  # one base placement for the whole manipulation
    assert base_pose(model, plan.q_final, request.base_joints).translation_m[0] > 0.3
    d, _a = model.fk(plan.q_final, hand).distance_to(target)
    assert d <= np.sqrt(3) * 1e-3 + 2e-5


def test_end_pose_needs_a_movable_base(panda, hand):
    with pytest.raises(MotionError, match="planar_base=True"):
        EndPosePlanner(panda).plan(EndPoseRequest((EndPoseGoal(hand, Pose.identity()),),
                                                  panda.nominal_q))
