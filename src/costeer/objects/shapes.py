"""Template -> collision shapes at given joint positions and object poses (pure numpy).

Forward kinematics over the template's link tree: a hinge turns its link about the joint's
axis by ``q`` [rad], a slide moves it along the axis by ``q`` [m], both in the link's frame
at its placement (as MuJoCo does for a joint at the body origin). The motion engine's scene
is made of these shapes, from the world file or from measured joint positions; the MuJoCo
compiler puts the same geometry in the same place (a test proves it).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from costeer.geometry import Pose
from costeer.geometry.se3 import rotation_exp
from costeer.objects.model import Joint, ObjectModel, Shape

__all__ = ["PlacedShape", "joint_motion", "link_poses", "mesh_box", "moving_links",
           "shape_pose", "shapes_at"]


@dataclass(frozen=True)
class PlacedShape:
    """A collision shape in the world, in the motion engine's size convention."""

    name: str
    """``<instance>/<shape>`` (a copy along a swept joint adds ``~k``)."""
    kind: str
    """``box`` (full extents), ``cylinder``/``capsule`` (radius, length), ``sphere``."""
    size_m: tuple[float, ...]
    T_world_shape: Pose
    instance: str
    link: str


def joint_motion(joint: Joint, q: float) -> Pose:
    """``T_link0_link``: the motion of a hinge or slide at position ``q``."""
    axis = np.asarray(joint.axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    if joint.kind == "hinge":
        return Pose(rotation_exp(axis * q), np.zeros(3))
    if joint.kind == "slide":
        return Pose(np.eye(3), axis * q)
    return Pose.identity()


def link_poses(model: ObjectModel, T_world_object: Pose,
               joints_q: Mapping[str, float] | None = None) -> dict[str, Pose]:
    """``T_world_link`` of every link; joints not in ``joints_q`` are at 0."""
    q = joints_q or {}
    poses: dict[str, Pose] = {}
    for link in model.links:
        if link.parent is None:
            poses[link.name] = T_world_object
            continue
        T = poses[link.parent] @ _placement_pose(model, link.name)
        if link.joint is not None:
            T = T @ joint_motion(link.joint, float(q.get(link.joint.name, 0.0)))
        poses[link.name] = T
    return poses


def _placement_pose(model: ObjectModel, link: str) -> Pose:
    """``T_parent_link`` at joint 0, computed once per resolved model."""
    cache = _PLACEMENTS.get(id(model))
    if cache is None or cache[0] is not model:
        if len(_PLACEMENTS) > 1024:
            _PLACEMENTS.clear()
        cache = (model, {k.name: k.placement.pose(model.frames) for k in model.links})
        _PLACEMENTS[id(model)] = cache
    return cache[1][link]


_PLACEMENTS: dict[int, tuple[ObjectModel, dict[str, Pose]]] = {}


def moving_links(model: ObjectModel) -> set[str]:
    """Links that move relative to the root (a joint between them and it)."""
    out: set[str] = set()
    for link in model.links:
        if link.parent is not None and (link.joint is not None or link.parent in out):
            out.add(link.name)
    return out


@lru_cache(maxsize=4096)
def shape_pose(shape: Shape) -> Pose:
    """``T_link_shape`` (a mesh: the centre of its bounding box)."""
    T = shape.placement.pose()
    if shape.kind == "mesh":
        centre, _size = mesh_box(str(shape.mesh), tuple(float(s) for s in shape.scale))
        T = T @ Pose(np.eye(3), centre)
    return T


def _size(shape: Shape) -> tuple[str, tuple[float, ...]]:
    if shape.kind == "mesh":
        return "box", mesh_box(str(shape.mesh), tuple(float(s) for s in shape.scale))[1]
    return shape.kind, tuple(float(v) for v in shape.size_m)


@lru_cache(maxsize=64)
def mesh_box(path: str, scale: tuple[float, ...]) -> tuple[np.ndarray, tuple[float, ...]]:
    """Centre and full extents of a mesh file's bounding box (the motion engine's stand-in)."""
    import trimesh

    mesh = trimesh.load(path, force="mesh")
    lo, hi = np.asarray(mesh.bounds, dtype=float) * np.asarray(scale)
    lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
    return (lo + hi) / 2, tuple(float(v) for v in hi - lo)


def shapes_at(model: ObjectModel, T_world_object: Pose,
              joints_q: Mapping[str, float] | None = None, *, links: set[str] | None = None,
              collides_only: bool = True, suffix: str = "") -> list[PlacedShape]:
    """The object's shapes in the world at ``joints_q`` (only those of ``links``, if given)."""
    poses = link_poses(model, T_world_object, joints_q)
    out = []
    for link in model.links:
        if links is not None and link.name not in links:
            continue
        for shape in link.shapes:
            if collides_only and not shape.collides:
                continue
            kind, size = _size(shape)
            out.append(PlacedShape(f"{model.instance}/{shape.name}{suffix}", kind, size,
                                   poses[link.name] @ shape_pose(shape), model.instance,
                                   link.name))
    return out
