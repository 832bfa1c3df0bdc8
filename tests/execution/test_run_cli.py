"""``costeer run`` and ``costeer bench execute`` end to end: real planner, real MuJoCo kitchen."""

from __future__ import annotations

import json

import pytest

from costeer.cli import main
from costeer.resources import library_dir

pytestmark = pytest.mark.slow
KITCHEN = library_dir() / "kitchen"


def _run(capsys, *args: str) -> tuple[int, dict]:  # type: ignore[no-untyped-def]
    code = main(["run", *args, "--json"])
    out = capsys.readouterr().out.strip().splitlines()
    return code, json.loads(out[-1])


def test_demo3_full_supervised_autonomy_opens_the_door(capsys, tmp_path) -> None:
    log = tmp_path / "run.jsonl"
    code, out = _run(capsys, "--world", str(KITCHEN / "demo3.yaml"), "--autonomy", "auto",
                     "--log", str(log))
    assert code == 0
    assert out["success"] and out["goal_satisfied"] and out["physics_agrees"]
    assert "(enclosed lab_microwave)" not in out["final_facts"]
    assert out["states"] == 7 and out["switches"] == 0
    assert set(out) >= {"success", "goal_satisfied", "final_facts", "sim_time_s", "states",
                        "switches"}
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert events[0]["event"] == "started" and events[-1]["event"] == "physics"
    assert any(e["event"] == "state_left" and e["cause"] == "force" for e in events)
    reach = {e["state"] for e in events if e["event"] == "state_entered"
             and e["operation"] == "reach_full_pose"}
    planned = {e["state"] for e in events if e["event"] == "motion_planned"}
    assert reach and planned == reach  # every point-to-point motion was planned at its entry


def test_cartesian_runs_without_planned_motions(capsys, tmp_path) -> None:
    log = tmp_path / "run.jsonl"
    code, out = _run(capsys, "--world", str(KITCHEN / "demo3.yaml"), "--autonomy", "auto",
                     "--cartesian", "--log", str(log))
    assert code == 0 and out["success"]
    assert '"motion_planned"' not in log.read_text()


def test_demo3_mixed_hands_over_to_the_automaton(capsys) -> None:
    code, out = _run(capsys, "--world", str(KITCHEN / "demo3.yaml"), "--autonomy", "mixed",
                     "--seed", "1")
    assert code == 0 and out["success"] and out["physics_agrees"]
    assert out["switches"] >= 1


def test_demo2_shared_control_with_the_simulated_user(capsys) -> None:
    code, out = _run(capsys, "--world", str(KITCHEN / "demo2.yaml"), "--autonomy", "shared",
                     "--seed", "0")
    assert code == 0, out["fault"]
    assert out["goal_satisfied"] and out["physics_agrees"]
    assert "(on red_mug lab_table)" in out["final_facts"]


def test_bad_goal_is_one_line_and_exit_2(capsys) -> None:
    code = main(["run", "--world", str(KITCHEN / "demo3.yaml"), "--goal", "(on red_mug nowhere)"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "nowhere" in err[0]


def test_bench_execute_reports_its_figures(capsys, tmp_path) -> None:
    out = tmp_path / "bench.json"
    code = main(["bench", "execute", "--runs", "1", "--demos", "3", "--sources", "auto,user",
                 "--motion", "both", "--json", str(out)])
    assert code == 0
    data = json.loads(out.read_text())
    assert [(r["demo"], r["source"], r["motion"], r["runs"]) for r in data["results"]] == [
        (3, "auto", "planned", 1), (3, "user", "planned", 1),
        (3, "auto", "cartesian", 1), (3, "user", "cartesian", 1)]
    assert data["tick_ms_cartesian"]["ticks"] > 0
    assert all(r["success_rate"] == 1.0 for r in data["results"])
    assert data["tick_ms"]["median"] > 0 and data["tick_ms"]["p99"] >= data["tick_ms"]["median"]
    assert data["motion_plan_ms"]["motions"] >= 2 and data["motion_plan_ms"]["median"] > 0
    seeds = data["results"][0]["per_seed"]
    assert [(x["seed"], x["success"]) for x in seeds] == [(0, True)]
    printed = capsys.readouterr().out
    assert "executor tick" in printed and "success planned / cartesian = 100% / 100%" in printed


def test_run_check_executes_the_checked_motions(capsys, tmp_path) -> None:
    # demo 3 under --check: the check's plan runs, and each planned motion is the check's
    # (the arm starts where the check starts it), not one planned afresh at the state's entry
    log = tmp_path / "run.jsonl"
    code, out = _run(capsys, "--world", str(KITCHEN / "demo3.yaml"), "--check", "--log",
                     str(log))
    assert code == 0 and out["success"] and out["goal_satisfied"]
    events = [json.loads(line) for line in log.read_text().splitlines()]
    methods = {e["method"] for e in events if e["event"] == "motion_planned"}
    assert methods == {"checked"}


def test_run_check_stops_with_the_checks_reasons_when_it_is_infeasible(capsys, tmp_path):
    # the microwave turned round, its door and button away from the arm: out of reach
    old = "pose: {xyz: [0.80, 0.05, 0.72], rpy: [0, 0, 3.1416]}"
    text = (KITCHEN / "demo1.yaml").read_text()
    assert old in text
    world = tmp_path / "turned_round.yaml"
    world.write_text(text.replace(old, "pose: {xyz: [0.80, 0.05, 0.72], rpy: [0, 0, 0.0]}"))
    code, out = _run(capsys, "--world", str(world), "--cats", str(KITCHEN / "cats"),
                     "--check")
    assert code == 3 and out["plan"] is None
    assert "state 1 " in out["check"]["attempts"][0]["reason"]


def test_a_start_inside_the_microwave_door_is_refused_by_check_and_run(capsys, tmp_path) -> None:
    # issue 10: the microwave 6 cm closer and turned 0.23 rad puts the left finger at home
    # 1.1 cm inside the shut door (the run used to meet 1.7 kN at t = 0)
    text = (KITCHEN / "demo1.yaml").read_text()
    old = "pose: {xyz: [0.80, 0.05, 0.72], rpy: [0, 0, 3.1416]}"
    assert old in text
    world = tmp_path / "door.yaml"
    world.write_text(text.replace(old, "pose: {xyz: [0.738, 0.033, 0.72], rpy: [0, 0, 3.3716]}"))
    pair = "panda_leftfinger_collision_3 / world:lab_microwave/door_panel"
    assert main(["plan", "--world", str(world), "--check"]) == 3
    assert pair in capsys.readouterr().out
    log = tmp_path / "run.jsonl"
    assert main(["run", "--world", str(world), "--autonomy", "auto", "--log", str(log)]) == 5
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "start_in_collision" in err[0] and pair in err[0], err
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert [e["event"] for e in events][:3] == ["started", "fault", "finished"]
    assert events[1]["kind"] == "start_in_collision" and pair in events[1]["message"]
