"""``costeer bench plan``: the CATs paper's Table III, scaled up, against the paper's method.

The task is ``(on red_mug lab_microwave)`` from demo 1 with 1, 10, 40, 100 and 1000 mugs on
the table (only ``red_mug`` is involved). For each size and run we time costeer's pipeline
(domain generation + search, SCT generation, total) and, in the same run, a baseline that
does what the paper did: write ``domain.pddl`` and ``problem.pddl`` and call the Fast
Downward driver script as a subprocess, then build the same SCT from its plan. An ablation
column plans the full task in-process without object pruning.

A second table times goals that have no plan, in a scene with ``--no-plan-mugs`` mugs: a
contradictory goal (the mug held while the hand is free) and one whose pruned task proves it
unreachable (the mug nowhere), against the paper's method on the full task (the CATs'
effects rendered as they tally, the driver script, ``--no-plan-timeout``), run once.

A third row loads a world file of ``--load-instances`` instances (demo 1 plus mugs, each with
a pose, properties and an init fact) with ``load_world``, against PyYAML's pure-Python
``yaml.safe_load`` of the same file alone (the parser the loader used before; no checks).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import click

from _common import print_table, summary, write_json
from costeer.geometry import Pose
from costeer.pipeline import load_inputs, plan_task
from costeer.sct import generate
from costeer.symbolic import DEFAULT_SEARCH, GroundedAction, plan, render
from costeer.world import Atom, Instance, World

ROOT = Path(__file__).resolve().parents[1]
KITCHEN = ROOT / "library" / "kitchen"
SIZES = (1, 10, 40, 100, 1000)
TARGETS_MS = {40: 15.0, 1000: 150.0}
TARGET_SPEEDUP = 8.0
NO_PLAN_TARGET_S = 2.0
LOAD_TARGET_S = 1.0
NO_PLAN_GOALS = {
    "held while the hand is free": "(and (grasped red_mug edan_arm) (free edan_arm))",
    "the mug nowhere": "(and (not (on red_mug lab_table)) (not (on red_mug lab_microwave)) "
                       "(not (grasped red_mug edan_arm)))",
}


def scene(base: World, mugs: int) -> World:
    """Demo 1 with ``mugs`` mugs in all: the extra ones stand on the table in a grid."""
    instances = dict(base.instances)
    init = set(base.init)
    for i in range(mugs - 1):
        name = f"mug_{i:04d}"
        x, y = 0.55 + 0.09 * (i % 6), -0.45 + 0.09 * ((i // 6) % 10)
        instances[name] = Instance(name, "_mug", Pose.from_xyz_rpy([x, y, 0.72]))
        init.add(Atom("on", (name, "lab_table")))
    return replace(base, instances=instances, init=frozenset(init))


def driver_script() -> Path:
    import importlib.util

    spec = importlib.util.find_spec("up_fast_downward")
    assert spec and spec.submodule_search_locations
    return Path(next(iter(spec.submodule_search_locations))) / "downward" / "fast-downward.py"


def baseline(world: World, library, goal) -> tuple[float, list[str]]:  # type: ignore[no-untyped-def]
    """The paper's way: files on disk and the driver script in a subprocess."""
    t0 = time.perf_counter()
    task = render(library, world, goal)
    with tempfile.TemporaryDirectory(prefix="costeer-bench-") as tmp:
        domain, problem = task.save(tmp)
        proc = subprocess.run([sys.executable, str(driver_script()), domain, problem,
                               "--search", DEFAULT_SEARCH], cwd=tmp, capture_output=True,
                              text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"driver failed: {proc.stdout[-500:]}")
        lines = [ln.strip("()\n").split() for ln in (Path(tmp) / "sas_plan").read_text()
                 .splitlines() if ln.startswith("(")]
    steps = [GroundedAction(task.names.decode(t[0]), tuple(task.names.decode(a) for a in t[1:]))
             for t in lines]
    generate(steps, library, world, goal=goal)
    return time.perf_counter() - t0, [str(s) for s in steps]


