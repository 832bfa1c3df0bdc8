"""``costeer bench walk``: the G1 walks footstep plans in MuJoCo on flat ground, a step, blocks.

Per terrain, ``--runs`` seeded goals (flat: 0.5-1.5 m ahead, up to 0.3 m aside, heading within
0.5 rad; step: on the 10 cm step, 0.3-1.0 m past its edge; blocks: on the third to fifth block
or beyond), each planned by the footstep planner (N up to 20) and walked from the standing
keyframe in a fresh simulation. A run succeeds when the robot walks the whole plan without a
fall. ``drift_m_per_step`` is the final feet midpoint's distance from the plan's, divided by
the number of steps (the DRC reported about 2 cm per step on Atlas, with a real state
estimator; here the controller reads the simulator's state). With ``--push-n F``, each walk
also gets one shove of F newtons on the pelvis for 0.1 s, horizontal in a random direction,
at a random time between the first step and the last: a robustness check, since the gait
itself does not replan its steps.

``task``: the humanoid kitchen task (``library/kitchen/humanoid/demo1.yaml``: walk to the
table, right palm to the mug) run end to end ``--task-runs`` times in supervised autonomy, as
``costeer run --autonomy auto`` runs it (Fast Downward plans the CATs, footsteps approved
automatically). Run i perturbs the world with ``randomize_world(world, seed + i, scale=3)``:
the table within 6 cm, the mug within 9 cm more and 1 rad about its axis, so the stance and
the reach target move from run to run. A run succeeds when every state's transition held in
the simulation and the goal is satisfied.
"""

from __future__ import annotations

import time

import click
import numpy as np
from rich.progress import Progress

from _common import print_table, summary, write_json
from costeer.humanoid import G1, terrain
from costeer.humanoid.footsteps import FootstepPlanner, FootstepProblem, Stance
from costeer.humanoid.walking import Walker

TERRAIN_NAMES = ("flat", "step", "blocks")


def _goal(rng: np.random.Generator, name: str) -> tuple[float, float, float]:
    if name == "flat":
        return rng.uniform(0.5, 1.5), rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5)
    if name == "step":
        return rng.uniform(1.3, 2.0), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)
    x = float(rng.choice([1.75, 2.15, 2.55, 3.4]))
    return x, rng.uniform(-0.15, 0.15), rng.uniform(-0.2, 0.2)


def _replanned(walker: Walker, goal: Stance, steps_per_plan: int):  # type: ignore[no-untyped-def]
    """Walk in short plans; a WalkResult-like summary with drift measured against the goal."""
    from types import SimpleNamespace

    from costeer.humanoid.walking import walk_replanning

    done = walk_replanning(walker, goal, steps_per_plan=steps_per_plan, max_steps=20)
    end = walker.stance()
    error = float(np.linalg.norm(0.5 * (end.left.xy + end.right.xy)
                                 - 0.5 * (goal.left.xy + goal.right.xy)))
    landing = [e for _, r in done.chunks for e in r.landing_errors_m]
    return SimpleNamespace(fell=done.fell, reached=done.reached, reason=done.reason,
                           landing_errors_m=landing, drift_m_per_step=error / max(done.steps, 1))


def _shove(rng: np.random.Generator, walker: Walker, plan, push_n: float):  # type: ignore[no-untyped-def]
    """A tick callback applying one horizontal push to the pelvis (none when ``push_n`` is 0)."""
    if push_n <= 0:
        return None
    t_push = rng.uniform(1.0, 1.0 + 1.05 * max(plan.n_steps - 1, 1))
    angle = rng.uniform(0, 2 * np.pi)
    force = push_n * np.array([np.cos(angle), np.sin(angle), 0.0])
    pelvis = walker.pelvis

    def tick(t: float) -> None:
        walker.data.xfrc_applied[pelvis, :3] = force if t_push <= t < t_push + 0.1 else 0.0

    return tick


@click.command(name="walk")
@click.option("--runs", default=5, show_default=True, type=click.IntRange(0),
              help="Walks per terrain (0: only the task row).")
@click.option("--seed", default=0, show_default=True)
@click.option("--terrain", "names", multiple=True, type=click.Choice(TERRAIN_NAMES),
              help="Terrains to walk (default: all).")
@click.option("--push-n", default=0.0, show_default=True, type=click.FloatRange(0.0),
              help="Shove the pelvis once per walk with this force for 0.1 s [N].")
@click.option("--steps-per-plan", type=click.IntRange(1, 30), default=None,
              help="Walk plans of at most this many steps, replanning after each (drift is "
                   "then the final feet midpoint's distance from the goal, per step).")
@click.option("--task-runs", default=3, show_default=True, type=click.IntRange(0),
              help="Runs of the humanoid kitchen task in supervised autonomy (0: skip).")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write results here.")
