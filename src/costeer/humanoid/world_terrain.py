"""The humanoid's terrain from a world file: furniture as obstacles, the floor before it.

A humanoid world (``library/kitchen/humanoid/demo1.yaml``) places objects from templates;
:func:`terrain_of_world` turns them into the :class:`~costeer.humanoid.terrain.Terrain` the
footstep planner and the MuJoCo scene share. Every box of a fixed object (a table's top and
legs) becomes an :class:`Obstacle` (its world-aligned bounding box); a loose object (a mug)
becomes a :class:`Prop`, drawn but not touched. The floor the feet may stand on is one patch
ending 5 cm before the nearest obstacle along the world's +X: the robot walks towards the
furniture, never under it. Furniture beside or behind the robot's path would need more
patches (convex pieces of the free floor); the kitchen has none.
"""

from __future__ import annotations

import numpy as np

from costeer.geometry import Pose
from costeer.humanoid.terrain import Obstacle, Patch, Prop, Terrain
from costeer.world import World

__all__ = ["FLOOR_MARGIN_M", "terrain_of_world"]

FLOOR_MARGIN_M = 0.05
"""Gap between the walkable floor and the nearest obstacle [m]."""


def terrain_of_world(world: World) -> Terrain:
    """The terrain of a world's objects (see the module)."""
    from costeer.objects import object_models

    obstacles: list[Obstacle] = []
    props: list[Prop] = []
    for name, model in object_models(world).items():
        inst = world.instance(name)
        T_world_obj = inst.pose or Pose.identity()
        link_pose = {model.links[0].name: Pose.identity()}
        for link in model.links:
            if link.parent is not None:
                link_pose[link.name] = link_pose[link.parent] @ link.placement.pose(model.frames)
            T_world_link = T_world_obj @ link_pose[link.name]
            for shape in link.shapes:
                T = T_world_link @ shape.placement.pose(model.frames)
                size = [float(v) for v in shape.size_m]
                if model.is_free:
                    if shape.kind in ("cylinder", "box"):
                        half = [size[0], size[1] / 2] if shape.kind == "cylinder" \
                            else [v / 2 for v in size]
                        props.append(Prop(f"{name}_{shape.name}", _xyz(T), shape.kind,
                                          tuple(half), shape.rgba))
                    continue
                if shape.kind != "box" or shape.role != "solid":
                    continue
                corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1)
                                    for sz in (-1, 1)]) * np.asarray(size) / 2
                world_corners = np.array([T.transform_point(c) for c in corners])
                lo, hi = world_corners.min(axis=0), world_corners.max(axis=0)
                obstacles.append(Obstacle(f"{name}_{shape.name}", _tuple((lo + hi) / 2),
                                          _tuple(hi - lo)))
    front = min((o.centre_m[0] - o.size_m[0] / 2 for o in obstacles), default=5.0 + FLOOR_MARGIN_M)
    floor = Patch("floor", ((-2.0, -2.5), (front - FLOOR_MARGIN_M, -2.5),
                            (front - FLOOR_MARGIN_M, 2.5), (-2.0, 2.5)), 0.0)
    return Terrain(world.source, (floor,), tuple(obstacles), tuple(props))


def _xyz(T: Pose) -> tuple[float, float, float]:
    return _tuple(T.translation_m)


def _tuple(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))