def _driver(tmp: str, domain: str, problem: str,
            timeout_s: float | None) -> subprocess.CompletedProcess[str]:
    """The Fast Downward driver script on files; its whole process group (the driver, the
    translator and the search it starts) is killed on timeout."""
    proc = subprocess.Popen([sys.executable, str(driver_script()), domain, problem,
                             "--search", DEFAULT_SEARCH], cwd=tmp, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


def baseline_no_plan(world: World, library, goal, timeout_s: float) -> float | None:  # type: ignore[no-untyped-def]
    """Seconds the paper's way takes to report no plan; None when it timed out."""
    t0 = time.perf_counter()
    task = render(library, world, goal, simplify=False)
    with tempfile.TemporaryDirectory(prefix="costeer-bench-") as tmp:
        domain, problem = task.save(tmp)
        try:
            proc = _driver(tmp, domain, problem, timeout_s)
        except subprocess.TimeoutExpired:
            return None
        if proc.returncode not in (11, 12):  # the driver's "unsolvable" exit codes
            raise RuntimeError(f"expected no plan, driver exit {proc.returncode}: "
                               f"{proc.stdout[-300:]}")
    return time.perf_counter() - t0


def no_plan_rows(base: World, library, mugs: int, runs: int,  # type: ignore[no-untyped-def]
                 timeout_s: float) -> list[dict[str, object]]:
    """Time each no-plan goal with costeer (``runs`` times) and the baseline (once)."""
    from costeer.world import parse_formula

    world = scene(base, mugs)
    rows: list[dict[str, object]] = []
    for label, text in NO_PLAN_GOALS.items():
        goal = parse_formula(text)
        times, reason = [], ""
        for _ in range(runs):
            t0 = time.perf_counter()
            result = plan(library, world, goal, timeout_s=timeout_s)
            times.append(time.perf_counter() - t0)
            if result.found:
                raise click.ClickException(f"{label}: found a plan {result.steps}")
            reason = result.reason
        base_s = baseline_no_plan(world, library, goal, timeout_s)
        rows.append({"goal": label, "formula": text, "instances": len(world.instances),
                     "runs": runs, "no_plan_s": summary(times), "reason": reason,
                     "baseline_s": base_s, "baseline_timed_out": base_s is None,
                     "baseline_timeout_s": timeout_s})
    return rows


def big_world_text(instances: int) -> str:
    """Demo 1's file with mugs added until it has ``instances`` instances."""
    text = (KITCHEN / "demo1.yaml").read_text()
    mugs, init = [], []
    for i in range(max(0, instances - 4)):
        x, y = 0.3 + 0.01 * (i % 100), -0.5 + 0.01 * (i // 100)
        mugs.append(f"  mug_{i:05d}:\n    class: _mug\n"
                    f"    pose: {{xyz: [{x:.3f}, {y:.3f}, 0.72], rpy: [0, 0, {0.001 * i:.4f}]}}\n"
                    "    properties: {radius: 0.035, height: 0.10, mass: 0.25}\n")
        init.append(f"  - (on mug_{i:05d} lab_table)\n")
    return text.replace("\ninit:\n", "\n" + "".join(mugs) + "\ninit:\n" + "".join(init))


def load_row(instances: int, runs: int) -> dict[str, object]:
    """Seconds to load a world of ``instances`` instances, and the pure-Python parse alone."""
    import yaml

    from costeer.world import load_world

    with tempfile.TemporaryDirectory(prefix="costeer-bench-") as tmp:
        path = Path(tmp) / "big.yaml"
        path.write_text(big_world_text(instances))
        load_s, load_cpu_s, parse_s = [], [], []
        for _ in range(runs):
            t0, c0 = time.perf_counter(), time.process_time()
            world = load_world(path)
            load_s.append(time.perf_counter() - t0)
            load_cpu_s.append(time.process_time() - c0)
            t0 = time.perf_counter()
            yaml.load(path.read_text(), Loader=yaml.SafeLoader)
            parse_s.append(time.perf_counter() - t0)
        size = path.stat().st_size
    if len(world.instances) != instances:
        raise click.ClickException(f"loaded {len(world.instances)} of {instances} instances")
    return {"instances": instances, "bytes": size, "runs": runs, "load_s": summary(load_s),
            "load_cpu_s": summary(load_cpu_s), "baseline_parse_s": summary(parse_s),
            "speedup": summary(parse_s)["median"] / summary(load_s)["median"]}


@click.command(name="plan")
@click.option("--runs", default=10, show_default=True, help="Runs per scene size.")
@click.option("--sizes", default=",".join(map(str, SIZES)), show_default=True,
              help="Comma-separated numbers of mugs.")
@click.option("--no-plan-mugs", default=16, show_default=True,
              help="Mugs in the scene of the no-plan goals (one is involved).")
@click.option("--no-plan-timeout", default=30.0, show_default=True,
              help="Planner timeout (s) of the no-plan goals, for costeer and the baseline.")
@click.option("--load-instances", default=5000, show_default=True,
              help="Instances of the world file whose loading is timed.")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write JSON here.")
def command(runs: int, sizes: str, no_plan_mugs: int, no_plan_timeout: float,
            load_instances: int, json_out: str | None) -> int:
    """Planning time vs scene size (Table III) and speed-up over the paper's method."""
    base, library, _ = load_inputs(KITCHEN / "demo1.yaml", KITCHEN / "cats")
    goal = base.goal
    plan_task(base, library)  # warm up imports and the translator
    results = []
    for n in (int(s) for s in sizes.split(",")):
        world = scene(base, n)
        plan_s, sct_s, total_s, base_s, full_s = [], [], [], [], []
        expected: list[str] | None = None
        for _ in range(runs):
            task = plan_task(world, library)
            steps = [str(s) for s in task.result.steps]
            plan_s.append(task.timings.plan_s)
            sct_s.append(task.timings.sct_s)
            total_s.append(task.timings.total_s)
            t0 = time.perf_counter()
            full = plan(library, world, prune=False)
            generate(full.steps, library, world, goal=goal)
            full_s.append(time.perf_counter() - t0)
            b, b_steps = baseline(world, library, goal)
            base_s.append(b)
            expected = expected or steps
            if not (steps == b_steps == expected == [str(s) for s in full.steps]):
                raise click.ClickException(f"plans differ at {n} mugs: {steps} vs {b_steps}")
        row = {"objects": n, "instances": len(world.instances), "runs": runs,
               "plan_s": summary(plan_s), "sct_s": summary(sct_s), "total_s": summary(total_s),
               "full_task_total_s": summary(full_s), "baseline_total_s": summary(base_s)}
        row["speedup"] = row["baseline_total_s"]["median"] / row["total_s"]["median"]
        row["plan"] = expected
        results.append(row)
    headers = ["mugs", "plan ms (mean±sd)", "SCT ms", "total ms median", "no-prune ms",
               "baseline ms", "speedup", "target"]
    rows = []
    for r in results:
        t = TARGETS_MS.get(r["objects"])
        met = t is not None and r["total_s"]["median"] * 1e3 <= t
        ok = [] if t is None else [f"<= {t:g} ms: {'ok' if met else 'MISSED'}"]
        rows.append([r["objects"],
                     f"{r['plan_s']['mean'] * 1e3:.2f}±{r['plan_s']['sd'] * 1e3:.2f}",
                     f"{r['sct_s']['mean'] * 1e3:.2f}±{r['sct_s']['sd'] * 1e3:.2f}",
                     f"{r['total_s']['median'] * 1e3:.2f}",
                     f"{r['full_task_total_s']['median'] * 1e3:.1f}",
                     f"{r['baseline_total_s']['median'] * 1e3:.1f}",
                     f"{r['speedup']:.1f}x", " ".join(ok) or "-"])
    print_table(headers, rows, title=f"costeer bench plan: (on red_mug lab_microwave), "
                f"{runs} runs per size (speed-up target >= {TARGET_SPEEDUP:g}x)")
    no_plan = no_plan_rows(base, library, no_plan_mugs, runs, no_plan_timeout)
    np_rows = []
    for r in no_plan:
        med = r["no_plan_s"]["median"]  # type: ignore[index]
        b = r["baseline_s"]
        met = "ok" if med <= NO_PLAN_TARGET_S else "MISSED"
        np_rows.append([r["goal"], r["instances"], f"{med * 1e3:.1f}",
                        f"> {no_plan_timeout:g} s (timed out)" if b is None else f"{b:.2f} s",
                        f"<= {NO_PLAN_TARGET_S:g} s: {met}"])
    print()
    print_table(["no-plan goal", "objects", "costeer ms median", "baseline (full task)",
                 "target"], np_rows,
                title=f"no plan, {no_plan_mugs} mugs ({no_plan_mugs - 1} distractors): "
                "exit 3 time")
    load = load_row(load_instances, max(1, min(runs, 3)))
    med = load["load_cpu_s"]["median"]  # type: ignore[index]
    print()
    print_table(["instances", "KB", "load_world s median", "(CPU s)", "yaml.safe_load alone s",
                 "speedup", "target"],
                [[load["instances"], f"{load['bytes'] / 1e3:.0f}",  # type: ignore[operator]
                  f"{load['load_s']['median']:.3f}", f"{med:.3f}",  # type: ignore[index]
                  f"{load['baseline_parse_s']['median']:.3f}",  # type: ignore[index]
                  f"{load['speedup']:.1f}x",
                  f"< {LOAD_TARGET_S:g} s CPU: {'ok' if med < LOAD_TARGET_S else 'MISSED'}"]],
                title="loading a large world file (parse, validation, facts; the target is "
                "judged on CPU time, which a machine shared with other work does not inflate)")
    write_json(json_out, {"task": str(goal), "results": results, "no_plan": no_plan,
                          "load": load,
                          "targets": {"total_median_ms": TARGETS_MS,
                                      "speedup": TARGET_SPEEDUP,
                                      "no_plan_s": NO_PLAN_TARGET_S,
                                      "load_s": LOAD_TARGET_S}})
    return 0
