"""The line check follows a straight path as the Cartesian controller does (issue 10, item 4).

A waypoint that one solve reaches only with a jump is followed in half steps; a target a
fraction of a degree beyond its aim passes relaxed within the state's own tolerance, and
says so; a line that truly leaves the arm's reach still fails, naming the waypoint and the
miss. The scenes of demo 1 with the microwave moved are the wide benchmark's
(``bench execute --spread wide``, demo 1): the place stops short where the arm cannot reach
the authored depth, and the pre-place ends in the posture the line is followed from.
"""

from __future__ import annotations

import inspect
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion import KinematicModel, LinkFrame
from costeer.motion.cartesian import CONTACT_ALLOWANCE_M, SELF_CLEARANCE_M, check_cartesian
from costeer.motion.constraints import PoseConstraint
from costeer.motion.feasibility import check_sct
from costeer.motion.ik import solve_ik
from costeer.motion.motion_check import riding_with
from costeer.motion.program import SolverOptions
from costeer.motion.shortfall import GOAL_POSTURE, goal_posture, stopped_short
from costeer.pipeline import load_inputs, plan_task

KITCHEN = Path(__file__).resolve().parents[2] / "library" / "kitchen"
MICROWAVE = "pose: {xyz: [0.80, 0.05, 0.72], rpy: [0, 0, 3.1416]}"
MUG = "pose: {xyz: [0.72, -0.40, 0.72], rpy: [0, 0, 0]}"
SHORTFALL = "place_shortfall: 0.06"


def _moved(hand: LinkFrame, T: Pose, d_m: list[float], tol_m: float = 0.003,
           tol_rad: float = 0.05) -> PoseConstraint:
    T1 = Pose(T.rotation, T.translation_m + np.array(d_m))
    return PoseConstraint(hand, T1, position_tol_m=tol_m, angle_tol_rad=tol_rad, name="target")


def test_a_waypoint_one_solve_reaches_only_by_a_jump_is_followed_in_half_steps(panda, hand):
    q0 = np.array(panda.nominal_q)
    c = _moved(hand, panda.fk(q0, hand), [0.0, 0.0, -0.10])  # 10 cm down in one waypoint
    naive = solve_ik(panda, [c], nominal_q=q0, seed_q=q0,
                     options=SolverOptions(restarts=4, local_restarts=4, local_spread_rad=0.05))
    assert naive.ok and np.max(np.abs(naive.q - q0) * panda.active) > 0.35  # a "jump"
    verdict = check_cartesian(panda, q0, c, [c.target], collisions=False)
    assert verdict.ok, verdict.reason
    assert verdict.relaxed is None
    d_m, _ = panda.fk(verdict.q, hand).distance_to(c.target)
    assert d_m <= np.sqrt(3) * c.position_tol_m + 1e-4


def _past_joint_5(jaco: KinematicModel, beyond_rad: float) -> tuple[np.ndarray, PoseConstraint,
                                                                    list[Pose]]:
    """A short line from the Jaco's home with joint 5 near its limit to a pose that needs it
    ``beyond_rad`` past the limit (6 joints: no other posture nearby reaches it)."""
    hand = LinkFrame("j2s6s200_end_effector")
    i = jaco.index("j2s6s200_joint_5")
    qa = np.array(jaco.nominal_q)
    qa[i] = jaco.lower[i] + 0.05
    qb = qa.copy()
    qb[i] = jaco.lower[i] - beyond_rad
    Ta, Tb = jaco.fk(qa, hand), jaco.fk(qb, hand)
    path = [Ta.interpolate(Tb, float(s)) for s in np.linspace(0.0, 1.0, 6)[1:]]
    return qa, PoseConstraint(hand, Tb, position_tol_m=0.001, angle_tol_rad=0.01,
                              name="target"), path


def test_a_target_a_fraction_of_a_degree_beyond_passes_relaxed_and_says_so(jaco):
    qa, c, path = _past_joint_5(jaco, 0.02)
    strict = check_cartesian(jaco, qa, c, path, collisions=False)
    assert not strict.ok
    assert "the target" in strict.reason and "beyond the tolerance" in strict.reason
    relaxed = check_cartesian(jaco, qa, c, path, collisions=False, relax=(0.003, 0.05))
    assert relaxed.ok, relaxed.reason
    assert relaxed.relaxed is not None and relaxed.relaxation_text().startswith("relaxed by")
    d_m, d_rad = jaco.fk(relaxed.q, c.frame).distance_to(c.target)
    assert d_rad <= c.angle_tol_rad + 0.05 + 2e-4  # within the aim plus the relaxation
    assert d_m <= np.sqrt(3) * (c.position_tol_m + 0.003) + 1e-4


