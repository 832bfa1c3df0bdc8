"""The Jaco runs demos 1-3 from its home pose (library/kitchen/jaco): the check accepts each
plan, and the Automaton opens the microwave in MuJoCo."""

from __future__ import annotations

import json

import pytest

from costeer.cli import main
from costeer.resources import library_dir

JACO = library_dir() / "kitchen" / "jaco"


@pytest.mark.parametrize("demo", [pytest.param("demo1.yaml", marks=pytest.mark.slow),
                                  pytest.param("demo2.yaml", marks=pytest.mark.slow),
                                  "demo3.yaml"])
def test_check_accepts_the_jaco_demos(capsys, demo):
    code = main(["plan", "--world", str(JACO / demo), "--check", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["check"]["ok"]
    states = data["check"]["attempts"][-1]["check"]["states"]
    assert len(states) == len(data["sct"]["states"]) and all(s["ok"] for s in states)


@pytest.mark.slow
def test_jaco_opens_the_microwave_from_its_home_pose(capsys, tmp_path):
    log = tmp_path / "run.jsonl"
    code = main(["run", "--world", str(JACO / "demo3.yaml"), "--autonomy", "auto",
                 "--log", str(log), "--json"])
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert code == 0
    assert out["success"] and out["physics_agrees"] and out["recoveries"] == 0
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert not any(e["event"] == "workspace_limit" for e in events)
    assert any(e["event"] == "state_left" and e["cause"] == "force" for e in events)


@pytest.mark.slow
def test_the_jaco_places_from_the_panel_side_where_the_straight_insertion_is_out_of_reach():
    """Wide scene 1 (the microwave further away and turned): the straight insertion, even
    6 cm short, leaves the Jaco's elbow straight 6 cm short of the pre-place; the place set's
    alternative, the approach turned 25 deg from the panel's side, is in reach."""
    from costeer.pipeline import load_inputs
    from costeer.resources import default_cats
    from costeer.run.check import check_as_executed
    from costeer.sim import sample_wide_scene

    world, library, _ = load_inputs(JACO / "demo1.yaml", default_cats())
    report = check_as_executed(sample_wide_scene(world, 1).world, library)
    assert report.ok and report.task is not None
    assert "using lab_microwave.sets.place_from_panel_side" in \
        " ".join(str(s) for s in report.task.sct.plan)
