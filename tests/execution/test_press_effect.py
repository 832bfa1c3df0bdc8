"""A stiffer button than the world file says (model error): the press goes on to the
button's stop, so the latch lets go at the first press within the benchmark's +-25%;
beyond that execution measures that the door did not open, presses again harder, and fails
the state with a clear reason when even that does not open it. Real simulator, real
planner."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from costeer.execution.effects import PRESS_RETRIES
from costeer.pipeline import load_inputs
from costeer.resources import default_cats, library_dir
from costeer.run import RunSetup, run_task

pytestmark = pytest.mark.slow


def _worlds(button_scale: float):  # type: ignore[no-untyped-def]
    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo3.yaml", default_cats())
    micro = world.instances["lab_microwave"]
    nominal = float(micro.properties.get("open_button_force", 4.0))
    props = {**micro.properties, "open_button_force": nominal * button_scale}
    truth = replace(world, instances={**world.instances,
                                      "lab_microwave": replace(micro, properties=props)})
    return world, truth, library


def _events(path, name):  # type: ignore[no-untyped-def]
    return [e for e in map(json.loads, path.read_text().splitlines()) if e["event"] == name]


def test_a_button_25_percent_stiffer_opens_at_the_first_press(tmp_path):
    # the file's 4 N is reached at ~70% of the stroke; the latch lets go at 95%: the press
    # goes on until the button is home
    world, truth, library = _worlds(1.25)
    log = tmp_path / "run.jsonl"
    report = run_task(RunSetup(autonomy="auto", recover=False), world, library,
                      sim_world=truth, log_path=str(log))
    assert report.result.success and report.physics_agrees, report.result.fault
    assert not _events(log, "press_again")
    assert _events(log, "effect_observed")[0]["presses"] == 1


def test_a_much_stiffer_button_is_pressed_again_until_the_door_opens(tmp_path):
    # 7.2 N at full stroke: the first press stops at 1.5 x 4 N, short of the latch's point
    world, truth, library = _worlds(1.8)
    log = tmp_path / "run.jsonl"
    report = run_task(RunSetup(autonomy="auto"), world, library, sim_world=truth,
                      log_path=str(log))
    r = report.result
    assert r.success and r.goal_satisfied and report.physics_agrees, r.fault
    again = _events(log, "press_again")
    assert again and again[0]["missing"] == ["(not (enclosed lab_microwave))"]
    assert again[0]["force_n"] > 4.0
    assert _events(log, "effect_observed")[-1]["presses"] == len(again) + 1


def test_the_nominal_button_opens_at_the_first_press(tmp_path):
    world, truth, library = _worlds(1.0)
    log = tmp_path / "run.jsonl"
    report = run_task(RunSetup(autonomy="auto", recover=False), world, library,
                      sim_world=truth, log_path=str(log))
    assert report.result.success and report.physics_agrees, report.result.fault
    assert not _events(log, "press_again")
    assert _events(log, "effect_observed")[0]["presses"] == 1


def test_a_button_that_never_gives_fails_the_state_instead_of_going_on_blind(tmp_path):
    # 40 N (the template's largest): far past what the presses ask for (4 N, then +25% and
    # +50%, each tared from the contact the previous press left)
    world, truth, library = _worlds(10.0)
    log = tmp_path / "run.jsonl"
    report = run_task(RunSetup(autonomy="auto", recover=False), world, library,
                      sim_world=truth, log_path=str(log))
    r = report.result
    assert not r.success and r.fault is not None
    assert r.fault.kind == "effect_not_observed"
    assert "(not (enclosed lab_microwave))" in r.fault.message
    assert len(_events(log, "press_again")) == PRESS_RETRIES
    assert "(enclosed lab_microwave)" in report.physics_facts  # it really stayed shut
