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

``--spread wide`` draws each scene with :func:`costeer.sim.sample_wide_scene` instead: the
microwave anywhere within +-10 cm / +-25 deg, the mug anywhere free within +-10 cm at any yaw,
door springs and button force +-25% in the simulated truth only. The sampler never consults
the feasibility check; the check (``plan --check``) then runs on each scene, and a scene it
proves infeasible counts as rejected, with its reason: ``success_rate`` is over the scenes
it accepted, ``rejected_rate`` over all. ``--robot panda,jaco`` picks the arms (the Jaco's
worlds are ``library/kitchen/jaco/demoN.yaml``). ``--cluster local`` runs the sweep on a
local Ray cluster, ``--cluster ADDRESS`` on an existing one (``pip install costeer[cluster]``):
the same seeds give the same JSON.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path
from typing import Any

import click

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import print_table, summary, write_json

DEMOS = {1: "demo1.yaml", 2: "demo2.yaml", 3: "demo3.yaml"}
SOURCES = {"auto": "auto", "user": "shared", "check": ""}
"""Source -> autonomy of the run; ``check`` runs the feasibility check alone (no execution):
the rejected rate and each rejection's reason in seconds per scene, for triage."""
ROBOTS = {"panda": "", "jaco": "jaco"}
"""Arm -> folder of its demo worlds under ``library/kitchen``."""
SPREADS = ("narrow", "wide")
_PER_SEED = ("seed", "success", "rejected", "cause", "goal_satisfied", "physics_agrees",
             "time_s", "recoveries", "violations", "fault", "error", "wall_s", "draws",
             "model_error")
"""The fields of each run kept in the JSON (``per_seed``), for triaging failures."""

Job = tuple[int, str, int, bool, str, str]
"""(demo, source, seed, planned motions, spread, robot): one run, also the sort key."""

_CHECKS: dict[tuple[int, str, int], str | None] = {}
"""Per process: the check's verdict on a wide scene (shared by the sources of one seed)."""
_ACCEPTED: dict[tuple[int, str, int], Any] = {}
"""Per process: the check's accepted plan and motions of a wide scene, which its runs
execute (``run_task(checked=...)``: the check is what execution does)."""


def world_path(demo: int, robot: str) -> Path:
    from costeer.resources import library_dir

    folder = library_dir() / "kitchen"
    return (folder / ROBOTS[robot] if ROBOTS[robot] else folder) / DEMOS[demo]


def _rejected(job: Job, world: Any, library: Any) -> str | None:
    """Why the check proves the scene infeasible, or None when it accepts it."""
    from costeer.run.check import check_as_executed

    demo, _, seed, _, _, robot = job
    key = (demo, robot, seed)
    if key not in _CHECKS:
        try:
            repair = check_as_executed(world, library)
            if repair.ok:
                _ACCEPTED[key] = repair
            checked = [a.reason for a in repair.attempts if a.report is not None]
            _CHECKS[key] = None if repair.ok else "; then ".join(
                checked + [a.reason for a in repair.attempts if a.report is None])
        except Exception as exc:  # the check itself failed: say so, do not run blind
            _CHECKS[key] = f"the check failed: {type(exc).__name__}: {exc}"
    return _CHECKS[key]


def run_one(job: Job) -> dict[str, Any]:
    """One seeded run (in a worker process or a Ray task): the numbers the tables need."""
    import numpy as np

    from costeer.pipeline import load_inputs
    from costeer.resources import default_cats
    from costeer.run import RunSetup, run_task
    from costeer.sim import randomize_world, sample_wide_scene

    demo, source, seed, planned, spread, robot = job
    head = {"demo": demo, "source": source, "seed": seed, "planned": planned,
            "spread": spread, "robot": robot, "rejected": False, "success": False,
            "ticks_ms": [], "plans_ms": []}
    t0 = time.perf_counter()
    world, library, _ = load_inputs(world_path(demo, robot), default_cats())
    truth = None
    if spread == "wide":
        scene = sample_wide_scene(world, seed)
        world, truth = scene.world, scene.truth
        head |= {"draws": scene.draws, "model_error": scene.scales}
        why = _rejected(job, world, library)
        if why is not None:
            return head | {"rejected": True, "cause": f"rejected: {why}",
                           "wall_s": time.perf_counter() - t0}
    else:
        world = randomize_world(world, seed)
    if source == "check":
        why = why if spread == "wide" else _rejected(job, world, library)
        return head | {"rejected": why is not None, "cause": why and f"rejected: {why}",
                       "wall_s": time.perf_counter() - t0}
    try:
        accepted = _ACCEPTED.get((demo, robot, seed)) if spread == "wide" else None
        report = run_task(RunSetup(autonomy=SOURCES[source], seed=seed, plan_motions=planned),
                          world, library, sim_world=truth, checked=accepted)
    except Exception as exc:  # a planner or model error is a failed run, with its reason
        error = f"{type(exc).__name__}: {exc}"
        return head | {"error": error, "cause": error, "wall_s": time.perf_counter() - t0}
    r = report.result
    ok = bool(r.success and r.goal_satisfied and report.physics_agrees)
    cause = None if ok else (str(r.fault) if r.fault else "the goal does not hold"
                             if not r.goal_satisfied else _disagreement(r, report))
    return head | {
        "success": ok, "cause": cause,
        "time_s": r.sim_time_s, "violations": r.violation_ticks,
        "recoveries": r.recoveries, "fault": str(r.fault) if r.fault else None,
        "goal_satisfied": r.goal_satisfied, "physics_agrees": report.physics_agrees,
        "wall_s": time.perf_counter() - t0,
        "ticks_ms": (np.asarray(r.tick_s) * 1e3).round(5).tolist(),
        "plans_ms": (np.asarray(r.plan_s) * 1e3).round(3).tolist()}


