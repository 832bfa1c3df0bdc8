"""``costeer bench footsteps``: the fixed-N footstep search, N = 1..10, on three terrains.

Goals are reachable by construction: the final stance of a seeded random sequence of N
feasible steps (each inside the reachability polyhedron of the one before, the whole sole on
one patch). For each N the fixed-N search (``FootstepPlanner.plan_fixed``) must bring both
feet within 1 cm and 0.02 rad of that goal. Timed per goal:

- ``daqp``: costeer's planner (hand-built QPs, daqp, warm-started from the last solution of
  the same shape).
- ``baseline``: the same search with each QP built as a Drake ``MathematicalProgram`` and
  solved by Drake's chosen solver, no warm start (a plain formulation of the same QPs).
- ``nlp``: the DRC's own formulation: per assignment one nonlinear program over every step's
  x, y and yaw (rotating reachability and sole corners, sin/cos), Drake + SNOPT from a
  straight-line guess.

``search`` times the full DRC-style search over N = 1..10 (fewest steps that reach) on the
same goals. ``drag`` replans while a goal is dragged 1 cm at a time (an operator moving the
walking goal, or a joystick steering it), warm-started against cold daqp on the same goals.
The DRC paper reports about 10 ms per fixed-N search; the target here is 2 ms.
"""

from __future__ import annotations

import time

import click
import numpy as np
from rich.progress import Progress

from _common import print_table, summary, write_json
from costeer.humanoid import G1, terrain
from costeer.humanoid.footsteps import (
    G1_REACHABILITY,
    FootstepPlanner,
    FootstepProblem,
    Stance,
    random_steps,
)

TERRAIN_NAMES = ("flat", "step", "blocks")
TARGET_MS = 2.0


def _goals(seed: int, name: str, n: int, count: int) -> list[FootstepProblem]:
    rng = np.random.default_rng([seed, n, TERRAIN_NAMES.index(name)])
    ground = terrain(name)
    start = Stance.at(0.0, 0.0, 0.0, G1.stance_width_m)
    problems = []
    while len(problems) < count:
        steps = random_steps(rng, ground, start, n, G1_REACHABILITY, G1.sole_corners_m)
        if steps is None:
            continue
        feet = {"left": start.left, "right": start.right}
        for step in steps:
            feet[step.foot] = step
        problems.append(FootstepProblem(ground, start, Stance(feet["left"], feet["right"])))
    return problems


def _drag(seed: int, moves: int) -> dict:
    """Replanning times as the goal slides 1 cm per replan along a curve, warm vs cold."""
    ground = terrain("flat")
    start = Stance.at(0.0, 0.0, 0.0, G1.stance_width_m)
    rng = np.random.default_rng([seed, 99])
    out = {}
    for label, planner in (("warm", FootstepPlanner()),
                           ("cold", FootstepPlanner(warm_start=False))):
        ms, cpu = [], []
        heading = rng.uniform(-0.5, 0.5)
        x, y, yaw = 0.6, 0.0, 0.0
        for _ in range(moves):
            heading += rng.normal(0, 0.05)
            x, y = x + 0.01 * np.cos(heading), y + 0.01 * np.sin(heading)
            yaw = 0.5 * heading
            goal = Stance.at(x, y, yaw, G1.stance_width_m)
            t, _plan = _time(planner, FootstepProblem(ground, start, goal), None, cpu)
            ms.append(t)
        out[label] = {"median_ms": summary(ms)["median"], "median_cpu_ms": summary(cpu)["median"]}
        rng = np.random.default_rng([seed, 99])  # the same path for both
    out["ratio_cold_over_warm"] = out["cold"]["median_cpu_ms"] / out["warm"]["median_cpu_ms"]
    return out


def _time(planner: FootstepPlanner, problem: FootstepProblem, n: int | None, cpu: list):
    """Wall-clock ms of one search (appends its process CPU ms to ``cpu``): on a shared
    machine the wall clock also counts other jobs, the CPU time much less."""
    t0, c0 = time.perf_counter(), time.process_time()
    plan = planner.plan(problem) if n is None else planner.plan_fixed(problem, n)
    cpu.append((time.process_time() - c0) * 1e3)
    return (time.perf_counter() - t0) * 1e3, plan


