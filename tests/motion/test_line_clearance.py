"""The line check chooses the arm's posture clear of the scene where the redundancy allows
(while the hand holds something: a place, an insertion, a pour).

Along a Cartesian line the hand's pose is the path's; the Panda's seventh joint leaves the
elbow free, and the controller follows the posture the check chose
(:mod:`costeer.motion.path_posture`). A waypoint whose answer brings an arm link within
:data:`~costeer.motion.cartesian.ARM_CLEARANCE_M` of the scene is solved again away from it
(the cupboard's open door, which link 5 pushed when the check's posture had it in the door).
"""

from __future__ import annotations

import numpy as np

from costeer.geometry import Pose
from costeer.motion.cartesian import CONTACT_ALLOWANCE_M, arm_clearance, check_cartesian
from costeer.motion.constraints import PoseConstraint
from costeer.motion.frames import LinkFrame
from costeer.motion.model import KinematicModel, Obstacle
from costeer.motion.motion_check import hand_bodies

START = np.array([1.345, 0.994, -0.342, -1.379, -1.557, 1.966, 0.027])
"""The Panda's arm at the start of demo 1's insertion (wide seed 15) [rad]."""


def test_the_line_check_moves_the_elbow_out_of_a_block_the_nearest_posture_enters():
    hand = LinkFrame("panda_hand")
    free = KinematicModel.for_robot("panda_wheelchair")
    q0 = np.array(free.nominal_q)
    q0[:7] = START
    T0 = free.fk(q0, hand)
    goal = Pose(T0.rotation, T0.translation_m + 0.18 * T0.axis("z"))
    path = [T0.interpolate(goal, float(s)) for s in np.linspace(0.0, 1.0, 19)[1:]]
    c = PoseConstraint(hand, goal, position_tol_m=0.001, angle_tol_rad=0.01, name="target")
    nearest = check_cartesian(free, q0, c, path, collisions=False).path_q
    assert nearest is not None
    # a block 7 cm above where link 5 passes late in the line: the posture nearest the
    # previous waypoint's puts the link 1.5 cm into it, deeper than the graze allowance
    above = free.fk(nearest[14], "panda_link5").translation_m + np.array([0.0, 0.0, 0.07])
    block = Obstacle("block", "box", (0.1, 0.05, 0.05), Pose.from_xyz_rpy(list(above)))
    model = KinematicModel.for_robot("panda_wheelchair", obstacles=[block])
    arm = hand_bodies(model, "panda_hand")
    assert {"panda_hand", "panda_leftfinger", "panda_rightfinger"} <= arm
    assert min(arm_clearance(model, q, arm, 0.1) for q in nearest) < -CONTACT_ALLOWANCE_M
    verdict = check_cartesian(model, q0, c, path, collisions=True,
                              min_distance_m=-CONTACT_ALLOWANCE_M, held=("mug",))
    assert verdict.ok, verdict.reason
    assert verdict.path_q is not None
    clearances = [arm_clearance(model, q, arm, 0.1) for q in verdict.path_q]
    assert min(clearances) > -CONTACT_ALLOWANCE_M / 2
    assert clearances[-1] >= 0.01 - 1e-3  # clear by ARM_CLEARANCE_M once it got there
    steps = np.abs(np.diff(np.asarray(verdict.path_q)[:, :7], axis=0))
    assert steps.max() <= 0.35  # each step one the controller follows
