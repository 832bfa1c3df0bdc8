"""The kinematic model a robot's controller solves IK on: the robot alone, where it stands.

Same prepared MJCF and the same names as in the scene (``<instance>/...``), plus a site for
each world-file frame fixed to one of its links, so the controller can command those frames
(e.g. ``lab_microwave/open/edan_arm/fingertip``). Objects are left out and finger joints are
welded: the IK moves only the arm's joints.
"""

from __future__ import annotations

from typing import Any

from costeer.sim.objects.base import pose_of
from costeer.sim.scene import Scene

__all__ = ["build_ik_model"]


def build_ik_model(scene: Scene, robot: str) -> Any:
    """A compiled ``mujoco.MjModel`` of robot instance ``robot`` for its controller."""
    import mujoco

    scene_robot = scene.robots[robot]
    spec = mujoco.MjSpec()
    child = mujoco.MjSpec.from_file(str(scene_robot.description.mjcf_path))
    for key in list(child.keys):
        child.delete(key)
    child.nkey = 0
    # Only the arm's joints are IK variables: fingers do not move the hand's frames.
    arm = set(scene_robot.description.arm_joints)
    for joint in list(child.joints):
        if joint.name not in arm:
            child.delete(joint)
    for equality in list(child.equalities):
        child.delete(equality)
    for actuator in list(child.actuators):
        child.delete(actuator)
    for sensor in list(child.sensors):
        child.delete(sensor)
    pos, quat = pose_of(scene.world.instances[robot])
    frame = spec.worldbody.add_frame(pos=pos, quat=quat)
    spec.attach(child, prefix=scene_robot.prefix, frame=frame)
    for info in scene.frames.values():
        if info.robot == robot and info.site is not None:
            spec.body(info.body).add_site(name=info.site,
                                          pos=info.offset.translation_m.tolist(),
                                          quat=info.offset.quat_wxyz.tolist())
    return spec.compile()
