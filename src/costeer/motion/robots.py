"""Drake models of costeer's robots, from the shared prepared description.

``costeer.robot.description.prepare(name)`` writes one URDF that both engines load: MuJoCo's
model is compiled from the same links. Here the wheelchair root link is welded to the world
at the robot instance's pose, the fingers are held at their open positions (the arm solvers
move the arm joints only), the nominal posture is the description's ``home`` and the
description's collision exclusions are applied.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from costeer.geometry import Pose

if TYPE_CHECKING:
    from costeer.motion.model import KinematicModel, Obstacle

__all__ = ["load_prepared"]


def load_prepared(cls: type[KinematicModel], robot: str, T_world_robot: Pose | None,
                  obstacles: Sequence[Obstacle], planar_base: bool) -> KinematicModel:
    """A :class:`~costeer.motion.model.KinematicModel` of a prepared robot model."""
    from costeer.robot.description import prepare

    d = prepare(robot)
    fixed = dict(zip(d.finger_joints, d.finger_open, strict=True))
    home = dict(zip(d.arm_joints, d.home, strict=True))
    model = cls.from_urdf(d.urdf_path, root_link=d.base_link, T_world_root=T_world_robot,
                          planar_base=planar_base, obstacles=obstacles,
                          fixed_positions=fixed, nominal=home,
                          excluded_link_pairs=d.collision_exclusions, name=robot)
    model.description = d
    return model
