"""``costeer bench posture``: the G1's quasi-static posture changes, planned and executed.

Seeded goals in the range a standing G1 can do with its feet where they are: the pelvis
0-20 cm lower or 2 cm higher, the trunk leaning -0.1..0.4 rad forward, the CoM anywhere from
0.8 of the way over the right sole's centre to 0.8 over the left's (:class:`PostureGoal`).
Each is planned from the standing keyframe by ``plan_posture`` (SNOPT) and, in the same run,
by the same program under IPOPT (the baseline: Drake's other nonlinear solver, no tuning);
with ``--execute`` the SNOPT posture is moved to by the walking controller in MuJoCo
(success: no fall, the CoM within 1 cm and the pelvis height within 1 cm of the plan).
"""

from __future__ import annotations

import click
import numpy as np
from rich.progress import Progress

from _common import print_table, summary, write_json
from costeer.humanoid import terrain


def _goals(rng: np.random.Generator, count: int) -> list:
    from costeer.humanoid.posture import PostureGoal

    return [PostureGoal(float(rng.uniform(-0.2, 0.02)), float(rng.uniform(-0.1, 0.4)),
                        float(rng.uniform(-0.8, 0.8))) for _ in range(count)]


@click.command(name="posture")
@click.option("--goals", "count", default=20, show_default=True, help="Posture goals.")
@click.option("--seed", default=0, show_default=True)
@click.option("--execute", is_flag=True, help="Also execute each posture in MuJoCo.")
@click.option("--no-baseline", is_flag=True, help="Skip the IPOPT baseline.")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write results here.")
def command(count: int, seed: int, execute: bool, no_baseline: bool,
            json_out: str | None) -> None:
    """Posture changes (crouch, lean, CoM shift): planning success and time, execution."""
    from pydrake.solvers import IpoptSolver

    from costeer.humanoid.posture import plan_posture
    from costeer.humanoid.walking import Walker, move_to_posture

    ground = terrain("flat")
    walker = Walker(ground)
    goals = _goals(np.random.default_rng(seed), count)
    ms, base_ms, ok, base_ok, executed, com_err = [], [], 0, 0, 0, []
    with Progress(transient=True) as progress:
        task = progress.add_task("posture", total=len(goals))
        for goal in goals:
            plan = plan_posture(walker.model, walker.data.qpos, goal)
            ms.append(plan.posture.solve_ms)
            ok += int(plan.ok)
            if not no_baseline:
                base = plan_posture(walker.model, walker.data.qpos, goal, solver=IpoptSolver())
                base_ms.append(base.posture.solve_ms)
                base_ok += int(base.ok)
            if execute and plan.ok:
                sim = Walker(ground)
                p = plan.posture
                done = move_to_posture(sim, p.joints, np.asarray(p.com_m),
                                       np.asarray(p.base_quat_wxyz))
                dz = abs(float(sim.data.xpos[sim.pelvis][2]) - plan.pelvis_z_m)
                com_err.append(done.com_error_m)
                executed += int(not done.fell and done.com_error_m < 0.01 and dz < 0.01)
            progress.advance(task)
    s, b = summary(ms), summary(base_ms)
    report: dict = {"benchmark": "posture", "seed": seed, "goals": len(goals),
                    "plan_success_rate": ok / len(goals), "plan_median_ms": s["median"],
                    "plan_p90_ms": s["p90"]}
    if not no_baseline:
        report["baseline"] = {"solver": "IPOPT", "success_rate": base_ok / len(goals),
                              "median_ms": b["median"], "p90_ms": b["p90"],
                              "ratio": b["median"] / s["median"]}
    if execute:
        report.update(execute_success_rate=executed / len(goals),
                      com_error_median_m=summary(com_err)["median"])
    print_table(["goals", "planned", "median ms", "p90 ms", "IPOPT planned", "IPOPT median ms",
                 "ratio", "executed", "CoM err m"],
                [[len(goals), report["plan_success_rate"], s["median"], s["p90"],
                  report.get("baseline", {}).get("success_rate", float("nan")),
                  b["median"], report.get("baseline", {}).get("ratio", float("nan")),
                  report.get("execute_success_rate", float("nan")),
                  report.get("com_error_median_m", float("nan"))]],
                title="G1 standing posture changes (Drake IK + MuJoCo)")
    write_json(json_out, report)
