"""Obstacles for the motion engine, taken from the simulated scene of a world.

The MuJoCo scene (``costeer.sim.build_scene``) already turns every object class into
collision geometry; rather than describing the kitchen a second time, the static part of it
(bodies welded to the world: table, microwave housing) becomes Drake primitives. Moving
parts (a door on its hinge, a mug on its free joint) and the robots are left out: a mug is
carried, a door moves during the plan.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.model import Obstacle

__all__ = ["instance_of_obstacle", "obstacles_from_world"]


def _instance(model: Any, body: int, instances: set[str]) -> str | None:
    while body > 0:
        name = model.body(body).name
        if name in instances:
            return name
        body = int(model.body_parentid[body])
    return None


def obstacles_from_world(world: Any) -> list[Obstacle]:
    """Static collision geometry of a world's objects as obstacles named ``instance/geom``."""
    import mujoco

    from costeer.sim.scene import build_scene

    scene = build_scene(world)
    model = scene.model
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    robots = {r.prefix for r in scene.robots.values()}
    instances = set(world.instances)
    out = []
    kinds = {int(mujoco.mjtGeom.mjGEOM_BOX): "box", int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
             int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere"}
    for g in range(model.ngeom):
        body = int(model.geom_bodyid[g])
        if body == 0 or int(model.body_weldid[body]) != 0:
            continue  # the floor plane, or a part that moves
        if not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue  # visual only
        if any(model.body(body).name.startswith(p) for p in robots):
            continue
        kind = kinds.get(int(model.geom_type[g]))
        inst = _instance(model, body, instances)
        if kind is None or inst is None:
            continue
        s = model.geom_size[g]
        size = {"box": tuple(2.0 * s), "cylinder": (s[0], 2.0 * s[1]), "sphere": (s[0],)}[kind]
        pose = Pose(np.array(data.geom_xmat[g]).reshape(3, 3), np.array(data.geom_xpos[g]))
        name = model.geom(g).name or f"geom{g}"
        out.append(Obstacle(f"{inst}/{name}", kind, tuple(float(v) for v in size), pose))
    return out


def instance_of_obstacle(label: str) -> str | None:
    """The instance of a geometry label ``world:<instance>/<geom>`` (None for robot parts)."""
    if not label.startswith("world:"):
        return None
    return label[len("world:"):].split("/", 1)[0]
