"""A whole run in the simulator: plan the goal, execute the SCT, check the physics.

:func:`run_task` is what ``costeer run`` and the benchmarks execute: it builds the
simulation of the world (or of ``sim_world``, the world as it really is when the robot's
model is wrong), optionally perceives the objects first, plans, runs the executor of
:func:`~costeer.run.build_executor`, lets the physics settle and compares the facts the
executor believes with the simulation's ground truth.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from costeer.execution import CommandSource, EventLog, ExecutionResult
from costeer.world import Formula, World

if TYPE_CHECKING:
    from costeer.cat import CatLibrary
    from costeer.motion.feasibility import RepairReport
    from costeer.perception.perceive import Perception
    from costeer.robot.interface import Robot
    from costeer.run.setup import RunSetup
    from costeer.sct import SCT
    from costeer.sim import Simulation

__all__ = ["NoPlan", "RunReport", "run_task"]


class NoPlan(Exception):
    """The goal has no plan from the world's initial state (``costeer run`` exits 3)."""


@dataclass
class RunReport:
    """What a run produced: the execution result, the plan and the physics check."""

    result: ExecutionResult
    plan: list[str]
    """The grounded CATs of the first plan."""
    physics_facts: list[str] = field(default_factory=list)
    """The facts the simulation's ground truth says after the run."""
    physics_agrees: bool | None = None
    """Whether those agree with the executor's final facts (on the predicates the
    simulation decides)."""
    log_events: int = 0
    perception: dict[str, Any] | None = None
    """With ``perceive``: the fit errors per object and those never seen."""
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


def run_task(setup: RunSetup, world: World, library: CatLibrary,
             goal: Formula | None = None, *, log_path: str | None = None,
             sim_world: World | None = None, checked: RepairReport | None = None
             ) -> RunReport:
    """Plan ``goal`` (default: the world's) in ``world``, execute the SCT in a fresh
    simulation as ``setup`` says, and check the physics; raise :class:`NoPlan` without a plan.

    With ``setup.perceive`` the simulation stands where ``world`` says, costeer gets
    perturbed priors and plans and executes on what it fits. ``sim_world`` is the world the
    simulator builds when it differs from the one the robot believes (model error: the same
    poses, other spring forces); default ``world``. ``checked``: what ``plan --check``
    accepted for this world and goal (:func:`costeer.motion.feasibility.check_and_repair`):
    its plan is executed, and its point-to-point motions where the arm is where the check
    had it (:mod:`costeer.motion.checked_motions`), so execution does what the check found.
    """
    from costeer.execution import KeyboardSource, SimulatedUser
    from costeer.run.compose import build_executor
    from costeer.sim import Simulation, build_scene
    from costeer.sim.facts import checked_predicates, facts_from_truth
    from costeer.world import WorldState

    def simulation() -> Simulation:
        return Simulation(build_scene(world if sim_world is None else sim_world),
                          control_rate_hz=setup.control_rate_hz)

    sim: Simulation | None = None
    perception: Perception | None = None
    robot: Robot | None = None
    if setup.perceive:
        sim = simulation()
        perception = _perceive(setup, sim, world, library, goal)
        robot = perception.robot
        world = perception.world
    if checked is not None and checked.task is not None and checked.task.sct is not None \
            and not setup.perceive:
        sct = checked.task.sct
    else:
        sct, checked = _plan(world, library, goal), None
    setup.schedule_for(sct)  # a schedule outside the SCT is bad input, before anything runs
    if sim is None:
        sim = simulation()
    user: CommandSource | None = None
    if setup.needs_person:
        user = (KeyboardSource() if setup.device == "keyboard"
                else SimulatedUser(setup.seed, setup.user_model))
    log = EventLog(log_path)
    belief = (lambda: perception.world) if perception is not None else None
    try:
        motion = None
        runs: list[Any] = []  # the executor, once built: does it still run the checked SCT?
        if checked is not None and setup.plan_motions:
            motion = _checked_motions(checked, world, sim,
                                      lambda: bool(runs) and runs[0].sct is sct)
        ex = build_executor(setup, sct, world, sim, library=library, robot=robot, user=user,
                            log=log, world_state=WorldState.initial(world), belief=belief,
                            motion=motion)
        runs.append(ex)
        result = ex.run()
        ex.robot.hold()
        sim.step(setup.settle_s)  # let the physics settle (a released door swings open)
        final = result.world_state
        assert final is not None  # the executor always reports the state it ended in
        physics = facts_from_truth(sim, frozenset(final.facts))
        decided = checked_predicates(sim)
        believed = {a for a in final.facts if a.predicate in decided}
        agrees = {a for a in physics if a.predicate in decided} == believed
        log.write("physics", sim.time_s, ex.tick, facts=sorted(str(a) for a in physics),
                  agrees=agrees)
    finally:
        if user is not None:
            user.close()  # the arbiter's other source, the Automaton, holds no device
        log.close()
        if perception is not None:
            perception.close()
    seen = ({"fitted": perception.fitted, "never_seen": perception.pending}
            if perception is not None else None)
    return RunReport(result, [str(s) for s in sct.plan], sorted(str(a) for a in physics),
                     agrees, len(log.events), seen, ex.traceback)


def _checked_motions(checked: RepairReport, world: World, sim: Simulation,
                     current: Any) -> Any:
    """The run's planner following the motions of the check's last (accepted) attempt."""
    from costeer.motion.checked_motions import CheckedMotions
    from costeer.run.compose import motion_planner

    inner = motion_planner(world, sim)
    report = checked.attempts[-1].report
    trajectories = report.trajectories if report is not None else {}
    names = {r: tuple(m.position_names) for r, m in inner.models.items()}
    return CheckedMotions(inner, trajectories, names, current=current)


def _plan(world: World, library: CatLibrary, goal: Formula | None) -> SCT:
    from costeer.pipeline import plan_task

    task = plan_task(world, library, goal)
    if not task.found or task.sct is None:
        raise NoPlan(f"no plan for {task.result.goal}: {task.result.reason}")
    return task.sct


def _perceive(setup: RunSetup, sim: Simulation, world: World, library: CatLibrary,
              goal: Formula | None) -> Perception:
    """Perturbed priors, a first plan on them, and the fits of what it needs in view."""
    from costeer.perception.belief import PerceivedRobot
    from costeer.perception.perceive import Perception, perturb_priors

    prior = perturb_priors(world, setup.seed)
    first = _plan(prior, library, goal)
    robot = PerceivedRobot.of_simulation(sim, sim.robot(first.states[0].robot
                                                        if first.states else None))
    perception = Perception(sim, robot, prior, seed=setup.seed)
    perception.need(sorted({a for step in first.plan for a in step.args}))
    perception.look()
    return perception
