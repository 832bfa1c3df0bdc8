"""The executor of one run in a simulation, composed from a :class:`~costeer.run.RunSetup`.

One function builds what every application needs around the executor: the arbiter (the
person's source, the Automaton, the schedule), the robot's workspace limit placed where the
world puts the robot, the executor's configuration, the recovery (facts read back from the
simulation's ground truth, replanning on the robot's belief) and the online motion planner.
The applications differ only in what they pass: the robot the executor drives (the
simulation's, or the station's stop relay, the robot side's guard, perception's belief),
the person's source, the event log, and the lock other threads take to read the simulation.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from contextlib import AbstractContextManager, nullcontext
from typing import TYPE_CHECKING

from costeer.execution import (
    Arbiter,
    Automaton,
    CallbackRecovery,
    CommandSource,
    EventLog,
    Executor,
    SafetyLimits,
)
from costeer.world import Atom, World, WorldState

if TYPE_CHECKING:
    from costeer.cat import CatLibrary
    from costeer.motion.online import MotionPlanner, OnlinePlanner
    from costeer.robot.interface import Robot
    from costeer.run.setup import RunSetup
    from costeer.sct import SCT
    from costeer.sim import Simulation
    from costeer.symbolic import GroundedAction

__all__ = ["build_executor", "motion_planner", "safety_limits", "sim_estimate", "sim_recovery"]


def build_executor(setup: RunSetup, sct: SCT, world: World, sim: Simulation, *,
                   library: CatLibrary | None = None, robot: Robot | None = None,
                   user: CommandSource | None = None, log: EventLog | None = None,
                   world_state: WorldState | None = None,
                   belief: Callable[[], World] | None = None,
                   motion: MotionPlanner | None = None,
                   lock: AbstractContextManager[object] | None = None) -> Executor:
    """The executor that runs ``sct`` in ``sim`` as ``setup`` says.

    ``library``: the CATs replanning uses (needed with ``setup.recover``);
    ``robot``: what the executor commands (default: the simulation's robot of the SCT's first
    state); ``user``: the person's source for shared and mixed autonomy; ``log``: default an
    in-memory log; ``world_state``: the symbolic state it starts from (default the world's
    initial state); ``belief``: the world replanning uses, read at each replan (default
    ``world``; perception and affordance corrections change it); ``motion``: a planner to
    reuse (default: a new one when ``setup.plan_motions``); ``lock``: held around every read
    of ``sim`` by the recovery and the planner.
    """
    if robot is None:
        robot = sim.robot(sct.states[0].robot if sct.states else None)
    arbiter = Arbiter(user, Automaton(), initial=setup.initial_source,
                      schedule=setup.schedule_for(sct))
    if motion is None and setup.plan_motions:
        motion = motion_planner(world, sim, lock)
    recovery = None
    if setup.recover:
        if library is None:
            raise ValueError("recovery replans: build_executor needs the CAT library")
        recovery = sim_recovery(sim, belief or (lambda: world), library, sct, lock,
                                planned_on=world)
    return Executor(sct, robot, arbiter, world_state=world_state or WorldState.initial(world),
                    log=log or EventLog(),
                    config=setup.config(safety_limits(world, sim, robot.info.instance)),
                    recovery=recovery, motion=motion, estimate=sim_estimate(sim, lock))


def safety_limits(world: World, sim: Simulation, instance: str) -> SafetyLimits:
    """The defaults with robot ``instance``'s workspace box, placed where ``world`` puts it."""
    spec = sim.robot(instance).description.spec
    return SafetyLimits.for_robot(spec, world.instance(instance).pose)


def motion_planner(world: World, sim: Simulation,
                   lock: AbstractContextManager[object] | None = None) -> OnlinePlanner:
    """Point-to-point motions planned from the simulation's scene as it is at each request.

    Building it loads the robots' Drake models (about a second): the station keeps one for
    every run, since the robots and the static scene do not change."""
    from costeer.motion.online import OnlinePlanner

    return OnlinePlanner.for_simulation(world, sim, lock)


def sim_estimate(sim: Simulation, lock: AbstractContextManager[object] | None = None
                 ) -> Callable[[WorldState], frozenset[Atom]]:
    """The facts that hold in ``sim`` now (its ground truth: the templates' fact rules on the
    measured joints), the believed ones of predicates it does not decide kept: what the
    recovery and the executor's check of a press read (also without recovery)."""
    from costeer.sim.facts import facts_from_truth

    def estimate(believed: WorldState) -> frozenset[Atom]:
        with lock if lock is not None else nullcontext():
            return facts_from_truth(sim, believed.facts)

    return estimate


def sim_recovery(sim: Simulation, belief: Callable[[], World], library: CatLibrary, sct: SCT,
                 lock: AbstractContextManager[object] | None = None,
                 planned_on: World | None = None) -> CallbackRecovery:
    """A failed state (timeout, slip): read the facts from the simulation's ground truth and
    replan to ``sct``'s goal on the world ``belief()`` returns then, from the arms as
    measured (the grasp screens judge the new plan's motions from there). The recovery says
    when ``belief()`` has changed since the running plan was made (``planned_on``, the world
    ``sct`` was planned on; then each replan's; an object fitted since): a motion that failed
    on the old belief is then not held against its grounding."""
    from costeer.pipeline import plan_task

    estimate = sim_estimate(sim, lock)
    current = [planned_on]  # the world the running plan was made on (None: not known)

    def measured() -> dict[str, dict[str, float]]:
        with lock if lock is not None else nullcontext():
            out = {}
            for name, robot in sim.robots.items():
                snap = robot.state(())
                out[name] = {**dict(zip(snap.joint_names, map(float, snap.q), strict=True)),
                             **dict(zip(robot.info.finger_joints, map(float, snap.fingers),
                                        strict=False))}
            return out

    def replan(state: WorldState, exclude: Sequence[GroundedAction] = ()) -> SCT | None:
        world = current[0] = belief()
        # the objects where the belief has them now (a fit since the plan): the new SCT's
        # frames, and the screens that judge them, as execution resolves them
        poses = {n: i.pose for n, i in world.instances.items() if i.pose is not None}
        return plan_task(world, library, sct.goal, WorldState(state.facts, poses),
                         exclude=exclude, q_start=measured()).sct

    def changed() -> bool:
        return current[0] is not None and _poses_differ(current[0], belief())

    return CallbackRecovery(estimate, replan, changed)


_SAME_M = 1e-6
_SAME_RAD = 1e-6


def _poses_differ(a: World, b: World) -> bool:
    """Whether an instance stands elsewhere (or has other properties) in ``b`` than in ``a``."""
    if a is b:
        return False
    for name, inst in b.instances.items():
        old = a.instances.get(name)
        if old is None or old.properties != inst.properties:
            return True
        if (old.pose is None) != (inst.pose is None):
            return True
        if old.pose is not None and inst.pose is not None:
            d_m, d_rad = old.pose.distance_to(inst.pose)
            if d_m > _SAME_M or d_rad > _SAME_RAD:
                return True
    return False
