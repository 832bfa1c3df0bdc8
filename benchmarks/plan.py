"""``costeer bench plan``: the CATs paper's Table III, scaled up, against the paper's method.

The task is ``(on red_mug lab_microwave)`` from demo 1 with 1, 10, 40, 100 and 1000 mugs on
the table (only ``red_mug`` is involved). For each size and run we time costeer's pipeline
(domain generation + search, SCT generation, total) and, in the same run, a baseline that
does what the paper did: write ``domain.pddl`` and ``problem.pddl`` and call the Fast
Downward driver script as a subprocess, then build the same SCT from its plan. An ablation
column plans the full task in-process without object pruning.
"""

from __future__ import annotations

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


@click.command(name="plan")
@click.option("--runs", default=10, show_default=True, help="Runs per scene size.")
@click.option("--sizes", default=",".join(map(str, SIZES)), show_default=True,
              help="Comma-separated numbers of mugs.")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write JSON here.")
def command(runs: int, sizes: str, json_out: str | None) -> int:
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
    write_json(json_out, {"task": str(goal), "results": results,
                          "targets": {"total_median_ms": TARGETS_MS,
                                      "speedup": TARGET_SPEEDUP}})
    return 0
