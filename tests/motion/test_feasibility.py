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
def test_demos_one_and_two_are_checked_and_every_verdict_is_explained(demo):
    world, library, _ = load_inputs(KITCHEN / demo, KITCHEN / "cats")
    task = plan_task(world, library)
    report = check_sct(task.sct, world)
    assert report.states and report.states[0].index == 0
    for s in report.states:
        assert s.ok or s.reason not in ("ok", "")
    assert report.ok == all(s.ok for s in report.states) and (
        report.ok or report.failure is report.states[-1])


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