def test_a_line_out_of_reach_still_fails_with_the_waypoint_and_the_miss(panda, hand):
    q0 = np.array(panda.nominal_q)
    T0 = panda.fk(q0, hand)
    c = _moved(hand, T0, [0.6, 0.0, 0.0])  # 60 cm further ahead: beyond the Panda's reach
    path = [T0.interpolate(c.target, float(s)) for s in np.linspace(0.0, 1.0, 61)[1:]]
    verdict = check_cartesian(panda, q0, c, path, collisions=False, relax=(0.003, 0.05))
    assert not verdict.ok
    assert "on the straight path: target out of reach" in verdict.reason
    assert "waypoint" in verdict.reason and "beyond the tolerance" in verdict.reason
    # the relaxation rule was applied to the waypoint too, and the reason says so
    assert "relaxed by up to 0.3 cm and 2.9 deg" in verdict.reason


def _scene(tmp_path: Path, microwave: str, mug: str, shortfall: str = SHORTFALL,
           world: str = "demo1.yaml"):  # type: ignore[no-untyped-def]
    text = (KITCHEN / world).read_text()
    assert MICROWAVE in text and MUG in text and SHORTFALL in text
    text = text.replace(MICROWAVE, microwave).replace(MUG, mug).replace(SHORTFALL, shortfall)
    # the authored straight place alone: its shortfall is the subject here (the Jaco's turned
    # alternative, which the check falls back to, is tests/execution/test_jaco_demos.py's)
    text = text.replace("alternatives: [place_from_panel_side]", "# (no alternatives)")
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    world, library, _ = load_inputs(path, KITCHEN / "cats")
    task = plan_task(world, library)
    return world, task


# the wide benchmark's seed 5: the microwave 6 cm further, 6 cm left, turned 0.8 deg
FAR = "pose: {xyz: [0.861, 0.1116, 0.72], rpy: [0, 0, -3.1282]}"
FAR_MUG = "pose: {xyz: [0.6772, -0.4892, 0.72], rpy: [0, 0, -0.7328]}"


@pytest.mark.slow
def test_the_place_stops_short_where_the_arm_cannot_reach_the_authored_depth(tmp_path):
    world, task = _scene(tmp_path, FAR, FAR_MUG, world="jaco/demo1.yaml")
    insert = task.sct.states[13]
    # the line is judged from the posture the pre-place then ends in (the home's nearest
    # that follows it): from there the Jaco reaches the authored depth or stops short
    assert insert.operation == "reach_position" and 0.0 <= stopped_short(insert) <= 0.06
    assert goal_posture(task.sct.states[12])
    report = check_sct(task.sct, world)
    assert report.ok, report.failure
    assert ("short of its target" in report.states[13].adapted) == (stopped_short(insert) > 0)
    # without the allowance (no line judged, no posture chosen) the authored depth is out of
    # reach from the posture nearest the carried mug's, and the check says so
    world0, task0 = _scene(tmp_path, FAR, FAR_MUG, "place_shortfall: 0.0", "jaco/demo1.yaml")
    assert stopped_short(task0.sct.states[13]) == 0.0
    failure = check_sct(task0.sct, world0).failure
    assert failure is not None and failure.index == 13
    assert "out of reach" in failure.reason


@pytest.mark.slow
def test_the_nominal_place_is_kept(tmp_path):
    _world, task = _scene(tmp_path, MICROWAVE, MUG)
    _world0, authored = _scene(tmp_path, MICROWAVE, MUG, "place_shortfall: 0.0")
    assert stopped_short(task.sct.states[13]) == 0.0
    assert task.sct.states[13].target.frame.offset.isclose(
        authored.sct.states[13].target.frame.offset)


# the wide benchmark's Panda seed 12: the microwave 3 cm further, 8 cm right, turned 20 deg
# towards the arm; the mug 7 cm further, 10 cm right, turned 15 deg
TURNED = "pose: {xyz: [0.8341, -0.027, 0.72], rpy: [0, 0, -2.7957]}"
TURNED_MUG = "pose: {xyz: [0.7916, -0.4994, 0.72], rpy: [0, 0, 0.2605]}"


@pytest.mark.slow
def test_the_pre_place_ends_in_the_posture_the_line_is_followed_from(tmp_path):
    world, task = _scene(tmp_path, TURNED, TURNED_MUG)
    pre = task.sct.states[12]
    assert pre.operation == "reach_full_pose" and goal_posture(pre)
    report = check_sct(task.sct, world)
    assert report.ok, report.failure
    # sought nearest the posture the mug was carried in, the line lowers link 5 onto the table
    states = list(task.sct.states)
    states[12] = replace(pre, keywords={k: v for k, v in pre.keywords.items()
                                        if k != GOAL_POSTURE})
    failure = check_sct(replace(task.sct, states=tuple(states)), world).failure
    assert failure is not None and failure.index == 13
    assert "lab_table" in failure.reason
