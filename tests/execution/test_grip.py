"""A held object goes where the plan puts it, whatever the measured grip
(``costeer.execution.grip``, issue 10 item 4): the place after a grasp targets the hand, and
the executor moves the hand so that the object lands where the planned grip would put it.

On the point robot: the grasp target is a frame of the mug; when the fingers close the mug
shifts in the hand (8 mm along the approach, 3 deg about it, as a line that stops within its
tolerance and closing fingers leave it); the place then puts the mug where the plan has it,
and not 8 mm off as the hand's target alone would.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from costeer.execution import Arbiter, Automaton, EventLog, Executor
from costeer.execution.grip import Grips, corrects, planned_grip
from costeer.geometry import Pose

from .fakes import PointRobot, atom, fingers, frame, lit, reach_pose, sct_of

MUG = Pose.from_xyz_rpy([0.55, 0.1, 0.45], [0.0, 0.0, 0.4])
GRASP = Pose.from_xyz_rpy([-0.1, 0.0, 0.02], [0.0, np.pi / 2, 0.0])  # T_mug_hand at the grasp
PLACE = Pose.from_xyz_rpy([0.4, -0.2, 0.5], [0.0, np.pi / 2, 0.3])   # the hand's place pose
SHIFT = Pose.from_xyz_rpy([0.0, 0.0, 0.008], [0.0, 0.0, np.radians(3.0)])
"""How the mug moves in the hand as the fingers close (in the hand's frame)."""


class GraspingRobot(PointRobot):
    """Holds ``mug`` from the tick its fingers close, shifted in the hand by ``SHIFT``."""

    def step(self, duration_s: float) -> None:
        super().step(duration_s)
        if "mug" not in self.attached and self.finger_target.max() < 0.03:
            self.attached["mug"] = SHIFT @ self.hand.inverse() @ self.objects.pop("mug")
            self.finger_stop = 0.025


def _tight(state):  # type: ignore[no-untyped-def]
    """``state`` ending within 1 mm and 0.01 rad of its target (the fake's default is 5 mm)."""
    tr = replace(state.transition, tolerance_m=0.001, angle_tolerance_rad=0.01)
    return replace(state, transition=tr)


def _sct():  # type: ignore[no-untyped-def]
    grasp = frame("mug/grasp", "mug", GRASP)
    place = frame("table/place", "world", PLACE)
    states = [fingers(0, [0.04, 0.04], block="approach"),
              _tight(reach_pose(1, grasp, block="grasp")),
              fingers(2, [0.0, 0.0], block="grasp"),
              _tight(reach_pose(3, place, block="place"))]
    blocks = [("approach", 0, 0, (lit("(free bot)", False),)),
              ("grasp", 1, 2, (lit("(grasped mug bot)"),)),
              ("place", 3, 3, (lit("(placed mug)"),))]
    return sct_of(states, blocks, [atom("(free bot)")], None)


def test_the_place_puts_the_object_where_the_planned_grip_would() -> None:
    robot = GraspingRobot(objects={"mug": MUG})
    ex = Executor(_sct(), robot, Arbiter(None, Automaton(), initial="auto"), log=EventLog())
    result = ex.run()
    assert result.success, result.fault
    T_w_mug = robot.hand @ robot.attached["mug"]
    planned = PLACE @ GRASP.inverse()  # the mug under the hand at the place, gripped as planned
    d_m, d_rad = T_w_mug.distance_to(planned)
    assert d_m < 0.002 and d_rad < 0.01
    # the hand is not at its own target: it makes up for the shift
    assert robot.hand.distance_to(PLACE)[0] > 0.006


def test_the_planned_grip_is_the_grasp_targets_and_states_on_the_object_are_not_corrected():
    sct = _sct()
    assert planned_grip(sct.states, 3, "mug").distance_to(GRASP.inverse()) == (0.0, 0.0)
    assert planned_grip(sct.states, 1, "mug") is None  # no grasp before state 1
    assert planned_grip(sct.states, 3, "cup") is None
    assert corrects(sct.states[3], ["mug"]) and not corrects(sct.states[3], [])
    assert not corrects(sct.states[1], ["mug"])  # a target the mug carries (a lift)
    grips = Grips()
    grips.update(["mug"], sct.states, 3)
    T_w_hand = Pose.from_xyz_rpy([0.2, 0.0, 0.6], [0.1, 1.2, 0.0])
    measured = T_w_hand @ SHIFT @ GRASP.inverse()
    C = grips.correction(["mug"], T_w_hand, {"mug": measured})
    # the virtual hand holds the mug as planned
    assert (T_w_hand @ C @ GRASP.inverse()).distance_to(measured)[0] < 1e-12
    assert grips.correction(["mug"], T_w_hand, {"mug": T_w_hand @ GRASP.inverse()}
                            ).distance_to(Pose.identity())[0] < 1e-12
    grips.update([], sct.states, 3)  # released: forgotten
    assert grips.correction(["mug"], T_w_hand, {"mug": measured}) == Pose.identity()


def test_a_correction_beyond_a_grasps_slack_is_not_applied_and_a_recovery_forgets_the_grips():
    """A mug 3 cm or 15 deg off its planned grip was not gripped by that plan's grasp (a
    recovery's plan, a grasp not seen): the hand is not moved to make up for it."""
    sct = _sct()
    grips = Grips()
    grips.update(["mug"], sct.states, 3)
    T_w_hand = Pose.from_xyz_rpy([0.2, 0.0, 0.6], [0.1, 1.2, 0.0])
    for off in (Pose.from_xyz_rpy([0.0, 0.0, 0.03], [0.0, 0.0, 0.0]),
                Pose.from_xyz_rpy([0.0, 0.0, 0.0], [0.0, 0.0, np.radians(15.0)])):
        C = grips.correction(["mug"], T_w_hand, {"mug": T_w_hand @ off @ GRASP.inverse()})
        assert C == Pose.identity()
    small = T_w_hand @ SHIFT @ GRASP.inverse()
    assert grips.correction(["mug"], T_w_hand, {"mug": small}) != Pose.identity()
    grips.clear()
    assert grips.correction(["mug"], T_w_hand, {"mug": small}) == Pose.identity()
