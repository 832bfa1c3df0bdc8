"""``costeer bench footsteps``, ``bench reach`` and ``bench walk``'s task row run and report what
their docs promise."""

from __future__ import annotations

import json

import pytest

from costeer.cli import main


@pytest.mark.slow
def test_bench_footsteps_reports_every_n_with_both_baselines(tmp_path, capsys) -> None:
    pytest.importorskip("pydrake")
    out = tmp_path / "footsteps.json"
    code = main(["bench", "footsteps", "--goals", "1", "--n-max", "2", "--json", str(out)])
    assert code == 0
    report = json.loads(out.read_text())
    assert [r["n"] for r in report["results"]] == [1, 2]
    for row in report["results"]:
        assert row["goals"] == 3 and set(row["terrains"]) == {"flat", "step", "blocks"}
        assert row["success_rate"] == 1.0 and row["baseline_success_rate"] == 1.0
        for key in ("median_ms", "p90_ms", "median_cpu_ms", "ratio", "cpu_ratio",
                    "nlp_median_cpu_ms", "nlp_success_rate", "nlp_cpu_ratio"):
            assert row[key] == row[key], key  # present and not NaN
    assert report["search"]["success_rate"] == 1.0
    assert {"warm", "cold", "ratio_cold_over_warm"} <= set(report["drag"])
    assert "fixed-N footstep search" in capsys.readouterr().out


@pytest.mark.slow
def test_bench_reach_plans_its_targets(tmp_path) -> None:
    pytest.importorskip("pydrake")
    out = tmp_path / "reach.json"
    assert main(["bench", "reach", "--targets", "2", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["targets"] == 2 and report["plan_success_rate"] == 1.0
    assert report["check"]["correct_rate"] == 1.0 and report["check"]["miss_median_m"] > 0.1
    assert "execute_success_rate" not in report


@pytest.mark.slow
def test_bench_posture_plans_executes_and_runs_its_baseline(tmp_path) -> None:
    pytest.importorskip("pydrake")
    out = tmp_path / "posture.json"
    assert main(["bench", "posture", "--goals", "2", "--execute", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["goals"] == 2 and report["plan_success_rate"] == 1.0
    assert report["execute_success_rate"] == 1.0
    assert report["baseline"]["solver"] == "IPOPT" and report["baseline"]["ratio"] > 0


@pytest.mark.slow
def test_bench_walk_reports_the_kitchen_task(tmp_path, capsys) -> None:
    out = tmp_path / "walk.json"
    assert main(["bench", "walk", "--runs", "0", "--task-runs", "1", "--seed", "4",
                 "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    task = report["task"]
    assert report["terrains"] == [] and task["runs"] == 1 and task["autonomy"] == "auto"
    assert task["success_rate"] == 1.0 and task["falls"] == 0 and task["median_steps"] >= 4
    assert "humanoid kitchen task" in capsys.readouterr().out
