"""``costeer bench plan`` compares like with like (not a timing test): the scene has the
mugs it says, the baseline really writes PDDL files and runs the Fast Downward driver
script, and a speed-up is reported only when both methods found the same plan."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest
from click.testing import CliRunner

from costeer.cli import main
from costeer.pipeline import load_inputs, plan_task

ROOT = Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "library" / "kitchen"


@pytest.fixture(scope="module")
def bench() -> ModuleType:
    folder = ROOT / "benchmarks"
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))  # benchmarks import their _common module
    spec = importlib.util.spec_from_file_location("bench_plan_under_test", folder / "plan.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def inputs():  # type: ignore[no-untyped-def]
    return load_inputs(KITCHEN / "demo1.yaml", KITCHEN / "cats")[:2]


def test_bench_plan_writes_a_row_per_size_with_the_plan_it_timed(tmp_path, capsys,
                                                                  inputs) -> None:
    world, library = inputs
    out = tmp_path / "plan.json"
    assert main(["bench", "plan", "--runs", "2", "--sizes", "1,12", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["results"]
    assert [r["objects"] for r in rows] == [1, 12]
    assert [r["instances"] for r in rows] == [len(world.instances), len(world.instances) + 11]
    expected = [str(s) for s in plan_task(world, library).result.steps]
    for r in rows:
        assert r["runs"] == 2 and r["plan"] == expected
        for key in ("plan_s", "sct_s", "total_s", "baseline_total_s", "full_task_total_s"):
            s = r[key]
            assert 0 < s["min"] <= s["median"] <= s["max"]
        assert r["sct_s"]["median"] < r["total_s"]["median"]  # a part of the total
    assert "speedup" in capsys.readouterr().out


def test_the_scene_adds_mugs_on_the_table_that_do_not_change_the_plan(bench, inputs) -> None:
    world, library = inputs
    big = bench.scene(world, 40)
    mugs = [i for i in big.instances.values() if i.class_name == "_mug"]
    assert len(mugs) == 40
    positions = {tuple(round(v, 3) for v in m.pose.translation_m) for m in mugs}
    assert len(positions) == 40  # no two mugs in the same place
    assert all(("on", (m.name, "lab_table")) in {(a.predicate, a.args) for a in big.init}
               for m in mugs)
    assert plan_task(big, library).result.steps == plan_task(world, library).result.steps


def test_the_baseline_plans_with_files_and_the_driver_script(bench, inputs, monkeypatch) -> None:
    world, library = inputs
    calls: list[list[str]] = []
    real_run = subprocess.run

    def spy(args, **kwargs):  # type: ignore[no-untyped-def]
        calls.append([str(a) for a in args])
        assert Path(args[2]).read_text().startswith("(define (domain")
        assert Path(args[3]).read_text().startswith("(define (problem")
        return real_run(args, **kwargs)

    with monkeypatch.context() as patch:
        patch.setattr(bench.subprocess, "run", spy)
        seconds, steps = bench.baseline(world, library, world.goal)
    assert len(calls) == 1 and calls[0][1].endswith("fast-downward.py")
    assert steps == [str(s) for s in plan_task(world, library).result.steps]
    assert seconds > 0


def test_plans_that_differ_are_an_error_not_a_speedup(bench, monkeypatch) -> None:
    monkeypatch.setattr(bench, "baseline", lambda *_: (0.01, ["_microwave.open(x, y)"]))
    result = CliRunner().invoke(bench.command, ["--runs", "1", "--sizes", "1"])
    assert result.exit_code != 0
    assert "plans differ at 1 mugs" in result.output and "speedup" not in result.output


def test_unknown_benchmark_lists_the_known_ones(capsys) -> None:
    assert main(["bench", "plann"]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'plan'" in err and len(err.strip().splitlines()) == 1
