"""A set's declared alternatives (the mug's grasp by the handle): loaded and checked from the
world file, chosen after planning when the authored set (and every symmetric copy) is out of
reach, and tried next when the authored grounding is excluded; the planner gives a grounding
up only when every variant is excluded."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from costeer.errors import WorldError
from costeer.geometry import Pose
from costeer.pipeline import load_inputs, plan_task
from costeer.resources import default_cats, library_dir
from costeer.sct.alternatives import variants
from costeer.symbolic import GroundedAction
from costeer.world import load_world

DEMO1 = library_dir() / "kitchen" / "demo1.yaml"
GRASP = GroundedAction("_container.grasp", ("lab_table", "red_mug", "edan_arm"))
BY_HANDLE = replace(GRASP, sets=(("red_mug", "grasp", "grasp_by_handle"),))


def _world(yaw_deg: float = 0.0):  # type: ignore[no-untyped-def]
    world, library, _ = load_inputs(DEMO1, default_cats())
    mug = world.instances["red_mug"]
    pose = Pose.from_xyz_rpy(mug.pose.translation_m, (0, 0, math.radians(yaw_deg)))
    return world.with_instance_pose("red_mug", pose), library


def _grasp_step(sct):  # type: ignore[no-untyped-def]
    return next(s for s in sct.plan if s.action == "_container.grasp")


def _edited(tmp_path, old: str, new: str):  # type: ignore[no-untyped-def]
    text = DEMO1.read_text()
    assert old in text
    path = tmp_path / "demo1.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_the_grasp_has_the_handle_grasp_as_its_variant():
    world, library = _world()
    turned = [replace(GRASP, sets=(("red_mug", "grasp", f"grasp_by_handle_{side}"),))
              for side in ("left", "right")]
    assert variants(library, world, GRASP) == [GRASP, BY_HANDLE, *turned]  # in file order
    assert variants(library, world, BY_HANDLE) == variants(library, world, GRASP)
    opening = GroundedAction("_microwave.open", ("lab_microwave", "edan_arm"))
    turned = [replace(opening, sets=(("lab_microwave", "open", name),))
              for name in ("open_turned", "open_from_arm_side")]  # +20 deg, -10 deg
    assert variants(library, world, opening) == [opening, *turned]
    closing = GroundedAction("_microwave.close", ("lab_microwave", "edan_arm"))
    assert variants(library, world, closing) == [closing]  # its set declares none
    assert str(BY_HANDLE) == str(GRASP) + " using red_mug.sets.grasp_by_handle"
    assert BY_HANDLE.base == GRASP and GRASP.base is GRASP
    assert BY_HANDLE.to_dict()["sets"] == [["red_mug", "grasp", "grasp_by_handle"]]


@pytest.mark.parametrize(("old", "new", "says"), [
    ("alternatives: [grasp_by_handle,", "alternatives: [grasp_by_hande,",
     "did you mean 'grasp_by_handle'"),
    ("alternatives: [grasp_by_handle,", "alternatives: [grasp,", "not another set"),
    ("alternatives: [grasp_by_handle, grasp_by_handle_left, grasp_by_handle_right]",
     "alternatives: grasp_by_handle", "a list of set names"),
    ("          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}\n\ninit:", "\ninit:",
     "set 'grasp_by_handle_right' lacks entries of 'grasp' for 'edan_arm': lift_axis"),
])
def test_a_bad_alternatives_entry_is_refused_at_its_line(tmp_path, old, new, says):
    path = _edited(tmp_path, old, new)
    with pytest.raises(WorldError) as err:
        load_world(path)
    line = next(i for i, t in enumerate(path.read_text().splitlines(), 1)
                if "alternatives:" in t and "grasp" in t)  # the mug's (the open set's first)
    assert says in str(err.value) and f"demo1.yaml:{line}:" in str(err.value)


def test_the_sets_variant_grounds_the_cat_on_the_alternative_set():
    from costeer.sct import generate

    world, library = _world()
    sct = generate([GRASP, BY_HANDLE], library, world)
    names = {i: {s.target.frame.name for s in sct.states
                 if s.action_index == i and s.target.kind == "frame"} for i in (0, 1)}
    assert "red_mug/grasp/edan_arm/grasp" in names[0]
    assert "red_mug/grasp_by_handle/edan_arm/grasp" in names[1]
    assert not any("/grasp/" in n for n in names[1])


@pytest.mark.slow
def test_the_authored_grasp_stays_where_the_arm_reaches_it():
    world, library = _world(0.0)
    step = _grasp_step(plan_task(world, library).sct)
    assert step == GRASP and not step.sets


@pytest.mark.slow
def test_the_handle_towards_the_arm_takes_the_mug_by_the_handle():
    world, library = _world(180.0)
    sct = plan_task(world, library).sct
    step = _grasp_step(sct)
    assert step == BY_HANDLE
    grasp = next(s for s in sct.states if s.target.kind == "frame"
                 and s.target.frame.name == "red_mug/grasp_by_handle/edan_arm/grasp")
    # the hand meets the handle, which faces the arm (world -X), the mug's body beyond it
    mug = world.instances["red_mug"].pose
    hand = grasp.target.frame.pose_world
    towards_arm = hand.translation_m[:2] - mug.translation_m[:2]
    assert towards_arm[0] < -0.1 and abs(towards_arm[1]) < 0.01
    assert np.dot(hand.axis("z")[:2], -towards_arm) > 0.99 * np.linalg.norm(towards_arm)


@pytest.mark.slow
def test_an_excluded_variant_is_replaced_by_the_next_and_the_last_gives_the_grounding_up():
    world, library = _world(0.0)
    task = plan_task(world, library, exclude=[GRASP])
    assert _grasp_step(task.sct) == BY_HANDLE  # reachable or not, the next variant is tried
    every = variants(library, world, GRASP)
    task = plan_task(world, library, exclude=every[:2])
    assert _grasp_step(task.sct) in every[2:]  # the turned handle grasps are left
    none = plan_task(world, library, exclude=every)
    assert not none.found  # the only grasp of the mug is given up: no plan


@pytest.mark.slow
def test_the_panda_presses_the_button_turned_from_the_arm_side_where_straight_is_out_of_reach():
    # demo 2 with the microwave close and turned (wide seed 16 of bench execute, written
    # out): the straight approach to the button asks joint 5 past its limit (0.8 cm and
    # 2.5 deg beyond after 65 attempts); a turned alternative (demo 1's +20 deg first, then
    # -10 deg from the arm's side) is chosen and the check passes it
    from costeer.motion.feasibility import check_sct
    from costeer.robot.models import robot_spec

    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo2.yaml", default_cats())
    world = world.with_instance_pose(
        "lab_microwave", Pose.from_xyz_rpy([0.8605, -0.013, 0.72], (0.0, 0.0, -2.9709)))
    world = world.with_instance_pose(
        "red_mug", Pose.from_xyz_rpy([0.8184, 0.0887, 0.735], (0.0, 0.0, 0.2624)))
    opening = GroundedAction("_microwave.open", ("lab_microwave", "edan_arm"))
    panel_side = replace(opening, sets=(("lab_microwave", "open", "open_turned"),))
    turned = replace(opening, sets=(("lab_microwave", "open", "open_from_arm_side"),))
    assert variants(library, world, opening) == [opening, panel_side, turned]
    sct = plan_task(world, library).sct
    assert sct is not None
    assert sct.plan[0] in (panel_side, turned)  # the first turned press the screen reaches
    arm = world.instance("edan_arm")
    workspace = robot_spec(arm.robot).workspace_in_world(arm.pose)
    states = [s for s in sct.states if s.action_index == 0]
    report = check_sct(replace(sct, states=tuple(states)), world, workspace=workspace)
    assert report.ok, report.failure


def test_the_panda_presses_with_the_hand_turned_where_square_to_the_panel_is_out_of_reach():
    """Wide scene 16 (the microwave 6 cm further, turned 10 deg towards the arm): the hand
    square to the panel puts joint 5 at its limit, out of reach; the open set's alternative,
    the hand turned 20 deg about the vertical through the fingertip, is accepted, its
    fingertip starting on the button's normal, 2 cm out."""
    from costeer.run.check import check_as_executed
    from costeer.sim import sample_wide_scene

    world, library = _world()
    report = check_as_executed(sample_wide_scene(world, 16).world, library)
    assert report.ok and report.task is not None  # chosen when planning: the IK screen
    sct = report.task.sct
    assert str(sct.plan[0]) == "_microwave.open(lab_microwave, edan_arm) using " \
        "lab_microwave.sets.open_turned"
    start, approach = sct.states[1], sct.states[3]
    assert start.target.frame.name == "lab_microwave/open_turned/edan_arm/start_button"
    assert approach.target.frame.name == "lab_microwave/button_approach"
    hand, button = start.target.frame.pose_world, approach.target.frame.pose_world
    normal = button.axis("z")
    turn = math.degrees(math.acos(float(np.dot(-hand.axis("z"), normal))))
    assert turn == pytest.approx(20.0, abs=0.1)
    tip = hand.translation_m + 0.105 * hand.axis("z") - button.translation_m
    assert np.linalg.norm(np.cross(tip, normal)) < 1e-3
    assert float(np.dot(tip, normal)) == pytest.approx(0.02, abs=1e-3)
