"""``costeer run``: plan a goal, generate the SCT and execute it in the simulator.

Autonomy levels: ``shared`` (a person steers: the simulated user unless ``--device`` names
one), ``auto`` (supervised autonomy: the Automaton steers), ``mixed`` (the person steers and
hands over to the Automaton on a schedule: by default, in each CAT the person does the first
block and the Automaton the rest; ``--auto-states 3-5,8`` sets it). With ``--recover`` a
failed state (timeout, slip) makes the executor read the symbolic state from the simulation,
replan and continue.

The run itself is :func:`costeer.run.run_task`, the composition the benchmarks use too;
this command only reads the options into a :class:`~costeer.run.RunSetup`. A world whose
robot is a humanoid runs :func:`costeer.run.run_humanoid_task` instead (walk_to and
standing reaches; ``--approve`` asks before each supervised walk, ``--png`` draws the end).
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import click

from costeer.cli import EXIT_FAULT, EXIT_NO_PLAN, EXIT_OK
from costeer.cli.options import FiniteFloat, InputPath, OutputFile

if TYPE_CHECKING:
    from costeer.cat import CatLibrary
    from costeer.humanoid.footsteps import FootstepPlan
    from costeer.run import Autonomy, Device, RunSetup
    from costeer.sct import SCTState
    from costeer.world import Formula, World

__all__ = ["command"]


@click.command(name="run")
@click.option("--world", "world_path", type=InputPath(dir_okay=False),
              help="World file; default: the kitchen demo 1.")
@click.option("--cats", "cats_dir", type=InputPath(file_okay=False),
              help="Folder of *.cat files; default: the kitchen library.")
@click.option("--goal", default=None, help="PDDL goal; default: the world file's goal.")
@click.option("--autonomy", type=click.Choice(["shared", "auto", "mixed"]), default="auto",
              show_default=True, help="Who steers: a person, the Automaton, or both.")
@click.option("--seed", default=0, show_default=True, type=click.IntRange(min=0),
              help="Seed of the simulated user.")
@click.option("--randomize", "randomize_seed", type=click.IntRange(min=0), default=None,
              help="Perturb object poses with this seed before planning.")
@click.option("--device", type=click.Choice(["sim", "keyboard"]), default="sim",
              show_default=True, help="The person's device for shared/mixed autonomy.")
@click.option("--auto-states", default=None,
              help="Mixed autonomy: SCT states the Automaton steers, e.g. 3-5,8.")
@click.option("--log", "log_path", type=OutputFile(),
              help="Write the event log (JSON lines) here.")
@click.option("--rate", "rate_hz", default=100.0, show_default=True,
              type=FiniteFloat(1.0, 1000.0), help="Executor tick rate [Hz], 1 to 1000.")
@click.option("--no-recover", is_flag=True, help="Stop on a failed state instead of replanning.")
@click.option("--cartesian", is_flag=True,
              help="Drive point-to-point states with the Cartesian controller alone, "
                   "without motions planned at their entry.")
@click.option("--perceive", is_flag=True,
              help="Start from priors perturbed by up to 10 cm / 30 deg and fit the objects "
                   "the plan needs from the head camera (a simulated operator's clicks).")
@click.option("--max-time", "max_time_s", default=600.0, show_default=True,
              type=FiniteFloat(0.0, 86400.0, low_open=True),
              help="Stop after this much simulated time [s], 0 < S <= 86400.")
@click.option("--png", "png_path", type=OutputFile(),
              help="Humanoid: draw the robot at the end of the run into this PNG.")
@click.option("--approve", is_flag=True,
              help="Humanoid: show each walk's planned footsteps and ask before walking "
                   "them (default: approve automatically, logged).")
@click.option("--check", is_flag=True,
              help="Check the plan first as `plan --check` does (exit 3 with its reasons "
                   "when it is infeasible), then execute the checked plan, following its "
                   "planned motions where the arm is where the check had it.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def command(world_path: str | None, cats_dir: str | None, goal: str | None, autonomy: Autonomy,
            seed: int, randomize_seed: int | None, device: Device, auto_states: str | None,
            log_path: str | None, rate_hz: float, no_recover: bool, cartesian: bool,
            perceive: bool, max_time_s: float, png_path: str | None, approve: bool,
            check: bool, as_json: bool) -> int:
    """Plan, generate the SCT and execute it in the MuJoCo kitchen.

    Exit codes: 0 success, 2 bad input, 3 no plan, 4 planner failure, 5 execution fault
    (the robot was stopped; the log is kept), 1 a bug (the robot was stopped; please report
    it), 130/143 stopped by SIGINT/SIGTERM (the robot held, the log closed).
    """
    from costeer.errors import ExecutionError, InternalError, Interrupted
    from costeer.execution import parse_schedule
    from costeer.pipeline import load_inputs, parse_goal
    from costeer.resources import default_cats, default_world
    from costeer.run import NoPlan, RunSetup, run_task

    world, library, warnings = load_inputs(world_path or default_world(),
                                           cats_dir or default_cats())
    for w in warnings:
        click.echo(f"costeer: warning: {w}", err=True)
    if randomize_seed is not None:
        from costeer.sim import randomize_world

        world = randomize_world(world, randomize_seed)
    parsed = parse_goal(goal, world, library) if goal else None
    setup = RunSetup(autonomy=autonomy,
                     schedule=parse_schedule(auto_states) if auto_states else None,
                     device=device, seed=seed, rate_hz=rate_hz, max_time_s=max_time_s,
                     realtime=device == "keyboard", recover=not no_recover,
                     plan_motions=not cartesian, perceive=perceive)
    from costeer.run import humanoid_robot_of

    if humanoid_robot_of(world) is not None:
        return _run_humanoid(setup, world, library, parsed, log_path, png_path, approve,
                             as_json)
    checked = None
    if check:
        from costeer.cli.plan import report_infeasible
        from costeer.run.check import check_as_executed

        checked = check_as_executed(world, library, parsed)
        if not checked.ok:
            return report_infeasible(checked, as_json)
    try:
        report = run_task(setup, world, library, parsed, log_path=log_path, checked=checked)
    except NoPlan as exc:
        click.echo(json.dumps({"success": False, "reason": str(exc)}) if as_json else str(exc))
        return EXIT_NO_PLAN
    except Interrupted as exc:
        if exc.detail and log_path:  # the executor held the robot and closed the log
            exc.detail += f"; log: {log_path}"
        raise
    r = report.result
    if r.fault is not None and r.fault.kind == "internal_error":
        where = (f"the log {log_path} has the traceback (event internal_error)" if log_path
                 else f"traceback:\n{report.traceback}")
        raise InternalError(f"internal error in the executor: {r.fault.message}; the robot "
                            f"was stopped; please report it: {where}")
    if as_json:
        click.echo(json.dumps(report.to_dict()))
    else:
        click.echo(f"plan: {', '.join(report.plan)}")
        click.echo(f"{'success' if r.success else 'FAILED'}: {r.states} states, "
                   f"{r.switches} switches, {r.recoveries} recoveries, "
                   f"{r.sim_time_s:.1f} s simulated; goal "
                   f"{'satisfied' if r.goal_satisfied else 'NOT satisfied'}; physics "
                   f"{'agrees' if report.physics_agrees else 'DISAGREES'}")
        click.echo("final facts: " + " ".join(r.final_facts))
        if report.perception is not None:
            fits = ", ".join(f"{n} {1e3 * f['pos_err_m']:.1f} mm"
                             for n, f in report.perception["fitted"].items())
            click.echo(f"perceived: {fits or 'nothing'}"
                       + (f"; never seen: {', '.join(report.perception['never_seen'])}"
                          if report.perception["never_seen"] else ""))
    if r.fault is not None:
        raise ExecutionError(f"execution stopped: {r.fault}"
                             + (f" (log: {log_path})" if log_path else ""))
    return EXIT_OK if r.success else EXIT_FAULT


def _run_humanoid(setup: RunSetup, world: World, library: CatLibrary, goal: Formula | None,
                  log_path: str | None, png_path: str | None, approve: bool,
                  as_json: bool) -> int:
    """``costeer run`` with a humanoid (:func:`costeer.run.run_humanoid_task`)."""
    from costeer.errors import ExecutionError
    from costeer.run import NoPlan, run_humanoid_task

    try:
        report = run_humanoid_task(setup, world, library, goal, log_path=log_path,
                                   approve=prompt_approve if approve else None,
                                   picture=png_path)
    except NoPlan as exc:
        click.echo(json.dumps({"success": False, "reason": str(exc)}) if as_json else str(exc))
        return EXIT_NO_PLAN
    r = report.result
    if as_json:
        click.echo(json.dumps(report.to_dict()))
    else:
        click.echo(f"plan: {', '.join(report.plan)}")
        click.echo(f"{'success' if r.success else 'FAILED'}: {r.states} states "
                   f"({r.steered_states} steered), {r.steps_walked} steps in {r.plans} "
                   f"footstep plans, {r.sim_time_s:.1f} s simulated; goal "
                   f"{'satisfied' if r.goal_satisfied else 'NOT satisfied'}; physics "
                   f"{'agrees' if report.physics_agrees else 'DISAGREES'}")
        click.echo("final facts: " + " ".join(r.final_facts))
    if r.fault is not None:
        raise ExecutionError(f"execution stopped: {r.fault}"
                             + (f" (log: {log_path})" if log_path else ""))
    return EXIT_OK if r.success else EXIT_FAULT


def prompt_approve(plan: FootstepPlan, state: SCTState) -> bool:
    """Show the planned footsteps on the terminal and ask the operator."""
    click.echo(f"state {state.index} ({state.grounded_action}): {plan.n_steps} footsteps")
    for i, s in enumerate(plan.steps):
        click.echo(f"  {i + 1:2d} {s.foot:5s} x {s.x_m:6.3f}  y {s.y_m:6.3f}  "
                   f"yaw {s.yaw_rad:6.3f}")
    return bool(click.confirm("walk them?", default=True))


