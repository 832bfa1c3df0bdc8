"""The symmetric grasp screen judges collisions, not reach alone: with the microwave moved next
to the mug (a wide-spread scene, poses written out), the nearest reachable turns of the mug's
grasp put the Panda's wrist into the microwave's panel at the pre-grasp; the screen takes a
turn the check accepts, and the whole-SCT check then passes the grasp."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from costeer.geometry import Pose
from costeer.motion.feasibility import check_sct
from costeer.motion.grasp_screen import GraspScreen
from costeer.motion.model import KinematicModel
from costeer.objects.symmetry import clear_turns, symmetry_of
from costeer.pipeline import load_inputs, plan_task
from costeer.resources import default_cats, library_dir
from costeer.sct.turn import set_frame_prefix, turn_set_frames

_POSES = {  # seed 10 of ``bench execute --spread wide`` (Panda, demo 1), written out
    "lab_microwave": Pose.from_xyz_rpy([0.8378, 0.1183, 0.72], (0.0, 0.0, 3.077)),
    "red_mug": Pose.from_xyz_rpy([0.8114, -0.3349, 0.72], (0.0, 0.0, -1.017)),
}


_DEMO2_SEED15 = {  # seed 15 of ``bench execute --spread wide`` (Panda, demo 2), written out
    "lab_microwave": Pose.from_xyz_rpy([0.8385, 0.1132, 0.72], (0.0, 0.0, 3.0058)),
    "red_mug": Pose.from_xyz_rpy([0.8236, 0.2164, 0.735], (0.0, 0.0, -0.2065)),
}


def _world(demo: str = "demo1.yaml", poses=_POSES):  # type: ignore[no-untyped-def]
    world, library, _ = load_inputs(library_dir() / "kitchen" / demo, default_cats())
    instances = {**world.instances,
                 **{n: replace(world.instances[n], pose=p) for n, p in poses.items()}}
    return replace(world, instances=instances), library


def _grasp_states(sct):  # type: ignore[no-untyped-def]
    return [s for s in sct.states if s.action == "_container.grasp"]


def _turn_of(sct, world) -> float:  # type: ignore[no-untyped-def]
    """The turn (about the mug's axis) of the planned pre-grasp from the authored one."""
    pre = next(s.target.frame for s in sct.states
               if s.target.frame is not None and s.target.frame.name.endswith("/pre_grasp"))
    spec = world.instances["red_mug"].sets["grasp"]["edan_arm"]["pre_grasp"]
    R = pre.offset.rotation @ spec.offset.rotation.T
    return math.atan2(R[1, 0], R[0, 0])


def _planned_grasp(world, library):  # type: ignore[no-untyped-def]
    """The planned SCT, its grasp states, the first frame target's index, its set-frame
    prefix (the authored grasp set's) and the turn of the copy the screen chose [rad]."""
    sct = plan_task(world, library).sct
    assert sct is not None
    grasp = _grasp_states(sct)
    first = min(s.index for s in grasp if s.target.kind == "frame")
    prefix = set_frame_prefix(sct.states[first].target.frame)
    assert prefix == "red_mug/grasp/edan_arm/"
    return sct, grasp, first, prefix, _turn_of(sct, world)


@pytest.mark.slow
def test_the_screen_skips_turns_whose_pre_grasp_touches_the_microwave():
    world, library = _world()
    sct, grasp, first, prefix, chosen = _planned_grasp(world, library)

    # judge the copies nearer the authored grasp than the chosen one, as the screen does
    sym = symmetry_of(world, "red_mug")
    assert sym is not None
    authored = world.instances["red_mug"].sets["grasp"]["edan_arm"]["grasp"]
    turns = clear_turns(sym, authored.offset.translation_m)
    model = KinematicModel.for_robot("panda_wheelchair",
                                     T_world_robot=world.instance("edan_arm").pose)
    index = grasp[0].action_index
    nearer = [t for t in turns if abs(t) < abs(chosen) - 1e-6]
    assert nearer, "the authored grasp itself was chosen: the scene no longer tests this"
    with GraspScreen(model, world, sct, first) as screen:
        verdicts = []
        for t in nearer:
            copy = turn_set_frames(sct, index, prefix, sym.turn(t - chosen))
            verdicts.append(screen.judge([s for s in copy.states
                                          if s.action_index == index and s.index >= first]))
        mine = screen.judge([s for s in sct.states
                             if s.action_index == index and s.index >= first])
    # the old rule took the nearest reachable turn: it puts the arm into the microwave
    old_rule = next(v for v in verdicts if v.reachable)
    assert not old_rule.clear and old_rule.clearance_m < 0.0, old_rule.reason
    assert "touches the scene" in old_rule.reason
    assert mine.reachable and mine.clear and mine.clearance_m >= 0.0, mine.reason

    # the check (the same scene, execution's planner) passes every state of the grasp
    report = check_sct(sct, world)
    last = max(s.index for s in grasp)
    failure = report.failure
    assert failure is None or failure.index > last, failure


@pytest.mark.slow
def test_the_screen_judges_from_where_the_check_leaves_the_arm_before_the_grasp():
    # demo 2: the arm opens the microwave first, so the grasp starts at the button, not at
    # home; a copy judged from home was called clear and the check then failed its line
    import numpy as np

    from costeer.motion.grasp_screen import arm_model
    from costeer.robot.models import robot_spec

    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo2.yaml", default_cats())
    sct = plan_task(world, library).sct
    assert sct is not None
    first = min(s.index for s in _grasp_states(sct) if s.target.kind == "frame")
    assert first > 0
    arm = world.instance("edan_arm")
    model = arm_model(arm.robot, arm.pose)
    with GraspScreen(model, world, sct, first) as screen:
        start = screen.start_q
        verdict = screen.judge([s for s in sct.states
                                if s.action_index == sct.states[first].action_index
                                and s.index >= first])
    assert start is not None
    workspace = robot_spec(arm.robot).workspace_in_world(arm.pose)
    report = check_sct(sct, world, workspace=workspace)
    ends = [c.q for c in report.states[:first] if c.q is not None]
    assert np.allclose(start, ends[-1], atol=1e-6)
    assert np.abs(start - np.asarray(model.nominal_q)).max() > 0.3  # not home
    # the screen's word on the chosen copy is the check's
    last = max(s.index for s in _grasp_states(sct))
    failure = report.failure
    assert verdict.clear == (failure is None or failure.index > last), (verdict, failure)


@pytest.mark.slow
def test_a_copy_the_check_accepts_comes_before_one_whose_line_is_out_of_reach():
    # demo 2, the mug deep in the microwave set back: no copy is clear. The authored grasp's
    # line into the cavity stops mid-way with the wrist at its limit; a turned copy's line
    # grazes the microwave's floor with link 5, within the check's allowance. The screen
    # used to fall back to the authored copy (the check rejected the scene); it takes the
    # one the check accepts.
    from costeer.motion.grasp_screen import arm_model
    from costeer.robot.models import robot_spec

    world, library = _world("demo2.yaml", _DEMO2_SEED15)
    sct, grasp, first, prefix, chosen = _planned_grasp(world, library)
    assert abs(chosen) > 1e-6, "the authored grasp was kept"
    sym = symmetry_of(world, "red_mug")
    assert sym is not None
    arm = world.instance("edan_arm")
    model = arm_model(arm.robot, arm.pose)
    index = grasp[0].action_index
    authored = turn_set_frames(sct, index, prefix, sym.turn(-chosen))
    with GraspScreen(model, world, sct, first) as screen:
        old = screen.judge([s for s in authored.states
                            if s.action_index == index and s.index >= first])
        mine = screen.judge([s for s in sct.states
                             if s.action_index == index and s.index >= first])
    assert old.reachable and not old.clear and not old.acceptable, old
    assert "out of reach" in old.reason, old.reason
    assert mine.acceptable or mine.clear, mine
    report = check_sct(sct, world, workspace=robot_spec(arm.robot).workspace_in_world(arm.pose))
    last = max(s.index for s in grasp)
    failure = report.failure
    assert failure is None or failure.index > last, failure