def command(runs: int, seed: int, names: tuple[str, ...], push_n: float,
            steps_per_plan: int | None, task_runs: int, json_out: str | None) -> None:
    """Walking success, falls and drift per terrain in MuJoCo."""
    planner = FootstepPlanner()
    rows, out = [], []
    names = (names or TERRAIN_NAMES) if runs else ()
    with Progress(transient=True) as progress:
        task = progress.add_task("walking", total=runs * len(names))
        for name in names:
            ground = terrain(name)
            rng = np.random.default_rng([seed, TERRAIN_NAMES.index(name)])
            push_rng = np.random.default_rng([seed, TERRAIN_NAMES.index(name), 7])
            ok, falls, unplanned, drift, landing, wall, reasons = 0, 0, 0, [], [], [], []
            for _ in range(runs):
                x, y, yaw = _goal(rng, name)
                walker = Walker(ground)
                goal = Stance.at(x, y, yaw, G1.stance_width_m,
                                 z_m=ground.height_at(np.array([x, y])))
                plan = planner.plan(FootstepProblem(ground, walker.stance(), goal), n_max=20)
                progress.advance(task)
                if not plan.reached:
                    unplanned += 1
                    continue
                t0 = time.perf_counter()
                if steps_per_plan is not None:
                    result = _replanned(walker, goal, steps_per_plan)
                else:
                    result = walker.walk(plan, on_tick=_shove(push_rng, walker, plan, push_n))
                wall.append(time.perf_counter() - t0)
                if result.fell:
                    falls += 1
                    reasons.append(result.reason)
                    continue
                if not getattr(result, "reached", True):  # replanning gave up before the goal
                    unplanned += 1
                    reasons.append(result.reason)
                    continue
                ok += 1
                drift.append(result.drift_m_per_step)
                landing += list(result.landing_errors_m)
            entry = {"terrain": name, "runs": runs, "success_rate": ok / runs, "falls": falls,
                     "not_planned": unplanned,
                     "drift_m_per_step": float(np.mean(drift)) if drift else float("nan"),
                     "landing_error_median_m": summary(landing)["median"],
                     "wall_s_per_walk": summary(wall)["median"], "fall_reasons": reasons}
            out.append(entry)
            rows.append([name, runs, entry["success_rate"], falls, unplanned,
                         entry["drift_m_per_step"], entry["landing_error_median_m"],
                         entry["wall_s_per_walk"]])
    if rows:
        print_table(["terrain", "runs", "success", "falls", "no plan", "drift m/step",
                     "landing err m", "wall s/walk"], rows,
                    title="G1 walking in MuJoCo" + (f" (one {push_n:g} N push per walk)"
                                                    if push_n else ""))
    task_entry = _task(task_runs, seed) if task_runs else None
    if task_entry is not None:
        print_table(["task", "runs", "success", "falls", "median steps", "median sim s",
                     "wall s/run"],
                    [[task_entry["world"], task_runs, task_entry["success_rate"],
                      task_entry["falls"], task_entry["median_steps"], task_entry["median_sim_s"],
                      task_entry["wall_s_per_run"]]],
                    title="The humanoid kitchen task, supervised autonomy")
    write_json(json_out, {"benchmark": "walk", "seed": seed, "terrains": out, "task": task_entry,
                          "push_n": push_n,
                          "steps_per_plan": steps_per_plan,
                          "state": "simulator ground truth (no estimator)"})


def _task(runs: int, seed: int) -> dict:
    """The humanoid kitchen task in supervised autonomy, ``runs`` perturbed worlds."""
    from costeer.pipeline import load_inputs
    from costeer.resources import default_cats, library_dir
    from costeer.run import RunSetup, run_humanoid_task
    from costeer.sim import randomize_world

    path = library_dir() / "kitchen" / "humanoid" / "demo1.yaml"
    world, library, _ = load_inputs(path, default_cats())
    ok, falls, steps, sim_s, wall, failures = 0, 0, [], [], [], []
    with Progress(transient=True) as progress:
        bar = progress.add_task("kitchen task", total=runs)
        for i in range(runs):
            t0 = time.perf_counter()
            report = run_humanoid_task(RunSetup(autonomy="auto"),
                                       randomize_world(world, seed + i, scale=3.0), library)
            wall.append(time.perf_counter() - t0)
            r = report.result
            ok += int(r.success and report.physics_agrees)
            falls += int(any("fell" in f["reason"] for f in r.failures))
            steps.append(r.steps_walked)
            sim_s.append(r.sim_time_s)
            failures += [f"run {i}: {f['reason']}" for f in r.failures]
            progress.advance(bar)
    return {"world": "kitchen/humanoid/demo1", "autonomy": "auto", "runs": runs,
            "success_rate": ok / runs, "falls": falls,
            "median_steps": float(np.median(steps)), "median_sim_s": float(np.median(sim_s)),
            "wall_s_per_run": summary(wall)["median"], "failures": failures,
            "perturbation": "randomize_world(scale=3)"}
