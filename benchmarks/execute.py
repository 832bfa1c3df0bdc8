"""``costeer bench execute``: execute the Table II demos on seeded randomised scenes.

For each demo and each command source (the Automaton, ``auto``; the simulated user,
``user``) it runs N scenes: object poses perturbed with seed k (``costeer.sim.randomize``),
the plan made for that scene, the SCT executed in the MuJoCo kitchen (the simulated user
seeded with k too). A run succeeds when every state was executed, the goal holds in the
final symbolic state and that state agrees with the physics. Reported: success rate,
simulated completion time of the successful runs, constraint violations (ticks where the
measured actuated frame left the active constraint by more than 5 mm), recoveries, and the
executor's own compute time per tick (everything but the physics step), pooled over runs,
and the time of each motion planned at a state's entry. ``--motion both`` runs the baseline
(point-to-point states on the Cartesian controller alone) on the same seeds in the same run
and prints the ratio of the success rates.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

import click

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import print_table, summary, write_json

DEMOS = {1: "demo1.yaml", 2: "demo2.yaml", 3: "demo3.yaml"}
SOURCES = {"auto": "auto", "user": "shared"}
_PER_SEED = ("seed", "success", "goal_satisfied", "physics_agrees", "time_s", "recoveries",
             "violations", "fault", "error", "wall_s")
"""The fields of each run kept in the JSON (``per_seed``), for triaging failures."""


def _one(args: tuple[int, str, int, bool]) -> dict[str, Any]:
    """One seeded run (in a worker process): the numbers the tables need."""
    import numpy as np

    from costeer.cli.run import execute_task
    from costeer.pipeline import load_inputs
    from costeer.resources import default_cats, library_dir
    from costeer.sim import randomize_world

    demo, source, seed, planned = args
    world, library, _ = load_inputs(library_dir() / "kitchen" / DEMOS[demo], default_cats())
    world = randomize_world(world, seed)
    t0 = time.perf_counter()
    try:
        report = execute_task(world, library, autonomy=SOURCES[source], seed=seed,
                              plan_motions=planned)
    except Exception as exc:  # a planner or model error is a failed run, with its reason
        return {"demo": demo, "source": source, "seed": seed, "planned": planned,
                "success": False,
                "error": f"{type(exc).__name__}: {exc}", "ticks_ms": [], "plans_ms": []}
    r = report.result
    ok = bool(r.success and r.goal_satisfied and report.physics_agrees)
    return {"demo": demo, "source": source, "seed": seed, "planned": planned, "success": ok,
            "time_s": r.sim_time_s, "violations": r.violation_ticks,
            "recoveries": r.recoveries, "fault": str(r.fault) if r.fault else None,
            "goal_satisfied": r.goal_satisfied, "physics_agrees": report.physics_agrees,
            "wall_s": time.perf_counter() - t0,
            "ticks_ms": (np.asarray(r.tick_s) * 1e3).round(5).tolist(),
            "plans_ms": (np.asarray(r.plan_s) * 1e3).round(3).tolist()}


def _worker(chunk: list[tuple[int, str, int, bool]], queue: Any) -> None:
    for job in chunk:
        queue.put(_one(job))


def _parallel(jobs_list: list[tuple[int, str, int, bool]], jobs: int) -> list[dict[str, Any]]:
    """Run the jobs in ``jobs`` forked processes (the target is not pickled under fork)."""
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    procs = [ctx.Process(target=_worker, args=(jobs_list[i::jobs], queue))
             for i in range(jobs)]
    for p in procs:
        p.start()
    outcomes = [queue.get() for _ in jobs_list]
    for p in procs:
        p.join()
    order = {job: i for i, job in enumerate(jobs_list)}
    return sorted(outcomes,
                  key=lambda o: order[(o["demo"], o["source"], o["seed"], o["planned"])])


@click.command(name="execute")
@click.option("--runs", default=100, show_default=True, type=int,
              help="Seeded scenes per demo and source.")
@click.option("--demos", default="1,2,3", show_default=True, help="Demos to run.")
@click.option("--sources", default="auto,user", show_default=True,
              help="Command sources: auto (the Automaton), user (the simulated user).")
@click.option("--jobs", default=1, show_default=True, type=int,
              help="Worker processes (tick times are measured per process).")
@click.option("--motion", "motion", type=click.Choice(["planned", "cartesian", "both"]),
              default="planned", show_default=True,
              help="Point-to-point states: planned at their entry, the Cartesian controller "
                   "alone (the behaviour before planned motions), or both in one run (the "
                   "baseline next to the feature, with the ratio).")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write JSON here.")
def command(runs: int, demos: str, sources: str, jobs: int, motion: str,
            json_out: str | None) -> None:
    """Success rate, completion time and tick time of SCT execution (Table II demos)."""
    demo_ids = [int(d) for d in demos.split(",") if d.strip()]
    source_ids = [s.strip() for s in sources.split(",") if s.strip()]
    for s in source_ids:
        if s not in SOURCES:
            raise click.UsageError(f"unknown source {s!r}; valid: {', '.join(SOURCES)}")
    for d in demo_ids:
        if d not in DEMOS:
            raise click.UsageError(f"unknown demo {d}; valid: 1, 2, 3")
    modes = {"planned": [True], "cartesian": [False], "both": [True, False]}[motion]
    jobs_list = [(d, s, k, m) for m in modes for d in demo_ids for s in source_ids
                 for k in range(runs)]
    if jobs > 1:
        outcomes = _parallel(jobs_list, jobs)
    else:
        outcomes = [_one(j) for j in jobs_list]

    results, rows = [], []
    ticks: dict[bool, list[float]] = {m: [] for m in modes}
    plans: list[float] = []
    for m in modes:
        for d in demo_ids:
            for s in source_ids:
                mine = [o for o in outcomes
                        if o["demo"] == d and o["source"] == s and o["planned"] == m]
                ok = [o for o in mine if o["success"]]
                ticks[m].extend(t for o in mine for t in o["ticks_ms"])
                plans.extend(t for o in mine for t in o["plans_ms"])
                times = summary([o["time_s"] for o in ok]) if ok else {"median": float("nan")}
                entry = {
                    "demo": d, "source": s, "runs": len(mine),
                    "motion": "planned" if m else "cartesian",
                    "success_rate": len(ok) / len(mine) if mine else float("nan"),
                    "time_s": times,
                    "constraint_violations": {
                        "runs_with_any": sum(1 for o in mine if o.get("violations", 0) > 0),
                        "ticks_total": sum(o.get("violations", 0) for o in mine)},
                    "recoveries": sum(o.get("recoveries", 0) for o in mine),
                    "failures": [{"seed": o["seed"], "why": o.get("fault") or o.get("error")}
                                 for o in mine if not o["success"]][:20],
                    "per_seed": [{k: o.get(k) for k in _PER_SEED} for o in mine],
                }
                results.append(entry)
                rows.append((d, s, entry["motion"], len(mine), f"{entry['success_rate']:.0%}",
                             times["median"], entry["constraint_violations"]["runs_with_any"],
                             entry["recoveries"]))
    print_table(("demo", "source", "motion", "runs", "success", "time_s median",
                 "runs w/ violations", "recoveries"), rows,
                title="SCT execution on randomised scenes")
    if len(modes) == 2:
        for d in demo_ids:
            for s in source_ids:
                a, b = (next(r for r in results if r["demo"] == d and r["source"] == s
                             and r["motion"] == name) for name in ("planned", "cartesian"))
                ratio = a["success_rate"] / b["success_rate"] if b["success_rate"] else None
                print(f"demo {d} {s}: success planned / cartesian = "
                      f"{a['success_rate']:.0%} / {b['success_rate']:.0%}"
                      + (f" (x{ratio:.2f})" if ratio is not None else ""))
    tick = _summary_or_nan(ticks[modes[0]])
    print(f"executor tick (without physics): median {tick['median']:.3f} ms, "
          f"p99 {tick.get('p99', float('nan')):.3f} ms over {len(ticks[modes[0]])} ticks")
    plan = _summary_or_nan(plans)
    if plans:
        print(f"motion planned at state entry: median {plan['median']:.0f} ms, "
              f"p99 {plan.get('p99', float('nan')):.0f} ms over {len(plans)} motions "
              "(the robot holds meanwhile; not in the tick times)")
    out: dict[str, Any] = {
        "results": results,
        "tick_ms": {"median": tick["median"], "p99": tick.get("p99"), "mean": tick.get("mean"),
                    "ticks": len(ticks[modes[0]])},
        "motion_plan_ms": {"median": plan["median"], "p99": plan.get("p99"),
                           "motions": len(plans)}}
    if len(modes) == 2:
        base = _summary_or_nan(ticks[False])
        out["tick_ms_cartesian"] = {"median": base["median"], "p99": base.get("p99"),
                                    "ticks": len(ticks[False])}
    write_json(json_out, out)


def _summary_or_nan(values: list[float]) -> dict[str, float]:
    return summary(values) if values else {"median": float("nan"), "p99": float("nan")}
