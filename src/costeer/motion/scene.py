"""Obstacles for the motion engine, taken from the simulated scene of a world.

The MuJoCo scene (``costeer.sim.build_scene``) already turns every object class into
collision geometry; rather than describing the kitchen a second time, the static part of it
(bodies welded to the world: table, microwave housing) becomes Drake primitives. Moving
parts (a door on its hinge, a mug on its free joint) and the robots are left out of the
obstacles: a door moves during the plan. Free objects (a mug) are returned separately by
:func:`scene_shapes`, so that a held object can be attached to the hand that carries it
(:mod:`costeer.motion.attached`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.model import Obstacle

__all__ = ["instance_of_obstacle", "obstacles_from_world", "scene_shapes"]


def _instance(model: Any, body: int, instances: set[str]) -> str | None:
    while body > 0:
        name = model.body(body).name
        if name in instances:
            return name
        body = int(model.body_parentid[body])
    return None


def obstacles_from_world(world: Any) -> list[Obstacle]:
    """Static collision geometry of a world's objects as obstacles named ``instance/geom``."""
    return scene_shapes(world)[0]


def scene_shapes(world: Any) -> tuple[list[Obstacle], dict[str, list[Obstacle]]]:
    """(static obstacles, shapes of each free object by instance), at the initial poses."""
    import mujoco

    from costeer.sim.scene import build_scene

    scene = build_scene(world)
    model = scene.model
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    robots = {r.prefix for r in scene.robots.values()}
    instances = set(world.instances)
    static: list[Obstacle] = []
    free: dict[str, list[Obstacle]] = {}
    kinds = {int(mujoco.mjtGeom.mjGEOM_BOX): "box", int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
             int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere"}
    for g in range(model.ngeom):
        body = int(model.geom_bodyid[g])
        if body == 0 or not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue  # the floor plane, or visual only
        if any(model.body(body).name.startswith(p) for p in robots):
            continue
        kind = kinds.get(int(model.geom_type[g]))
        inst = _instance(model, body, instances)
        if kind is None or inst is None:
            continue
        welded = int(model.body_weldid[body]) == 0
        root = int(model.body_rootid[body])
        if not welded and not _is_free(model, root):
            continue  # a part on a hinge or slide (a door): it moves during the plan
        s = model.geom_size[g]
        size = {"box": tuple(2.0 * s), "cylinder": (s[0], 2.0 * s[1]), "sphere": (s[0],)}[kind]
        pose = Pose(np.array(data.geom_xmat[g]).reshape(3, 3), np.array(data.geom_xpos[g]))
        name = model.geom(g).name or f"geom{g}"
        shape = Obstacle(f"{inst}/{name}", kind, tuple(float(v) for v in size), pose)
        if welded:
            static.append(shape)
        else:
            free.setdefault(inst, []).append(shape)
    return static, free


def _is_free(model: Any, root: int) -> bool:
    """True when the body tree rooted at ``root`` hangs on a free joint (a loose object)."""
    import mujoco

    first = int(model.body_jntadr[root])
    return first >= 0 and int(model.jnt_type[first]) == int(mujoco.mjtJoint.mjJNT_FREE)


def instance_of_obstacle(label: str) -> str | None:
    """The instance of a geometry label ``world:<instance>/<geom>`` (None for robot parts)."""
    if not label.startswith("world:"):
        return None
    return label[len("world:"):].split("/", 1)[0]
