"""The kinematic model a robot's controller solves IK on: the robot alone, where it stands.

Same prepared MJCF and the same names as in the scene (``<instance>/...``), plus a site for
each world-file frame fixed to one of its links, so the controller can command those frames
(e.g. ``lab_microwave/open/edan_arm/fingertip``). Objects are left out and finger joints are
welded: the IK moves only the arm's joints.
"""

from __future__ import annotations

from typing import Any

from costeer.sim.compile import pose_of
from costeer.sim.scene import Scene

__all__ = ["build_ik_model", "self_collision_pairs"]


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
    pos, quat = pose_of(scene.world.instances[robot].pose)
    frame = spec.worldbody.add_frame(pos=pos, quat=quat)
    spec.attach(child, prefix=scene_robot.prefix, frame=frame)
    for info in scene.frames.values():
        if info.robot == robot and info.site is not None:
            spec.body(info.body).add_site(name=info.site,
                                          pos=info.offset.translation_m.tolist(),
                                          quat=info.offset.quat_wxyz.tolist())
    return spec.compile()


def self_collision_pairs(model: Any) -> tuple[tuple[str, str], ...]:
    """Geom pairs of ``model`` that the physics would let collide: the controller avoids them.

    The same rules as MuJoCo's contact filter: both geoms collide (contype/conaffinity),
    on bodies that are not welded together and not parent and child, and not excluded by
    the model's self-collision exclusions (``costeer.robot.self_collision``).
    """
    excluded = {int(s) for s in model.exclude_signature}
    geoms = [g for g in range(model.ngeom)
             if (model.geom_contype[g] & model.geom_conaffinity[g])]
    out = []
    for i, a in enumerate(geoms):
        for b in geoms[i + 1:]:
            wa, wb = (int(model.body_weldid[model.geom_bodyid[g]]) for g in (a, b))
            if wa == wb or model.body_parentid[wa] == wb or model.body_parentid[wb] == wa:
                continue
            lo, hi = sorted((int(model.geom_bodyid[a]), int(model.geom_bodyid[b])))
            if (lo << 16) + hi in excluded:
                continue
            out.append((model.geom(a).name, model.geom(b).name))
    return tuple(out)