def _disagreement(result: Any, report: Any) -> str:
    """Which facts the executor believes and the physics does not, and back (the physics
    carries the facts it does not decide over from the belief, so only decided ones differ)."""
    believed = {str(a) for a in result.final_facts}
    physics = {str(a) for a in report.physics_facts}
    parts = [f"believed, not physical: {' '.join(sorted(believed - physics))}"
             if believed - physics else "",
             f"physical, not believed: {' '.join(sorted(physics - believed))}"
             if physics - believed else ""]
    return "the final facts disagree with the physics: " + "; ".join(p for p in parts if p)


def _key(o: dict[str, Any]) -> Job:
    return (o["demo"], o["source"], o["seed"], o["planned"], o["spread"], o["robot"])


def _worker(chunk: list[Job], queue: Any) -> None:
    for job in chunk:
        queue.put(run_one(job))


def _parallel(jobs_list: list[Job], jobs: int, done: Any) -> list[dict[str, Any]]:
    """Run the jobs in ``jobs`` forked processes (the target is not pickled under fork)."""
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    procs = [ctx.Process(target=_worker, args=(jobs_list[i::jobs], queue))
             for i in range(jobs)]
    for p in procs:
        p.start()
    outcomes = []
    for _ in jobs_list:
        outcomes.append(queue.get())
        done(outcomes[-1])
    for p in procs:
        p.join()
    return outcomes


def run_jobs(jobs_list: list[Job], jobs: int = 1, cluster: str | None = None,
             done: Any = None) -> list[dict[str, Any]]:
    """Every job's outcome in the order of ``jobs_list``: in this process, in ``jobs``
    forked processes, or on a Ray cluster (``cluster``: ``local`` or an address)."""
    done = done or (lambda outcome: None)
    if cluster:
        from _cluster import run_on_ray

        outcomes = run_on_ray(run_one, jobs_list, cluster, jobs, done)
    elif jobs > 1:
        outcomes = _parallel(jobs_list, jobs, done)
    else:
        outcomes = []
        for j in jobs_list:
            outcomes.append(run_one(j))
            done(outcomes[-1])
    order = {job: i for i, job in enumerate(jobs_list)}
    return sorted(outcomes, key=lambda o: order[_key(o)])


def _progress() -> Any:
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                    TimeElapsedColumn(), TextColumn("{task.fields[last]}"),
                    console=Console(stderr=True), transient=False)


@click.command(name="execute")
@click.option("--runs", default=100, show_default=True, type=int,
              help="Seeded scenes per demo and source.")
@click.option("--demos", default="1,2,3", show_default=True, help="Demos to run.")
@click.option("--sources", default="auto,user", show_default=True,
              help="Command sources: auto (the Automaton), user (the simulated user), check "
                   "(the feasibility check alone, no execution: rejected rate and reasons).")
@click.option("--jobs", default=1, show_default=True, type=int,
              help="Worker processes (tick times are measured per process).")
@click.option("--motion", "motion", type=click.Choice(["planned", "cartesian", "both"]),
              default="planned", show_default=True,
              help="Point-to-point states: planned at their entry, the Cartesian controller "
                   "alone (the behaviour before planned motions), or both in one run (the "
                   "baseline next to the feature, with the ratio).")
@click.option("--spread", type=click.Choice(SPREADS), default="narrow", show_default=True,
              help="Scene sampling: narrow (a few cm around the tuned poses) or wide "
                   "(anywhere free in a reachable region, model error; the check rejects "
                   "what it proves infeasible).")
@click.option("--robot", "robots", default="panda", show_default=True,
              help="Comma-separated arms: panda, jaco.")
@click.option("--cluster", default=None,
              help="Run the sweep on Ray: 'local' starts a local cluster (--jobs CPUs), an "
                   "address joins one (needs pip install costeer[cluster]).")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write JSON here.")
