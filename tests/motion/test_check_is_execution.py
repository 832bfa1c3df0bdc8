"""``plan --check`` moves as execution will (issue 10's table): modified copies of demo 1.

Each scene is a copy of ``library/kitchen/demo1.yaml`` with the microwave turned or moved
(written to a temporary folder; the shipped scenes are never edited). The runs these
verdicts predict are in ``docs/motion.md`` ("The check is what execution will do").
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from costeer.execution import SafetyLimits
from costeer.motion.feasibility import check_sct, robot_models
from costeer.motion.targets import planning_tolerances, state_target
from costeer.pipeline import load_inputs, plan_task
from costeer.robot import robot_spec

KITCHEN = Path(__file__).resolve().parents[2] / "library" / "kitchen"
MICROWAVE = "pose: {xyz: [0.80, 0.05, 0.72], rpy: [0, 0, 3.1416]}"
WORKSPACE = SafetyLimits.for_robot(robot_spec("panda_wheelchair")).workspace


def _scene(tmp_path: Path, name: str, x: float = 0.80, y: float = 0.05,
           turn_rad: float = 0.0):  # type: ignore[no-untyped-def]
    text = (KITCHEN / "demo1.yaml").read_text()
    assert MICROWAVE in text
    text = text.replace(MICROWAVE, f"pose: {{xyz: [{x}, {y}, 0.72], "
                                   f"rpy: [0, 0, {3.1416 + turn_rad:.4f}]}}")
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    world, library, _ = load_inputs(path, KITCHEN / "cats")
    task = plan_task(world, library)
    return world, task, check_sct(task.sct, world, workspace=WORKSPACE)


@pytest.mark.slow
def test_turned_minus_20_deg_the_insertion_is_followed_clear_of_table_and_door(tmp_path):
    # the run used to stop in state 13 (not_tracking: link 5 pressed onto the table, then,
    # from another posture, the elbow on the open door); the line's depth now sees the door
    # where the set opened it and the check keeps the arm's links off the microwave, so the
    # insertion is followed from a posture clear of both, and the run completes
    # (tests/execution/test_cartesian_precheck.py)
    _world, task, report = _scene(tmp_path, "minus20", turn_rad=math.radians(-20))
    assert report.ok, report.failure
    insert = report.states[13]
    assert task.sct.states[13].operation == "reach_position" and insert.motion == "cartesian"
    assert insert.held == ("red_mug",)
    assert insert.min_distance_m is not None and insert.min_distance_m > 0.0


@pytest.mark.slow
def test_a_target_a_fraction_of_a_degree_out_gets_relaxed_within_its_own_tolerance(tmp_path):
    world, task, report = _scene(tmp_path, "plus20", turn_rad=math.radians(20))
    first = report.states[1]
    assert first.ok and first.relaxed.startswith("relaxed by"), first
    # the relaxed answer still meets the state's own tolerance (its transition fires there)
    state = task.sct.states[1]
    model = robot_models(world, collisions=False)[state.robot]
    frame, goal = state_target(state, model, model.nominal_q)
    d_m, d_rad = model.fk(np.array(first.q), frame).distance_to(goal)
    tol = planning_tolerances(state.transition)
    assert d_rad > tol.angle_tol_rad  # beyond the aim, so it was relaxed
    assert d_m <= state.transition.tolerance_m and d_rad <= state.transition.angle_tolerance_rad


def test_a_home_posture_in_the_microwave_panel_is_reported_at_the_start(tmp_path):
    # moved 4 cm towards the arm and turned 0.15 rad: the fingers at home are in the panel
    # (the run stops at t = 0 with a 4.6 kN wrist force)
    _world, _task, report = _scene(tmp_path, "closer", x=0.76, y=0.01, turn_rad=-0.15)
    assert not report.ok and report.failure.index == 0
    assert "starts in collision" in report.failure.reason
    assert "lab_microwave" in report.failure.reason


def test_a_home_posture_in_the_shut_door_is_reported_at_the_start(tmp_path):
    # issue 10: turned 0.23 rad and 6 cm closer, the left finger at home is 1.1 cm inside
    # the shut door; the start check had only the fixed parts (no door, no button) and
    # found home clear, and the run met 1.7 kN at t = 0
    _world, _task, report = _scene(tmp_path, "door", x=0.738, y=0.033, turn_rad=0.23)
    assert not report.ok and report.failure.index == 0 and report.failure.at_start
    assert "starts in collision: panda_leftfinger_collision_3 / " \
           "world:lab_microwave/door_panel (-1.1 cm)" in report.failure.reason


@pytest.mark.slow
def test_out_of_reach_shows_the_closest_configuration_and_the_miss(tmp_path):
    _world, _task, report = _scene(tmp_path, "far", x=1.5)
    failure = report.failure
    assert failure is not None and failure.index == 1
    assert "closest configuration found (q = [" in failure.reason
    assert "cm and" in failure.reason and "beyond the tolerance" in failure.reason
    assert failure.q is not None


def test_pour_states_moved_by_the_held_bottle_are_checked():
    world, library, _ = load_inputs(KITCHEN / "pour.yaml", KITCHEN / "cats")
    task = plan_task(world, library)
    report = check_sct(task.sct, world, workspace=WORKSPACE)
    assert report.ok, [(s.index, s.reason) for s in report.states if not s.ok]
    tip = [s for s in task.sct.states
           if s.motion_ref is not None and s.motion_ref.anchor == "green_bottle"]
    assert len(tip) == 4  # bring (2), pour, tilt back: all move the bottle's tip
    by_index = {s.index: s for s in report.states}
    for state in tip:
        check = by_index[state.index]
        assert check.reason == "ok" and check.motion != "-", check
        assert check.held == ("green_bottle",)
    # the pour turns the bottle by the state's threshold about the cup's axis
    pour = next(s for s in tip if s.operation == "rotate_about")
    before = by_index[pour.index - 1].q
    after = by_index[pour.index].q
    model = robot_models(world, collisions=False)["edan_arm"]
    R0 = model.fk(np.array(before), "panda_hand").rotation
    R1 = model.fk(np.array(after), "panda_hand").rotation
    turned = math.acos(max(-1.0, min(1.0, (np.trace(R0.T @ R1) - 1) / 2)))
    assert abs(turned - abs(pour.transition.threshold)) < 0.06


@pytest.mark.slow
def test_an_open_door_is_where_the_facts_put_it(tmp_path):
    # the door starts open (no (enclosed lab_microwave) in init) and swings over the spot
    # where the mug stands: the mug's pre-grasp is taken by the door's panel
    text = (KITCHEN / "demo1.yaml").read_text()
    mug = "pose: {xyz: [0.72, -0.40, 0.72], rpy: [0, 0, 0]}"
    assert mug in text and "  - (enclosed lab_microwave)\n" in text
    text = text.replace(mug, "pose: {xyz: [0.50, 0.33, 0.72], rpy: [0, 0, 0]}")
    path = tmp_path / "door_open.yaml"
    path.write_text(text.replace("  - (enclosed lab_microwave)\n", ""))
    world, library, _ = load_inputs(path, KITCHEN / "cats")
    task = plan_task(world, library)
    report = check_sct(task.sct, world, workspace=WORKSPACE)
    assert not report.ok
    assert "door_panel" in report.failure.reason and "target is taken" in report.failure.reason
