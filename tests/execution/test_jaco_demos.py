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
