"""Feasibility of generated SCTs: the demos are checked in sequence; unreachable plans are
reported and repaired by replanning without the failing grounding (another mug)."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion.feasibility import check_and_repair, check_sct, robot_models
from costeer.pipeline import load_inputs, parse_goal, plan_task

KITCHEN = Path(__file__).resolve().parents[2] / "library" / "kitchen"


@pytest.fixture(scope="module")
def demo3():
    world, library, _ = load_inputs(KITCHEN / "demo3.yaml", KITCHEN / "cats")
    return world, library


def test_demo3_is_feasible_state_by_state(demo3):
    world, library = demo3
    task = plan_task(world, library)
    report = check_sct(task.sct, world)
    assert report.ok, [s.reason for s in report.states if not s.ok]
    assert len(report.states) == len(task.sct.states)
    motions = [s for s in report.states if s.reason == "ok"]
    assert motions and all(s.residual <= 2e-5 for s in motions)
    # planned states keep their joint trajectory; Cartesian ones are followed waypoint by
    # waypoint, as the executor's Cartesian controller moves
    assert set(report.trajectories) == {s.index for s in motions if s.motion != "cartesian"}
    by_index = {s.index: s for s in report.states}
    for state in task.sct.states:
        if by_index[state.index].reason == "ok":
            expected = ("trajectory", "path") if state.mapping.kind == "path_start_stop" \
                else ("cartesian",)
            assert by_index[state.index].motion in expected, state.index
    json.dumps(report.to_dict())


@pytest.mark.parametrize("demo", ["demo1.yaml", "demo2.yaml"])
def test_demos_one_and_two_are_feasible_carrying_the_mug(demo):
    world, library, _ = load_inputs(KITCHEN / demo, KITCHEN / "cats")
    task = plan_task(world, library)
    report = check_sct(task.sct, world)
    assert report.ok, [(s.index, s.reason) for s in report.states if not s.ok]
    assert len(report.states) == len(task.sct.states)
    by_index = {s.index: s for s in report.states}
    for state in task.sct.states:
        check = by_index[state.index]
        if check.reason == "ok":  # every motion is collision free (no penetration)
            assert check.min_distance_m is None or check.min_distance_m >= 0.0
            assert check.motion in ("trajectory", "path", "cartesian")
    grasp = next(s.index for s in task.sct.states
                 if any(e.atom.predicate == "grasped" and e.positive for e in s.block_effect))
    release = next(s.index for s in task.sct.states
                   if any(e.atom.predicate == "grasped" and not e.positive for e in s.block_effect))
    for s in report.states:  # the mug is carried exactly between the grasp and the release
        assert s.held == (("red_mug",) if grasp < s.index <= release else ()), s.index
    # demo 1: the straight motion to the mug's pre-grasp hits the microwave: a path goes
    # around it (demo 2's pre-grasp inside the microwave is reached by the trajectory)
    if demo == "demo1.yaml":
        assert any(s.motion == "path" for s in report.states)
    json.dumps(report.to_dict())


def test_out_of_reach_target_is_reported_and_replanning_is_tried(demo3):
    world, library = demo3
    far = world.with_instance_pose("lab_microwave", Pose.from_xyz_rpy([2.6, 0.05, 0.72],
                                                                       [0, 0, 3.1416]))
    models = robot_models(far, collisions=False)
    task = plan_task(far, library)
    report = check_sct(task.sct, far, models=models, collisions=False)
    assert not report.ok
    failure = report.failure
    assert failure.operation == "reach_full_pose" and "out of reach" in failure.reason
    repair = check_and_repair(far, library, models=models, collisions=False)
    assert not repair.ok
    first, last = repair.attempts[0], repair.attempts[-1]
    assert "_microwave.open(lab_microwave, edan_arm)" in first.reason
    assert "_microwave.open(lab_microwave, edan_arm)" in last.excluded
    assert last.plan == () and "no plan" in last.reason
    json.dumps(repair.to_dict())


@pytest.fixture(scope="module")
def two_mugs(tmp_path_factory):
    """Demo 1 with a second mug on the table, and a CAT library whose grasp also makes
    ``(taken_from ?surface)`` true: a goal that either mug satisfies."""
    folder = tmp_path_factory.mktemp("two_mugs")
    text = (KITCHEN / "demo1.yaml").read_text()
    red = text[text.index("  red_mug:"):text.index("init:")]
    x, y, z = load_inputs(KITCHEN / "demo1.yaml", KITCHEN / "cats")[0].instances[
        "red_mug"].pose.translation_m
    # the second mug 13 cm to the right of the first, on the same table
    blue, n = re.subn(r"pose: \{xyz: \[[^\]]*\]", f"pose: {{xyz: [{x}, {y - 0.13}, {z}]",
                      red.replace("red_mug", "blue_mug"), count=1)
    assert n == 1
    text = text.replace("init:", blue + "init:", 1).replace(
        "  - (on red_mug lab_table)", "  - (on red_mug lab_table)\n  - (on blue_mug lab_table)")
    (folder / "world.yaml").write_text(text)
    cats = folder / "cats"
    shutil.copytree(KITCHEN / "cats", cats)
    grasp = cats / "_container.grasp.cat"
    lift = "effect = (and (not (on ?cont ?sur)))"
    assert lift in grasp.read_text()
    grasp.write_text(grasp.read_text().replace(
        lift, "effect = (and (not (on ?cont ?sur)) (taken_from ?sur))"))
    world, library, warnings = load_inputs(folder / "world.yaml", cats)
    assert not warnings
    return world, library, parse_goal("(taken_from lab_table)", world, library)


def test_repair_takes_the_other_mug_when_the_chosen_one_is_out_of_reach(two_mugs):
    world, library, goal = two_mugs
    (step,) = plan_task(world, library, goal).result.steps
    chosen = step.args[1]
    other = ({"red_mug", "blue_mug"} - {chosen}).pop()
    # Poses do not enter the symbolic task: the planner picks the same mug again, but now it
    # stands at the far corner of the table, 1.3 m from the arm's base.
    far = world.with_instance_pose(chosen, Pose.from_xyz_rpy([1.05, 0.5, 0.72]))
    repair = check_and_repair(far, library, goal)
    assert repair.ok, [a.reason for a in repair.attempts]
    first, last = repair.attempts[0], repair.attempts[-1]
    bad = f"_container.grasp(lab_table, {chosen}, edan_arm)"
    assert first.plan == (bad,) and "target out of reach" in first.reason
    # the grounding, then each of its variants (the mug's handle grasps), one at a time
    assert last.excluded[0] == bad and all(e.startswith(bad) for e in last.excluded)
    assert last.plan == (f"_container.grasp(lab_table, {other}, edan_arm)",)
    assert last.report is not None and last.report.ok
    assert repair.task.result.steps[0].args[1] == other


def test_the_check_is_deterministic():
    world, library, _ = load_inputs(KITCHEN / "demo1.yaml", KITCHEN / "cats")
    task = plan_task(world, library)
    models = robot_models(world)
    first, second = (check_sct(task.sct, world, models=models) for _ in range(2))
    assert first.trajectories.keys() == second.trajectories.keys()
    for k, traj in first.trajectories.items():
        assert np.array_equal(traj.knots_q, second.trajectories[k].knots_q), k
    # and the shared models were left as they were built: no loose object stays behind
    assert not any("mug" in a + b for _d, a, b in models["edan_arm"].distances(
        models["edan_arm"].nominal_q, 5.0))


def _failing_at(index_from_end: int):  # type: ignore[no-untyped-def]
    """A checker whose verdict fails one state (counted from the SCT's end), all others ok."""
    from costeer.motion.feasibility import FeasibilityReport, StateCheck

    def checker(sct, _world):  # type: ignore[no-untyped-def]
        bad = len(sct.states) - index_from_end
        states = tuple(StateCheck(s.index, s.operation, s.robot, s.index != bad, 0.0, 0.0,
                                  "blocked (fake)" if s.index == bad else "ok")
                       for s in sct.states[:bad + 1])
        return FeasibilityReport(False, states)
    return checker


def test_a_state_failing_after_the_goal_holds_is_what_recovery_finishes(demo3):
    # demo 3's last state backs off from the button, after the door is open: execution stops
    # there, and its recovery reads the door open and finds the goal reached
    world, library = demo3
    late = check_and_repair(world, library, checker=_failing_at(1))
    assert late.ok and len(late.attempts) == 1
    assert "the goal holds before state" in late.attempts[0].reason
    assert "blocked (fake)" in late.attempts[0].reason
    # a state failing before the button is pressed is a failure, replanned and rejected
    early = check_and_repair(world, library, checker=_failing_at(len(late.task.sct.states)))
    assert not early.ok


def test_a_failure_after_the_door_opened_is_checked_as_the_recovery_replans_it():
    # demo 1: a state of the grasp fails after the microwave's door was opened; execution's
    # recovery replans from the facts then (the door open) and runs grasp and place: the
    # check accepts when that plan checks out, and keeps the plan execution starts with
    world, library, _ = load_inputs(KITCHEN / "demo1.yaml", KITCHEN / "cats")
    first = plan_task(world, library).sct
    grasp = next(s.index for s in first.states if s.action_index == 1)
    seen: list[tuple[str, ...]] = []

    def checker(resumed_ok: bool):  # type: ignore[no-untyped-def]
        def check(sct, checked_world):  # type: ignore[no-untyped-def]
            from costeer.motion.feasibility import FeasibilityReport, StateCheck

            seen.append(tuple(str(a) for a in sct.plan))
            resumed = all(a.predicate != "enclosed" for a in checked_world.init)
            bad = None if resumed and resumed_ok else (1 if resumed else grasp + 1)
            states = tuple(StateCheck(s.index, s.operation, s.robot, s.index != bad, 0.0, 0.0,
                                      "blocked (fake)" if s.index == bad else "ok")
                           for s in sct.states if bad is None or s.index <= bad)
            return FeasibilityReport(bad is None, states)
        return check

    repair = check_and_repair(world, library, checker=checker(True))
    assert repair.ok and "feasible after a recovery" in repair.attempts[-1].reason
    assert [str(a) for a in repair.task.sct.plan] == [str(a) for a in first.plan]
    assert len(seen[1]) == 2  # the recovery's plan: grasp and place, the door already open
    assert not check_and_repair(world, library, checker=checker(False)).ok