def command(runs: int, demos: str, sources: str, jobs: int, motion: str, spread: str,
            robots: str, cluster: str | None, json_out: str | None) -> None:
    """Success rate, completion time and tick time of SCT execution (Table II demos)."""
    demo_ids = [int(d) for d in demos.split(",") if d.strip()]
    source_ids = [s.strip() for s in sources.split(",") if s.strip()]
    robot_ids = [r.strip() for r in robots.split(",") if r.strip()]
    for s in source_ids:
        if s not in SOURCES:
            raise click.UsageError(f"unknown source {s!r}; valid: {', '.join(SOURCES)}")
    for d in demo_ids:
        if d not in DEMOS:
            raise click.UsageError(f"unknown demo {d}; valid: 1, 2, 3")
    for r in robot_ids:
        if r not in ROBOTS:
            raise click.UsageError(f"unknown robot {r!r}; valid: {', '.join(ROBOTS)}")
        missing = [str(world_path(d, r)) for d in demo_ids if not world_path(d, r).exists()]
        if missing:
            raise click.UsageError(f"no {r} world for demo(s) {', '.join(missing)}")
    modes = {"planned": [True], "cartesian": [False], "both": [True, False]}[motion]
    jobs_list: list[Job] = [(d, s, k, m, spread, r) for m in modes for r in robot_ids
                            for d in demo_ids for s in source_ids for k in range(runs)]
    with _progress() as bar:
        task = bar.add_task(f"bench execute ({spread})", total=len(jobs_list), last="")

        def done(o: dict[str, Any]) -> None:
            verdict = ("ok" if o["success"] else "rejected" if o["rejected"]
                       else "accepted" if o["source"] == "check" else "failed")
            bar.update(task, advance=1, last=f"demo {o['demo']} {o['robot']} {o['source']} "
                       f"seed {o['seed']}: {verdict}")

        outcomes = run_jobs(jobs_list, jobs, cluster, done)

    results, rows = [], []
    ticks: dict[bool, list[float]] = {m: [] for m in modes}
    plans: list[float] = []
    for m, r, d, s in ((m, r, d, s) for m in modes for r in robot_ids for d in demo_ids
                       for s in source_ids):
        mine = [o for o in outcomes if o["demo"] == d and o["source"] == s
                and o["planned"] == m and o["robot"] == r]
        ok = [o for o in mine if o["success"]]
        accepted = [] if s == "check" else [o for o in mine if not o["rejected"]]
        ticks[m].extend(t for o in mine for t in o["ticks_ms"])
        plans.extend(t for o in mine for t in o["plans_ms"])
        times = summary([o["time_s"] for o in ok]) if ok else {"median": float("nan")}
        entry = {
            "demo": d, "robot": r, "source": s, "spread": spread, "runs": len(mine),
            "motion": "planned" if m else "cartesian",
            "success_rate": len(ok) / len(accepted) if accepted else float("nan"),
            "rejected_rate": sum(1 for o in mine if o["rejected"]) / len(mine) if mine
            else float("nan"),
            "time_s": times,
            "constraint_violations": {
                "runs_with_any": sum(1 for o in mine if o.get("violations", 0) > 0),
                "ticks_total": sum(o.get("violations", 0) for o in mine)},
            "recoveries": sum(o.get("recoveries", 0) for o in mine),
            "failures": [{"seed": o["seed"], "why": o.get("cause")}
                         for o in mine if not o["success"]][:20],
            "per_seed": [{k: o.get(k) for k in _PER_SEED} for o in mine],
        }
        results.append(entry)
        rows.append((d, r, s, entry["motion"], len(mine),
                     _percent(entry["rejected_rate"]),
                     "-" if s == "check" else _percent(entry["success_rate"]),
                     times["median"], entry["constraint_violations"]["runs_with_any"],
                     entry["recoveries"]))
    print_table(("demo", "robot", "source", "motion", "runs", "rejected", "success",
                 "time_s median", "runs w/ violations", "recoveries"), rows,
                title=f"SCT execution on randomised scenes ({spread} spread; success of "
                "the scenes the check accepted)")
    causes: dict[str, int] = {}
    for o in outcomes:
        if not o["success"] and o.get("cause"):
            c = str(o.get("cause"))
            causes[c[:110]] = causes.get(c[:110], 0) + 1
    for c, n in sorted(causes.items(), key=lambda kv: -kv[1])[:12]:
        print(f"  {n:3d} x {c}")
    if len(modes) == 2:
        for d, s in ((d, s) for d in demo_ids for s in source_ids):
            a, b = (next(e for e in results if e["demo"] == d and e["source"] == s
                         and e["robot"] == robot_ids[0] and e["motion"] == name)
                    for name in ("planned", "cartesian"))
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


def _percent(rate: float) -> str:
    """A rate as a table cell: "-" when there was nothing to count (nan)."""
    return "-" if math.isnan(rate) else f"{rate:.0%}"


def _summary_or_nan(values: list[float]) -> dict[str, float]:
    return summary(values) if values else {"median": float("nan"), "p99": float("nan")}
