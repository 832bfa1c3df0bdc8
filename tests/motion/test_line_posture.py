"""The Cartesian controller moves a line through the postures the check followed it with.

The check (:func:`costeer.motion.cartesian.check_cartesian`) solves the line waypoint by
waypoint, each seeded at the last; the controller (mink differential IK) tracks the same
hand path and resolves the Panda's seventh degree of freedom with its posture task. Towards
home, the two joint paths parted along demo 1's insertion (wide seed 15: joint 3 1.0 rad
apart after 18 cm, link 5 on the table, ``not_tracking`` in a line the check accepted).
With the check's configurations as posture targets (:class:`PostureGuide`, as the executor
gives them) the executed joint path stays on the checked one. The arm is stepped on its
kinematic model with ideal servos: what is tested is the controller's rule, not the physics.
"""

from __future__ import annotations

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion.cartesian import check_cartesian
from costeer.motion.constraints import PoseConstraint
from costeer.motion.online import JointPath
from costeer.motion.path_posture import PostureGuide
from costeer.robot.controllers import DiffIKController
from costeer.robot.description import prepare

START = np.array([1.345, 0.994, -0.342, -1.379, -1.557, 1.966, 0.027])
"""The Panda's arm at the start of demo 1's insertion (wide seed 15) [rad]."""
LINE_M = 0.18
SPEED_MPS = 0.1


@pytest.fixture(scope="module")
def controller_model():  # type: ignore[no-untyped-def]
    import mujoco

    d = prepare("panda_wheelchair")
    return d, mujoco.MjModel.from_xml_path(str(d.mjcf_path))


def _checked_line(panda, hand):  # type: ignore[no-untyped-def]
    """The check's joint path along 18 cm of the hand's approach axis from :data:`START`."""
    q0 = np.array(panda.nominal_q)
    q0[:7] = START
    T0 = panda.fk(q0, hand)
    goal = Pose(T0.rotation, T0.translation_m + LINE_M * T0.axis("z"))
    n = 19
    path = [T0.interpolate(goal, float(s)) for s in np.linspace(0.0, 1.0, n)[1:]]
    c = PoseConstraint(hand, goal, position_tol_m=0.001, angle_tol_rad=0.01, name="target")
    verdict = check_cartesian(panda, q0, c, path, collisions=False)
    assert verdict.ok, verdict.reason
    assert verdict.path_q is not None and len(verdict.path_q) == n  # the start, 18 waypoints
    qs = np.asarray(verdict.path_q)
    checked = JointPath(tuple(panda.position_names[:7]), qs[:, :7],
                        tuple(panda.fk(q, hand) for q in qs), np.arange(len(qs), dtype=float),
                        "cartesian")
    return T0, goal, checked


def _executed(controller_model, T0: Pose, goal: Pose,  # type: ignore[no-untyped-def]
              guide: PostureGuide | None) -> list[tuple[Pose, np.ndarray]]:
    """(set-point, arm configuration) at each control tick along the line."""
    d, model = controller_model
    ctl = DiffIKController(model, d.arm_joints, [lim.velocity for lim in d.arm_limits], d.home)
    ctl.hold(START)
    q = START.copy()
    ticks = int(LINE_M / SPEED_MPS / ctl.dt_s)
    out = []
    for k in range(ticks + 20):
        T = T0.interpolate(goal, min(1.0, k / ticks))
        ctl.set_pose_target("panda_hand", T, True, None if guide is None else guide.at(T))
        q = ctl.update(q)  # ideal servos: the arm is where it was commanded
        out.append((T, q))
    return out


def test_the_executed_line_keeps_to_the_checked_joint_path(panda, hand, controller_model):
    T0, goal, checked = _checked_line(panda, hand)
    guide = PostureGuide(checked)
    guided = _executed(controller_model, T0, goal, guide)
    apart = max(float(np.max(np.abs(q - guide.at(T)))) for T, q in guided)
    assert apart < 0.03, apart
    assert np.max(np.abs(guided[-1][1] - checked.q[-1])) < 0.01
    q_end = np.array(panda.nominal_q)
    q_end[:7] = guided[-1][1]
    d_m, d_rad = panda.fk(q_end, hand).distance_to(goal)
    assert d_m < 1e-3 and d_rad < 1e-2  # and the hand is where the line ends
    # towards home instead (the controller's own posture), the joint paths part
    drifted = _executed(controller_model, T0, goal, None)
    assert max(float(np.max(np.abs(q - guide.at(T)))) for T, q in drifted) > 0.3


def test_the_guide_interpolates_between_samples_and_holds_its_ends() -> None:
    poses = tuple(Pose.from_xyz_rpy([0.1 * i, 0.0, 0.0]) for i in range(3))
    path = JointPath(("a", "b"), np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 3.0]]), poses,
                     np.arange(3.0), "cartesian")
    guide = PostureGuide(path)
    assert np.allclose(guide.at(Pose.from_xyz_rpy([0.05, 0.02, 0.0])), [0.5, 1.0])
    assert np.allclose(guide.at(Pose.from_xyz_rpy([0.175, 0.0, 0.0])), [1.0, 2.5])
    assert np.allclose(guide.at(Pose.from_xyz_rpy([-0.3, 0.0, 0.0])), [0.0, 1.0])
    assert np.allclose(guide.at(Pose.from_xyz_rpy([0.5, 0.0, 0.0])), [1.0, 3.0])
    # a turn in place (an arc's rotation, no translation) is followed by its angle
    turns = tuple(Pose.from_xyz_rpy([0.0, 0.0, 0.0], [0.0, 0.0, 0.2 * i]) for i in range(2))
    turn = PostureGuide(JointPath(("a",), np.array([[0.0], [2.0]]), turns, np.arange(2.0)))
    assert np.allclose(turn.at(Pose.from_xyz_rpy([0.0, 0.0, 0.0], [0.0, 0.0, 0.05])), [0.5],
                       atol=1e-3)
