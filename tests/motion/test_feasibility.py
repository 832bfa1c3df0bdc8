"""Feasibility of generated SCTs: the demos are checked in sequence; unreachable plans are
reported and repaired by replanning without the failing grounding."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from costeer.geometry import Pose
from costeer.motion.feasibility import check_and_repair, check_sct, robot_models
from costeer.pipeline import load_inputs, plan_task

KITCHEN = Path(__file__).resolve().parents[2] / "library" / "kitchen"


@pytest.fixture(scope="module")
def demo3():
    world, library, _ = load_inputs(KITCHEN / "demo3.yaml", KITCHEN / "cats")
    return world, library


@pytest.mark.slow
def test_demo3_is_feasible_state_by_state(demo3):
    world, library = demo3
    task = plan_task(world, library)
    report = check_sct(task.sct, world)
    assert report.ok, [s.reason for s in report.states if not s.ok]
    assert len(report.states) == len(task.sct.states)
    motions = [s for s in report.states if s.reason == "ok"]
    assert motions and all(s.residual <= 2e-5 for s in motions)
    assert set(report.trajectories) == {s.index for s in motions}
    json.dumps(report.to_dict())


@pytest.mark.slow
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
            assert check.motion in ("trajectory", "path")
    grasp = next(s.index for s in task.sct.states
                 if any(e.atom.predicate == "grasped" and e.positive for e in s.block_effect))
    release = next(s.index for s in task.sct.states
                   if any(e.atom.predicate == "grasped" and not e.positive for e in s.block_effect))
    for s in report.states:  # the mug is carried exactly between the grasp and the release
        assert s.held == (("red_mug",) if grasp < s.index <= release else ()), s.index
    # the straight motion to the mug's pre-grasp hits the microwave: a path goes around it
    assert any(s.motion == "path" for s in report.states)
    json.dumps(report.to_dict())


@pytest.mark.slow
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
