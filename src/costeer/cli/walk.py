"""``costeer walk --terrain step --goal X Y YAW``: plan footsteps and walk the G1 in MuJoCo.

Headless. Exit 0 when the robot walked the plan, 3 when no plan of at most ``--max-steps``
reaches the goal (nothing is walked), 5 when the robot fell (the reason is printed).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import click

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

from costeer.humanoid.terrain import TERRAINS


@click.command(name="walk")
@click.option("--terrain", "terrain_name", default="flat", show_default=True,
              type=click.Choice(sorted(TERRAINS)), help="Terrain to walk on.")
@click.option("--goal", nargs=3, type=float, required=True, metavar="X Y YAW",
              help="Where the feet should end: their midpoint [m] and heading [rad].")
@click.option("--max-steps", default=10, show_default=True, type=click.IntRange(1, 30),
              help="Largest number of steps the planner tries (it tries 1..max).")
@click.option("--plan-only", is_flag=True, help="Plan the footsteps, do not walk.")
@click.option("--steps-per-plan", type=click.IntRange(1, 30), default=None,
              help="Walk plans of at most this many steps, replanning from the measured feet "
                   "after each (the DRC sent mostly two-step plans).")
@click.option("--png", "png_path", type=click.Path(path_type=Path),
              help="Draw the robot and its footsteps into this PNG.")
@click.option("--png-at", "png_at_s", type=click.FloatRange(0.0), default=None,
              help="Simulated time of the picture [s] (default: the end of the walk).")
@click.option("--reach", "reach", nargs=4, default=None, metavar="HAND X Y Z",
              type=(click.Choice(["left", "right"]), float, float, float),
              help="After the walk, reach with that hand to the point (x, y, z) [m].")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def command(terrain_name: str, goal: tuple[float, float, float], max_steps: int,
            plan_only: bool, steps_per_plan: int | None, png_path: Path | None,
            png_at_s: float | None, reach: tuple[str, float, float, float] | None,
            as_json: bool) -> int:
    """Plan footsteps to a goal and walk them in the simulator."""
    from costeer.cli import EXIT_FAULT, EXIT_NO_PLAN
    from costeer.humanoid.job import plan_and_walk

    job = plan_and_walk(terrain_name, *goal, max_steps=max_steps, walk=not plan_only,
                        picture=png_path, picture_at_s=png_at_s, reach=reach,
                        steps_per_plan=steps_per_plan)
    if as_json:
        click.echo(json.dumps(job.to_dict()))
    else:
        plan = job.plan
        click.echo(f"footsteps: {plan.n_steps} steps in {job.plan_ms:.1f} ms "
                   f"(reached: {plan.reached}, searched N={plan.searched_n[0]}.."
                   f"{plan.searched_n[-1]})")
        for s in plan.steps:
            click.echo(f"  {s.foot:5s} x={s.x_m:6.3f} y={s.y_m:6.3f} z={s.z_m:5.3f} "
                       f"yaw={s.yaw_rad:6.3f}  on {s.patch}")
        for i, (chunk, done) in enumerate(job.chunks):
            click.echo(f"  plan {i + 1}: {chunk.n_steps} steps, "
                       f"{'FELL' if done.fell else 'walked'}")
        if job.result is not None:
            r = job.result
            state = f"FELL ({r.reason})" if r.fell else "walked"
            click.echo(f"{state} in {r.duration_s:.2f} s simulated; final error "
                       f"{r.final_error_m * 100:.1f} cm, {r.drift_m_per_step * 100:.2f} cm/step")
        if job.reach is not None:
            click.echo(_reach_line(job))
    if not job.plan.reached:
        if not as_json:
            click.echo(f"costeer: no plan of at most {max_steps} steps reaches the goal (the "
                       f"closest ends {job.plan.position_error_m:.2f} m away)", err=True)
        return EXIT_NO_PLAN
    if job.result is not None and job.result.fell:
        return EXIT_FAULT
    if job.reach is not None and not job.reach.ok:
        if not as_json:
            click.echo(f"costeer: the reach target cannot be reached standing there "
                       f"({job.reach.status})", err=True)
        return EXIT_NO_PLAN
    if job.reach_result is not None and job.reach_result.fell:
        return EXIT_FAULT
    return 0


def _reach_line(job: Any) -> str:
    planned = job.reach
    if not planned.ok:
        return f"reach: not planned ({planned.status}) in {planned.solve_ms:.0f} ms"
    line = f"reach: planned in {planned.solve_ms:.0f} ms"
    done = job.reach_result
    if done is None:
        return line
    if done.fell:
        return f"{line}; FELL ({done.reason})"
    return f"{line}; executed, hand {job.hand_error_m * 100:.1f} cm from the target"
