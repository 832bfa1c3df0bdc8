"""Recovery in the real simulator: the mug is dropped mid-task; execution replans and goes on."""

from __future__ import annotations

import pytest

from costeer.execution import ticks
from costeer.pipeline import load_inputs
from costeer.resources import default_cats, library_dir
from costeer.run import RunSetup, run_task

pytestmark = pytest.mark.slow


def test_dropped_mug_is_noticed_replanned_and_the_goal_still_reached(monkeypatch, tmp_path):
    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo2.yaml", default_cats())
    original = ticks.Tick.once
    dropped = []

    def once(self):  # type: ignore[no-untyped-def]
        # a disturbance the plan does not expect: the hand opens right after the lift
        if self.state.operation == "reach_full_pose" and self.state.action == "_table.place" \
                and self.ticks == 5 and not dropped:
            self.ex.robot.command_fingers([0.04, 0.04])
            dropped.append(self.state.index)
        return original(self)

    monkeypatch.setattr(ticks.Tick, "once", once)
    log = tmp_path / "run.jsonl"
    report = run_task(RunSetup(autonomy="auto"), world, library, log_path=str(log))
    r = report.result
    assert dropped, "the disturbance was not injected"
    assert r.recoveries >= 1
    assert r.success and r.goal_satisfied and report.physics_agrees, r.fault
    import json

    events = [json.loads(line) for line in log.read_text().splitlines()]
    rec = next(e for e in events if e["event"] == "recovery")
    assert rec["kind"] == "slipped" and "red_mug" in rec["why"]
    assert "(grasped red_mug edan_arm)" in rec["believed"]
    assert "(grasped red_mug edan_arm)" not in rec["estimated"]
    replanned = next(e for e in events if e["event"] == "replanned")
    assert replanned["plan"][0].startswith("_container.grasp")