@click.command(name="footsteps")
@click.option("--goals", "count", default=20, show_default=True, help="Goals per terrain and N.")
@click.option("--seed", default=0, show_default=True)
@click.option("--n-max", default=10, show_default=True, help="Largest step count.")
@click.option("--no-baseline", is_flag=True, help="Skip the Drake baseline.")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write results here.")
def command(count: int, seed: int, n_max: int, no_baseline: bool, json_out: str | None) -> None:
    """Fixed-N footstep search times and success on reachable goals, against Drake."""
    ours, base = FootstepPlanner(), FootstepPlanner(solver="drake", warm_start=False)
    nlp = FootstepPlanner(solver="nlp", warm_start=False)
    results, search_ms, search_steps, search_ok, search_n = [], [], [], 0, []
    search_cpu: list[float] = []
    total = n_max * len(TERRAIN_NAMES) * count
    with Progress(transient=True) as progress:
        task = progress.add_task("footsteps", total=total)
        for n in range(1, n_max + 1):
            row = {"n": n, "terrains": {}}
            all_ms, all_ok, all_base_ms, all_base_ok = [], [], [], []
            cpu: list[float] = []
            b_cpu: list[float] = []
            n_cpu: list[float] = []
            n_ok: list[bool] = []
            for name in TERRAIN_NAMES:
                ms, ok, b_ms, b_ok = [], [], [], []
                for problem in _goals(seed, name, n, count):
                    t, plan = _time(ours, problem, n, cpu)
                    ms.append(t)
                    ok.append(bool(plan is not None and plan.reached))
                    if not no_baseline:
                        t, plan = _time(base, problem, n, b_cpu)
                        b_ms.append(t)
                        b_ok.append(bool(plan is not None and plan.reached))
                        _t, plan = _time(nlp, problem, n, n_cpu)
                        n_ok.append(bool(plan is not None and plan.reached))
                    t, plan = _time(ours, problem, None, search_cpu)
                    search_ms.append(t)
                    search_n.append(n)
                    search_ok += int(plan.reached)
                    search_steps.append(plan.n_steps if plan.reached else n)
                    progress.advance(task)
                row["terrains"][name] = {"median_ms": summary(ms)["median"],
                                         "success_rate": float(np.mean(ok))}
                all_ms += ms
                all_ok += ok
                all_base_ms += b_ms
                all_base_ok += b_ok
            s = summary(all_ms)
            row.update(median_ms=s["median"], p90_ms=s["p90"], success_rate=float(np.mean(all_ok)),
                       goals=len(all_ms), median_cpu_ms=summary(cpu)["median"])
            if all_base_ms:
                b = summary(all_base_ms)
                row.update(baseline_median_ms=b["median"], baseline_p90_ms=b["p90"],
                           baseline_success_rate=float(np.mean(all_base_ok)),
                           baseline_median_cpu_ms=summary(b_cpu)["median"],
                           ratio=b["median"] / s["median"],
                           cpu_ratio=summary(b_cpu)["median"] / summary(cpu)["median"],
                           nlp_median_cpu_ms=summary(n_cpu)["median"],
                           nlp_success_rate=float(np.mean(n_ok)),
                           nlp_cpu_ratio=summary(n_cpu)["median"] / summary(cpu)["median"])
            results.append(row)
    search = summary(search_ms)
    drag = _drag(seed, 100)
    report = {
        "benchmark": "footsteps",
        "seed": seed,
        "goals_per_terrain_and_n": count,
        "terrains": list(TERRAIN_NAMES),
        "target_median_ms": TARGET_MS,
        "results": results,
        "search": {"median_ms": search["median"], "p90_ms": search["p90"],
                   "median_cpu_ms": summary(search_cpu)["median"],
                   "success_rate": search_ok / max(len(search_ms), 1),
                   "mean_steps": float(np.mean(search_steps)),
                   "mean_steps_of_goal_sequences": float(np.mean(search_n))},
        "drag": drag,
        "baseline": "the same search with Drake MathematicalProgram + Solve per QP, no warm start",
        "baseline_nlp": "the DRC's single nonlinear program per assignment (Drake + SNOPT)",
    }
    rows = [[r["n"], r["median_ms"], r["p90_ms"], r["median_cpu_ms"], r["success_rate"],
             *(r.get(k, float("nan")) for k in (
                 "baseline_median_cpu_ms", "baseline_success_rate", "cpu_ratio",
                 "nlp_median_cpu_ms", "nlp_success_rate", "nlp_cpu_ratio"))] for r in results]
    print_table(["N", "median ms", "p90 ms", "cpu ms", "success", "drake-QP cpu ms", "success",
                 "ratio", "NLP cpu ms", "success", "ratio"],
                rows, title=f"fixed-N footstep search ({count} goals x {len(TERRAIN_NAMES)} "
                            f"terrains per N; target {TARGET_MS} ms)")
    print(f"search N=1..{n_max}: median {search['median']:.3g} ms, success "
          f"{report['search']['success_rate']:.3f}, mean steps {report['search']['mean_steps']:.2f}"
          f" (goals made with {report['search']['mean_steps_of_goal_sequences']:.2f})")
    warm, cold = drag["warm"]["median_cpu_ms"], drag["cold"]["median_cpu_ms"]
    print(f"dragged goal, full search per 1 cm move: warm {warm:.3g} ms CPU, cold {cold:.3g} ms "
          f"(x{drag['ratio_cold_over_warm']:.2f})")
    write_json(json_out, report)
