"""``plan --check`` as execution will run it: one function for every caller of the check.

:func:`check_as_executed` checks (and repairs) a world's plan with the settings the executor
of ``costeer run`` has: the arm's workspace box from its robot spec, placed with the robot
(:meth:`costeer.execution.SafetyLimits.for_robot`), or a humanoid's own check. ``costeer
plan --check``, ``costeer run --check`` and ``bench execute --spread wide`` call it, so a
scene one of them accepts is the scene the others accept (the wide benchmark used to check
without the workspace box that execution keeps).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from costeer.cat import CatLibrary
    from costeer.motion.feasibility import FeasibilityReport, RepairReport
    from costeer.sct import SCT
    from costeer.world import Formula, World

__all__ = ["check_as_executed"]


def check_as_executed(world: World, library: CatLibrary, goal: Formula | None = None, *,
                      timeout_s: float = 30.0, collisions: bool = True) -> RepairReport:
    """:func:`~costeer.motion.feasibility.check_and_repair` with execution's settings."""
    from costeer.execution import SafetyLimits
    from costeer.motion.feasibility import check_and_repair
    from costeer.robot.humanoid_spec import HumanoidSpec
    from costeer.robot.models import world_robot_specs

    specs = world_robot_specs(world)
    humanoid = next((s for s in specs.values() if isinstance(s, HumanoidSpec)), None)
    if humanoid is not None:
        from costeer.humanoid.check import check_humanoid_sct

        def check_humanoid(sct: SCT, checked: World) -> FeasibilityReport:
            return check_humanoid_sct(sct, checked, humanoid)

        return check_and_repair(world, library, goal, timeout_s=timeout_s,
                                checker=check_humanoid)
    workspace = None
    if specs:
        name, spec = next(iter(specs.items()))
        assert not isinstance(spec, HumanoidSpec)
        workspace = SafetyLimits.for_robot(spec, world.instance(name).pose).workspace
    return check_and_repair(world, library, goal, timeout_s=timeout_s, collisions=collisions,
                            workspace=workspace)
