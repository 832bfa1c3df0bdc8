"""A run with a humanoid: plan with Fast Downward, generate the SCT, execute it with the
humanoid in MuJoCo (:mod:`costeer.humanoid.task`), as ``costeer run`` does for a world whose
robot is a humanoid.

Autonomy levels (``RunSetup.autonomy``): ``auto`` (supervised: every walk's footsteps are
planned to the stance, logged, approved, walked; ``costeer run --approve`` asks the operator
on the terminal, headless runs approve automatically), ``shared`` (the simulated joystick
user steers the walking goal of every ``walk_to`` state, the footsteps replanned as it
moves), ``mixed`` (the person steers the states of the schedule's user part: by default each
CAT's first block, i.e. the walk).
Reach states are whole-body motions the robot plans and executes at every level. Of the
:class:`~costeer.run.RunSetup`, the autonomy, schedule, seed and time limit apply (the
device, tick rate, recovery, planned motions and perception are the arms').
:func:`run_humanoid_task` is the composition the benchmark uses too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from costeer.cat import CatLibrary
    from costeer.humanoid.task import Approver
    from costeer.run.setup import RunSetup
    from costeer.world import Formula, World

__all__ = ["HumanoidRunReport", "humanoid_robot_of", "run_humanoid_task"]


@dataclass
class HumanoidRunReport:
    """What a humanoid run produced: the result, the plan, the physics check."""

    result: Any
    plan: list[str]
    physics_facts: list[str]
    physics_agrees: bool
    log_events: int

    def to_dict(self) -> dict[str, Any]:
        return {**self.result.to_dict(), "plan": self.plan, "physics_facts": self.physics_facts,
                "physics_agrees": self.physics_agrees, "robot": "humanoid"}


def humanoid_robot_of(world: World) -> tuple[str, Any] | None:
    """The (instance, HumanoidSpec) of a world's humanoid, or None when its robot is an arm."""
    from costeer.robot.humanoid_spec import HumanoidSpec
    from costeer.robot.models import world_robot_specs

    for name, spec in world_robot_specs(world).items():
        if isinstance(spec, HumanoidSpec):
            return name, spec
    return None


def run_humanoid_task(setup: RunSetup, world: World, library: CatLibrary,
                      goal: Formula | None = None, *, log_path: str | None = None,
                      approve: Approver | None = None, picture: str | None = None
                      ) -> HumanoidRunReport:
    """Plan ``goal`` in ``world``, execute the SCT with the humanoid in a fresh simulation as
    ``setup`` says (raise :class:`~costeer.run.NoPlan` without a plan); ``approve`` decides
    supervised walks (default: :func:`~costeer.humanoid.task.auto_approve`); with
    ``picture``, draw the robot at the end into that PNG."""
    from costeer.errors import InputError
    from costeer.execution import EventLog
    from costeer.humanoid.robot import HumanoidRobot
    from costeer.humanoid.steer import SimulatedJoystick
    from costeer.humanoid.task import auto_approve, execute_humanoid_sct, physics_facts
    from costeer.humanoid.world_terrain import terrain_of_world
    from costeer.pipeline import plan_task
    from costeer.run.task import NoPlan

    found = humanoid_robot_of(world)
    assert found is not None
    name, spec = found
    pose = world.instance(name).pose
    if pose is not None and pose.distance_to(type(pose).identity())[0] > 1e-9:
        raise InputError(f"instances.{name}.pose: the humanoid starts at the world origin "
                         "facing +X; place the objects around it instead")
    task = plan_task(world, library, goal)
    if not task.found or task.sct is None:
        raise NoPlan(f"no plan for {task.result.goal}: {task.result.reason}")
    sct = task.sct
    steered: frozenset[int] = frozenset()
    if setup.autonomy == "shared":
        steered = frozenset(range(len(sct.states)))
    elif setup.autonomy == "mixed":
        auto = {i for e in setup.schedule_for(sct) for i in range(e.first, e.last + 1)}
        steered = frozenset(i for i in range(len(sct.states)) if i not in auto)
    robot = HumanoidRobot(terrain_of_world(world), spec)
    log = EventLog(log_path)
    try:
        log.write("plan", robot.time_s, plan=[str(s) for s in sct.plan],
                  autonomy=setup.autonomy)
        result = execute_humanoid_sct(sct, robot, log, steered=steered,
                                      approve=approve or auto_approve,
                                      joystick=SimulatedJoystick(setup.seed),
                                      max_time_s=setup.max_time_s or float("inf"))
        physics, agrees = physics_facts(sct, robot)
        log.write("physics", robot.time_s, facts=physics, agrees=agrees)
        if picture is not None:
            from costeer.humanoid.render import render_walk

            render_walk(robot.walker.model, robot.walker.data, picture)
    finally:
        log.close()
    return HumanoidRunReport(result, [str(s) for s in sct.plan], physics, agrees,
                             len(log.events))
