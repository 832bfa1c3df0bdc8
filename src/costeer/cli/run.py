"""``costeer run``: plan a goal, generate the SCT and execute it in the simulator.

Autonomy levels: ``shared`` (a person steers: the simulated user unless ``--device`` names
one), ``auto`` (supervised autonomy: the Automaton steers), ``mixed`` (the person steers and
hands over to the Automaton on a schedule: by default, in each CAT the person does the first
block and the Automaton the rest; ``--auto-states 3-5,8`` sets it). With ``--recover`` a
failed state (timeout, slip) makes the executor read the symbolic state from the simulation,
replan and continue.

:func:`execute_task` is the composition the benchmarks use too.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import click

from costeer.cli import EXIT_FAULT, EXIT_NO_PLAN, EXIT_OK
from costeer.cli.options import FiniteFloat, InputPath, OutputFile

__all__ = ["RunReport", "command", "default_schedule", "execute_task"]


@dataclass
class RunReport:
    """What a run produced: the execution result, the plan and the physics check."""

    result: Any
    plan: list[str]
    physics_facts: list[str] = field(default_factory=list)
    physics_agrees: bool | None = None
    log_events: int = 0
    perception: dict[str, Any] | None = None
    """With ``--perceive``: the fit errors per object and those never seen."""
    traceback: str = ""
    """The traceback of a bug caught in the executor (empty otherwise)."""

    def to_dict(self) -> dict[str, Any]:
        r = self.result
        return {"success": r.success, "goal_satisfied": r.goal_satisfied,
                "final_facts": list(r.final_facts), "sim_time_s": round(r.sim_time_s, 3),
                "states": r.states, "switches": r.switches, "recoveries": r.recoveries,
                "physics_agrees": self.physics_agrees, "physics_facts": self.physics_facts,
                "plan": self.plan, "fault": str(r.fault) if r.fault else None,
                "failures": [f.to_dict() for f in r.failures],
                **({"perception": self.perception} if self.perception is not None else {})}


def default_schedule(sct: Any) -> tuple[Any, ...]:
    """Mixed autonomy: in every CAT the person steers the first block, the Automaton the rest."""
    from costeer.execution import ScheduleEntry

    out = []
    for action_index in sorted({b.action_index for b in sct.blocks}):
        blocks = [b for b in sct.blocks if b.action_index == action_index]
        if len(blocks) > 1:
            out.append(ScheduleEntry(blocks[1].first, blocks[-1].last, "auto"))
    return tuple(out)


def execute_task(world: Any, library: Any, goal: Any = None, *, autonomy: str = "auto",
                 seed: int = 0, log_path: str | None = None, device: str = "sim",
                 auto_states: str | None = None, recover: bool = True,
                 rate_hz: float = 100.0, max_time_s: float = 600.0,
                 settle_s: float = 1.5, user_model: Any = None,
                 plan_motions: bool = True, perceive: bool = False,
                 sim_world: Any = None) -> RunReport:
    """Plan ``goal`` in ``world``, execute the SCT in a fresh simulation, check the physics.

    With ``perceive`` the simulation stands where ``world`` says, costeer gets perturbed
    priors and plans and executes on what it fits (:mod:`costeer.perception.perceive`).
    ``sim_world`` is the world the simulator builds when it differs from the one the robot
    believes (model error: the same poses, other spring forces); default ``world``.
    """
    from costeer.execution import (
        Arbiter,
        Automaton,
        CallbackRecovery,
        EventLog,
        Executor,
        ExecutorConfig,
        KeyboardSource,
        SafetyLimits,
        SimulatedUser,
        parse_schedule,
    )
    from costeer.motion.online import OnlinePlanner
    from costeer.pipeline import plan_task
    from costeer.sim import Simulation, build_scene
    from costeer.sim.facts import checked_predicates, facts_from_truth
    from costeer.world import WorldState

    sim: Any = None
    perception = None
    robot: Any = None
    if perceive:
        from costeer.perception.belief import PerceivedRobot
        from costeer.perception.perceive import Perception, perturb_priors

        sim = Simulation(build_scene(world if sim_world is None else sim_world),
                         control_rate_hz=min(rate_hz, 100.0))
        prior = perturb_priors(world, seed)
        first = plan_task(prior, library, goal)
        if not first.found or first.sct is None:
            raise _NoPlan(f"no plan for {first.result.goal}: {first.result.reason}")
        robot = PerceivedRobot.of_simulation(sim, sim.robot(first.sct.states[0].robot
                                                            if first.sct.states else None))
        perception = Perception(sim, robot, prior, seed=seed)
        perception.need(sorted({a for step in first.sct.plan for a in step.args}))
        perception.look()
        world = perception.world
    task = plan_task(world, library, goal)
    if not task.found or task.sct is None:
        raise _NoPlan(f"no plan for {task.result.goal}: {task.result.reason}")
    sct = task.sct
    schedule: tuple[Any, ...] = ()
    if autonomy == "mixed":
        schedule = parse_schedule(auto_states) if auto_states else default_schedule(sct)
        _check_schedule(schedule, len(sct.states))
    if sim is None:
        sim = Simulation(build_scene(world if sim_world is None else sim_world),
                         control_rate_hz=min(rate_hz, 100.0))
    if perception is None:
        robot = sim.robot(sct.states[0].robot if sct.states else None)
    user = None
    if autonomy in ("shared", "mixed"):
        user = KeyboardSource() if device == "keyboard" else SimulatedUser(seed, user_model)
    arbiter = Arbiter(user, Automaton(), initial="auto" if autonomy == "auto" else "user",
                      schedule=schedule)
    limits = SafetyLimits.for_robot(robot.description.spec,
                                    world.instance(robot.info.instance).pose)
    config = ExecutorConfig(rate_hz=rate_hz, limits=limits, max_time_s=max_time_s,
                            realtime=device == "keyboard")

    def estimate(believed: WorldState) -> frozenset[Any]:
        return facts_from_truth(sim, believed.facts)

    def replan(state: WorldState, exclude: Any = ()) -> Any:
        belief = perception.world if perception is not None else world
        return plan_task(belief, library, task.result.goal, state, exclude=exclude).sct

    recovery = CallbackRecovery(estimate, replan) if recover else None
    motion = OnlinePlanner.for_simulation(world, sim) if plan_motions else None
    log = EventLog(log_path)
    try:
        ex = Executor(sct, robot, arbiter, world_state=WorldState.initial(world), log=log,
                      config=config, recovery=recovery, motion=motion)
        result = ex.run()
        robot.hold()
        sim.step(settle_s)  # let the physics settle (a released door swings open)
        final = result.world_state
        assert final is not None  # the executor always reports the state it ended in
        physics = facts_from_truth(sim, frozenset(final.facts))
        decided = checked_predicates(sim)
        checked = {a for a in final.facts if a.predicate in decided}
        agrees = {a for a in physics if a.predicate in decided} == checked
        log.write("physics", sim.time_s, ex.tick, facts=sorted(str(a) for a in physics),
                  agrees=agrees)
    finally:
        arbiter.close()
        log.close()
        if perception is not None:
            perception.close()
    seen = ({"fitted": perception.fitted, "never_seen": perception.pending}
            if perception is not None else None)
    return RunReport(result, [str(s) for s in sct.plan], sorted(str(a) for a in physics),
                     agrees, len(log.events), seen, ex.traceback)


class _NoPlan(Exception):
    pass


def _check_schedule(schedule: tuple[Any, ...], n_states: int) -> None:
    """``--auto-states`` names states of the planned SCT (0 .. n-1)."""
    from costeer.errors import InputError

    for entry in schedule:
        if entry.first < 0 or entry.last >= n_states:
            raise InputError(f"--auto-states {entry.first}-{entry.last}: the SCT has "
                             f"{n_states} states (0-{n_states - 1})")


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
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def command(world_path: str | None, cats_dir: str | None, goal: str | None, autonomy: str,
            seed: int, randomize_seed: int | None, device: str, auto_states: str | None,
            log_path: str | None, rate_hz: float, no_recover: bool, cartesian: bool,
            perceive: bool, max_time_s: float, png_path: str | None, approve: bool,
            as_json: bool) -> int:
    """Plan, generate the SCT and execute it in the MuJoCo kitchen.

    Exit codes: 0 success, 2 bad input, 3 no plan, 4 planner failure, 5 execution fault
    (the robot was stopped; the log is kept), 1 a bug (the robot was stopped; please report
    it), 130/143 stopped by SIGINT/SIGTERM (the robot held, the log closed).
    """
    from costeer.errors import ExecutionError, InternalError, Interrupted
    from costeer.execution import parse_schedule
    from costeer.pipeline import load_inputs, parse_goal
    from costeer.resources import default_cats, default_world

    world, library, warnings = load_inputs(world_path or default_world(),
                                           cats_dir or default_cats())
    for w in warnings:
        click.echo(f"costeer: warning: {w}", err=True)
    if randomize_seed is not None:
        from costeer.sim import randomize_world

        world = randomize_world(world, randomize_seed)
    parsed = parse_goal(goal, world, library) if goal else None
    if auto_states:
        parse_schedule(auto_states)  # its syntax, before planning
    from costeer.cli.run_humanoid import humanoid_robot_of

    if humanoid_robot_of(world) is not None:
        return _run_humanoid(world, library, parsed, autonomy, seed, log_path, auto_states,
                             max_time_s, approve, as_json, png_path)
    try:
        report = execute_task(world, library, parsed, autonomy=autonomy, seed=seed,
                              log_path=log_path, device=device, auto_states=auto_states,
                              recover=not no_recover, rate_hz=rate_hz, max_time_s=max_time_s,
                              plan_motions=not cartesian, perceive=perceive)
    except _NoPlan as exc:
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


def _run_humanoid(world: Any, library: Any, goal: Any, autonomy: str, seed: int,
                  log_path: str | None, auto_states: str | None, max_time_s: float,
                  approve: bool, as_json: bool, png_path: str | None) -> int:
    """``costeer run`` with a humanoid (:mod:`costeer.cli.run_humanoid`)."""
    from costeer.cli.run_humanoid import execute_humanoid_task, prompt_approve
    from costeer.errors import ExecutionError

    try:
        report = execute_humanoid_task(world, library, goal, autonomy=autonomy, seed=seed,
                                       log_path=log_path, auto_states=auto_states,
                                       approve=prompt_approve if approve else None,
                                       max_time_s=max_time_s, picture=png_path)
    except _NoPlan as exc:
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
