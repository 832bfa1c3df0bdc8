"""Obstacles for the motion engine, taken from the simulated scene of a world.

The MuJoCo scene (``costeer.sim.build_scene``) already turns every object class into
collision geometry; rather than describing the kitchen a second time, the static part of it
(bodies welded to the world: table, microwave housing) becomes Drake primitives. Moving
parts (a door on its hinge, a mug on its free joint) and the robots are left out of the
obstacles of a whole-SCT check: a door moves during the plan. Free objects (a mug) are
returned separately by :func:`scene_shapes`, so that a held object can be attached to the
hand that carries it (:mod:`costeer.motion.attached`). During execution,
:func:`live_shapes` reads every shape where it is at that moment, doors included, for the
motion planned at the entry of a state (:mod:`costeer.motion.online`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.model import Obstacle

__all__ = ["SceneShapes", "instance_of_obstacle", "live_shapes", "obstacles_from_world",
           "robot_prefixes", "scene_shapes", "shapes_in"]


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
    data = mujoco.MjData(scene.model)
    mujoco.mj_kinematics(scene.model, data)
    shapes = shapes_in(scene.model, data, robot_prefixes(scene), set(world.instances))
    return shapes.static, dict(shapes.free)


def live_shapes(sim: Any) -> SceneShapes:
    """The shapes of a running simulation (``costeer.sim.Simulation``) where they are now."""
    return shapes_in(sim.model, sim.data, robot_prefixes(sim.scene), set(sim.scene.world.instances))


def robot_prefixes(scene: Any) -> set[str]:
    """Name prefixes of the robots' MuJoCo elements in a built scene."""
    return {r.prefix for r in scene.robots.values()}


@dataclass(frozen=True)
class SceneShapes:
    """The collision shapes of a MuJoCo scene at one instant, by how they can move."""

    static: list[Obstacle]
    """Bodies welded to the world (table, microwave housing)."""
    moving: Mapping[str, list[Obstacle]]
    """Parts on a hinge or slide (a door, a button), by instance, at their current pose."""
    free: Mapping[str, list[Obstacle]]
    """Loose objects (a mug), by instance, at their current pose."""


def shapes_in(model: Any, data: Any, robots: set[str], instances: set[str]) -> SceneShapes:
    """The non-robot collision primitives of MuJoCo ``model`` at the kinematics of ``data``."""
    import mujoco

    static: list[Obstacle] = []
    moving: dict[str, list[Obstacle]] = {}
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
        shape = _obstacle(model, data, g, kind, inst)
        if int(model.body_weldid[body]) == 0:
            static.append(shape)
        elif _is_free(model, int(model.body_rootid[body])):
            free.setdefault(inst, []).append(shape)
        else:
            moving.setdefault(inst, []).append(shape)
    for inst, shapes in _swept(model, data, robots, instances, kinds).items():
        moving.setdefault(inst, []).extend(shapes)
    return SceneShapes(static, MappingProxyType(moving), MappingProxyType(free))


_MOVING_RAD_S = 0.02
"""A hinge or slide faster than this [rad/s or m/s] is still moving (a door swinging open)."""
_SWEEP_STEP = 0.15
"""Spacing of the copies of a moving part along the rest of its travel [rad or m]."""


def _swept(model: Any, data: Any, robots: set[str], instances: set[str],
           kinds: Mapping[int, str]) -> dict[str, list[Obstacle]]:
    """Copies of still-moving parts along their travel to the joint limit they move towards.

    A door released a moment ago is still swinging; a motion planned around where it is now
    would meet it where it stops. The part is therefore an obstacle everywhere between.
    """
    import mujoco

    out: dict[str, list[Obstacle]] = {}
    scratch = None
    for j in range(model.njnt):
        if int(model.jnt_type[j]) not in (int(mujoco.mjtJoint.mjJNT_HINGE),
                                          int(mujoco.mjtJoint.mjJNT_SLIDE)):
            continue
        body = int(model.jnt_bodyid[j])
        if any(model.body(body).name.startswith(p) for p in robots) or not model.jnt_limited[j]:
            continue
        qadr, dadr = int(model.jnt_qposadr[j]), int(model.jnt_dofadr[j])
        v = float(data.qvel[dadr])
        scale = 1.0 if int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_HINGE) else 0.05
        if abs(v) < _MOVING_RAD_S * scale:
            continue
        q_now = float(data.qpos[qadr])
        end = float(model.jnt_range[j][1] if v > 0 else model.jnt_range[j][0])
        count = max(2, int(np.ceil(abs(end - q_now) / (_SWEEP_STEP * scale))) + 1)
        if scratch is None:
            scratch = mujoco.MjData(model)
        scratch.qpos[:] = data.qpos
        inst = _instance(model, body, instances)
        for k, q in enumerate(np.linspace(q_now, end, count)[1:], start=1):
            scratch.qpos[qadr] = q
            mujoco.mj_kinematics(model, scratch)
            for g in range(model.ngeom):
                gb = int(model.geom_bodyid[g])
                kind = kinds.get(int(model.geom_type[g]))
                if (kind is None or inst is None or not _descends(model, gb, body)
                        or not (model.geom_contype[g] or model.geom_conaffinity[g])):
                    continue
                out.setdefault(inst, []).append(_obstacle(model, scratch, g, kind, inst, f"~{k}"))
    return out


def _obstacle(model: Any, data: Any, g: int, kind: str, instance: str, suffix: str = ""
              ) -> Obstacle:
    """MuJoCo geom ``g`` where ``data`` has it, as an obstacle named ``instance/geom``."""
    s = model.geom_size[g]
    size = {"box": tuple(2.0 * s), "cylinder": (s[0], 2.0 * s[1]), "sphere": (s[0],)}[kind]
    pose = Pose(np.array(data.geom_xmat[g]).reshape(3, 3), np.array(data.geom_xpos[g]))
    name = f"{instance}/{model.geom(g).name or f'geom{g}'}{suffix}"
    return Obstacle(name, kind, tuple(float(v) for v in size), pose)


def _descends(model: Any, body: int, ancestor: int) -> bool:
    while body > 0:
        if body == ancestor:
            return True
        body = int(model.body_parentid[body])
    return False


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
