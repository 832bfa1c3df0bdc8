"""A turned mug is grasped through its symmetry: the grasp set turns about the mug's axis
(the template's ``symmetry``) to a copy the arm reaches, with the handle kept behind the body,
the same in ``plan --check`` and in execution (both plan through ``plan_task``)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion.feasibility import check_sct
from costeer.objects.symmetry import HAND_CLEARANCE_RAD, clear_turns, symmetry_of
from costeer.pipeline import load_inputs, plan_task
from costeer.resources import default_cats, library_dir


def _world(yaw_deg: float | None = None):  # type: ignore[no-untyped-def]
    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo1.yaml", default_cats())
    if yaw_deg is not None:
        mug = world.instances["red_mug"]
        pose = Pose.from_xyz_rpy(mug.pose.translation_m, (0, 0, math.radians(yaw_deg)))
        world = replace(world, instances={**world.instances, "red_mug": replace(mug, pose=pose)})
    return world, library


def _grasp_frames(sct):  # type: ignore[no-untyped-def]
    return {s.target.frame.name.rsplit("/", 1)[-1]: s.target.frame for s in sct.states
            if s.target.kind == "frame" and s.target.frame.name.startswith("red_mug/grasp/")}


def _handle_gap(world, frame) -> float:  # type: ignore[no-untyped-def]
    """The smallest angle around the mug's axis between the hand's side and the handle."""
    sym = symmetry_of(world, "red_mug")
    assert sym is not None
    hand = sym.azimuth(np.asarray(frame.offset.translation_m))
    return min(abs(math.remainder(hand - sym.azimuth(p), 2 * math.pi))
               for p in sym.except_points_m)


def test_the_template_symmetry_gives_turns_that_keep_the_handle_behind_the_body():
    world, _ = _world()
    sym = symmetry_of(world, "red_mug")
    assert sym is not None and sym.axis == "z" and len(sym.except_points_m) == 24
    turns = clear_turns(sym, np.array([-0.099, 0.0, 0.05]))
    assert turns[0] == 0.0 and len(turns) > 3
    assert all(abs(t) < math.radians(90) for t in turns)  # never round to the handle's side
    hand = sym.azimuth(np.array([-0.099, 0.0, 0.05]))
    for t in turns[1:]:
        gap = min(abs(math.remainder(hand + t - sym.azimuth(p), 2 * math.pi))
                  for p in sym.except_points_m)
        assert gap >= HAND_CLEARANCE_RAD
    assert symmetry_of(world, "lab_microwave") is None  # no symmetry declared


@pytest.mark.slow
def test_an_unturned_mug_keeps_the_authored_grasp():
    world, library = _world()
    frames = _grasp_frames(plan_task(world, library).sct)
    spec = world.instances["red_mug"].sets["grasp"]["edan_arm"]["pre_grasp"]
    assert frames["pre_grasp"].offset.isclose(spec.offset, atol_m=1e-9, atol_rad=1e-9)


@pytest.mark.slow
def test_a_turned_mug_is_grasped_from_a_reachable_symmetric_copy_in_the_check():
    world, library = _world(150.0)  # the handle towards the arm: the authored grasp is behind
    sct = plan_task(world, library).sct
    frames = _grasp_frames(sct)
    spec = world.instances["red_mug"].sets["grasp"]["edan_arm"]["pre_grasp"]
    assert not frames["pre_grasp"].offset.isclose(spec.offset, atol_m=1e-6, atol_rad=1e-6)
    assert _handle_gap(world, frames["grasp"]) >= HAND_CLEARANCE_RAD - 1e-9
    mug = world.instances["red_mug"].pose
    for f in frames.values():  # the world pose and the live anchor agree (what execution reads)
        assert f.pose_world is not None and f.pose_world.isclose(mug @ f.offset, atol_m=1e-9,
                                                                 atol_rad=1e-9)
    # every frame of the set turned by the same rotation about the mug's axis
    turns = {round(math.atan2(*(f.offset.rotation @ spec.offset.rotation.T)[[1, 0], 0]), 9)
             for f in frames.values() if f.name.endswith(("pre_grasp", "/grasp"))}
    assert len(turns) == 1
    # the check of the grasp itself (from the arm's nominal posture): every state reachable
    grasp = replace(sct, states=tuple(s for s in sct.states if s.action == "_container.grasp"))
    report = check_sct(grasp, world)
    assert report.ok, report.failure


@pytest.mark.slow
def test_execution_grasps_the_turned_mug_through_the_same_copy():
    from costeer.pipeline import parse_goal
    from costeer.run import RunSetup, run_task

    world, library = _world(150.0)
    goal = parse_goal("(grasped red_mug edan_arm)", world, library)
    planned = _grasp_frames(plan_task(world, library, goal).sct)
    report = run_task(RunSetup(autonomy="auto", recover=False), world, library, goal)
    r = report.result
    # the authored pre-grasp is ~20 cm out of the arm's reach (the check says so); only the
    # turned copy can be executed, and the hand then holds the mug
    assert r.success and r.goal_satisfied and report.physics_agrees, r.fault
    assert "(grasped red_mug edan_arm)" in report.physics_facts
    again = _grasp_frames(plan_task(world, library, goal).sct)
    assert all(again[k].offset.isclose(planned[k].offset) for k in planned)