def test_the_hand_on_its_path_gets_no_graze_allowance(panda_with_table, hand):
    # the hand pointing down 14 cm above the table top, then straight down into it: 3 cm of
    # descent puts a fingertip a few millimetres into the table. The allowance is for the
    # arm's links (their posture is the controller's); the hand is where the path puts it
    T0 = Pose.from_xyz_rpy([0.6, -0.1, 0.86], [np.pi, 0, 0])
    start = PoseConstraint(hand, T0, position_tol_m=1e-3, angle_tol_rad=0.01, name="start")
    ik = solve_ik(panda_with_table, [start], nominal_q=panda_with_table.nominal_q)
    assert ik.ok
    q0 = np.array(ik.q)
    c = _moved(hand, T0, [0.0, 0.0, -0.03])
    path = [Pose(T0.rotation, T0.translation_m - [0.0, 0.0, d]) for d in (0.01, 0.02)]
    graze = check_cartesian(panda_with_table, q0, c, [*path, c.target], collisions=True,
                            min_distance_m=-CONTACT_ALLOWANCE_M)
    assert not graze.ok and "the hand's own path" in graze.reason
    assert -CONTACT_ALLOWANCE_M < graze.min_distance_m < 0.0
    riding = riding_with(panda_with_table, "panda_hand")
    assert {"panda_hand", "panda_leftfinger", "panda_rightfinger"} <= riding
    assert "panda_link5" not in riding and "panda_link7" not in riding


def test_plan_check_and_the_entry_check_allow_the_same_graze():
    # one rule: the whole-plan check's default for Cartesian states is the allowance the
    # executor's entry check passes (tests/execution/test_cartesian_precheck.py)
    default = inspect.signature(check_sct).parameters["min_distance_m"].default
    assert default == -CONTACT_ALLOWANCE_M > -0.02


def test_a_back_off_that_folds_the_arm_onto_itself_is_blocked_as_the_controller_stops(jaco):
    # the Jaco backing off 7.7 cm from a button with joint 3 near its limit (demo 3, wide
    # seed 2): links 2 and 4 end 4 mm apart, where the controller, which keeps its own links
    # 1 cm apart, stopped the arm 5 cm short (not_tracking)
    q_press = np.array([-1.7593, 3.7534, 0.6242, 0.0856, 1.5832, -1.5720, 0.0, 0.0])
    q_back = np.array([-1.7164, 3.8158, 0.3584, 0.1352, 1.2577, -1.5291, 0.0, 0.0])
    ee = LinkFrame("j2s6s200_end_effector")
    T0, T1 = (jaco.fk(q, ee) for q in (q_press, q_back))
    c = PoseConstraint(ee, T1, position_tol_m=0.003, angle_tol_rad=0.05, name="target")
    path = [T0.interpolate(T1, s) for s in np.linspace(0.0, 1.0, 9)[1:]]
    verdict = check_cartesian(jaco, q_press, c, path, collisions=True,
                              min_distance_m=-CONTACT_ALLOWANCE_M)
    assert not verdict.ok
    assert "link_2" in verdict.reason and "link_4" in verdict.reason
    assert "the controller keeps them 1 cm apart" in verdict.reason
    assert verdict.min_distance_m < SELF_CLEARANCE_M
    # the first half of the way keeps them apart: it passes
    half = check_cartesian(jaco, q_press, replace(c, target=path[3]), path[:4],
                           collisions=True, min_distance_m=-CONTACT_ALLOWANCE_M)
    assert half.ok, half.reason


def test_a_held_object_may_graze_a_millimetre_at_the_entry_check_only(panda_with_table, hand):
    # a 2 cm cube held 12 cm along the hand's approach, lowered 1.05 cm towards the table:
    # its bottom 0.5 mm into the top. plan --check lets a held object graze nothing; the
    # entry check lets it graze HELD_GRAZE_M (what the measured grip leaves unresolved)
    from costeer.motion import Obstacle
    from costeer.motion.attached import attach, detach
    from costeer.motion.cartesian import HELD_GRAZE_M

    T0 = Pose.from_xyz_rpy([0.6, -0.1, 0.86], [np.pi, 0, 0])
    start = PoseConstraint(hand, T0, position_tol_m=1e-4, angle_tol_rad=1e-3, name="start")
    ik = solve_ik(panda_with_table, [start], nominal_q=panda_with_table.nominal_q)
    assert ik.ok
    q0 = np.array(ik.q)
    cube = Obstacle("cube/body", "box", (0.02, 0.02, 0.02), T0 @ Pose.from_xyz_rpy([0, 0, 0.12]))
    held = attach(panda_with_table, "cube", [cube], "panda_hand", q0)
    try:
        c = _moved(hand, T0, [0.0, 0.0, -0.0105], tol_m=1e-4, tol_rad=1e-3)
        verdicts = [check_cartesian(panda_with_table, q0, c, [c.target], collisions=True,
                                    min_distance_m=-CONTACT_ALLOWANCE_M, held=("cube",),
                                    held_graze_m=graze) for graze in (0.0, HELD_GRAZE_M)]
    finally:
        detach(panda_with_table, held)
    assert not verdicts[0].ok and "held/cube/body" in verdicts[0].reason
    assert verdicts[1].ok, verdicts[1].reason
    assert 0.0 < HELD_GRAZE_M <= 0.001
