"""The humanoid kitchen task end to end: Fast Downward plans the CATs, the G1 walks to the
table's stance frame and reaches the mug in MuJoCo (supervised and shared control), and
``plan --check`` checks the walk by the footstep planner and the reach standing."""

from __future__ import annotations

import json

import pytest

from costeer.cli import main


@pytest.fixture(scope="module")
def humanoid(kitchen, cats_dir):
    from costeer.pipeline import load_inputs

    return load_inputs(kitchen / "humanoid" / "demo1.yaml", cats_dir)


def _events(path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


@pytest.mark.slow
def test_supervised_autonomy_plans_approves_and_walks_then_reaches(kitchen, tmp_path,
                                                                   capsys) -> None:
    log = tmp_path / "run.jsonl"
    code = main(["run", "--world", str(kitchen / "humanoid" / "demo1.yaml"), "--autonomy",
                 "auto", "--log", str(log), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["success"] and out["physics_agrees"], out
    assert "(hand_at red_mug g1)" in out["final_facts"]
    assert out["steered_states"] == 0 and out["plans"] == 1 and out["steps_walked"] >= 4
    events = _events(log)
    kinds = [e["event"] for e in events]
    # the planned steps are logged, then approved, then walked
    assert kinds.index("footsteps_planned") < kinds.index("footsteps_approved") \
        < kinds.index("walked")
    planned = next(e for e in events if e["event"] == "footsteps_planned")
    assert planned["reached"] and len(planned["steps"]) == out["steps_walked"]
    assert next(e for e in events if e["event"] == "footsteps_approved")["by"] == "auto"
    assert [e["ok"] for e in events if e["event"] == "reach_planned"] == [True, True]


@pytest.mark.slow
def test_shared_control_steers_the_goal_and_replans_the_steps(humanoid) -> None:
    from costeer.run import RunSetup, run_humanoid_task

    world, library, _ = humanoid
    report = run_humanoid_task(RunSetup(autonomy="shared", seed=3), world, library)
    r = report.result
    assert r.success and report.physics_agrees, r.failures
    assert r.steered_states == 1 and r.plans >= 3  # replanned as the goal moved


@pytest.mark.slow
def test_the_check_finds_the_walk_and_the_reach(kitchen, capsys) -> None:
    code = main(["plan", "--world", str(kitchen / "humanoid" / "demo1.yaml"), "--check",
                 "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0, out
    states = out["check"]["attempts"][-1]["check"]["states"]
    assert [s["motion"] for s in states] == ["footsteps", "reach", "reach"]
    assert all(s["ok"] for s in states)


@pytest.mark.slow
def test_the_check_rejects_a_mug_out_of_reach_and_a_table_too_far(humanoid) -> None:
    from costeer.geometry import Pose
    from costeer.humanoid.check import check_humanoid_sct
    from costeer.pipeline import plan_task
    from costeer.robot.models import humanoid_spec

    world, library, _ = humanoid
    spec = humanoid_spec("g1")
    far_mug = world.with_instance_pose("red_mug", Pose.from_xyz_rpy([2.45, -0.55, 0.75]))
    report = check_humanoid_sct(plan_task(far_mug, library).sct, far_mug, spec)
    assert not report.ok and report.failure.index == 1
    assert "no standing reach of the right hand" in report.failure.reason
    far = world.with_instance_pose("kitchen_table", Pose.from_xyz_rpy([4.5, 0.0, 0.0]))
    far = far.with_instance_pose("red_mug", Pose.from_xyz_rpy([4.35, -0.15, 0.75]))
    report = check_humanoid_sct(plan_task(far, library).sct, far, spec)
    assert not report.ok and report.failure.index == 0
    assert "no plan of at most 10 steps" in report.failure.reason


@pytest.mark.slow
def test_rejected_footsteps_stop_the_run_before_a_step(kitchen, tmp_path) -> None:
    import subprocess
    import sys

    log = tmp_path / "run.jsonl"
    proc = subprocess.run([sys.executable, "-m", "costeer", "run", "--world",
                           str(kitchen / "humanoid" / "demo1.yaml"), "--approve", "--log",
                           str(log)], input="n\n", capture_output=True, text=True, timeout=300)
    assert proc.returncode == 5, proc.stderr
    assert "footsteps" in proc.stdout and "walk them?" in proc.stdout
    assert "rejected the footsteps" in proc.stderr and "Traceback" not in proc.stderr
    events = _events(log)
    assert [e["approved"] for e in events if e["event"] == "footsteps_approved"] == [False]
    assert not any(e["event"] == "walked" for e in events)
