"""Template -> MuJoCo: one resolved object template becomes bodies, joints, geoms, latches.

Names (the robot interface's scheme): the root link is the body ``<instance>`` at the
instance's pose (on a free joint ``<instance>/<joint>`` for a loose object), other links are
bodies ``<instance>/<link>``, shapes geoms ``<instance>/<shape>``, latches joint equality
constraints ``<instance>/<latch>``. See ``docs/object-templates.md``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from costeer.geometry import Pose
from costeer.objects import ObjectModel, Shape

__all__ = ["COLLISION_GROUP", "SOLID_GROUP", "VISUAL_GROUP", "BuiltObject", "add_object",
           "pose_of"]

SOLID_GROUP = 1
"""Geoms that collide and are rendered (primitive object geometry)."""
VISUAL_GROUP = 2
"""Geoms that are rendered only (the robot's visual meshes, a microwave's window)."""
COLLISION_GROUP = 3
"""Geoms that collide and are hidden (the robot's collision meshes)."""


@dataclass(frozen=True)
class BuiltObject:
    """An object in the scene: its resolved template and the names to find its parts."""

    instance: str
    object: ObjectModel

    @property
    def model(self) -> str:
        """The template's class (``_microwave``), possibly an ancestor of the instance's."""
        return self.object.class_name

    @property
    def params(self) -> Mapping[str, float]:
        """Resolved parameters and derived values [SI units]."""
        return self.object.params

    def body(self, link: str) -> str:
        """The MuJoCo body of a link."""
        return self.instance if link == self.object.links[0].name else f"{self.instance}/{link}"

    def element(self, name: str) -> str:
        """The MuJoCo name of a joint, shape or latch (``<instance>/<name>``)."""
        return f"{self.instance}/{name}"


def pose_of(pose: Pose | None) -> tuple[list[float], list[float]]:
    """MuJoCo ``pos`` and ``quat`` (wxyz) of a pose (the origin when there is none)."""
    if pose is None:
        return [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
    return pose.translation_m.tolist(), pose.quat_wxyz.tolist()


def _geom(body: Any, obj: ObjectModel, shape: Shape) -> None:
    import mujoco

    kinds = {"box": mujoco.mjtGeom.mjGEOM_BOX, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
             "sphere": mujoco.mjtGeom.mjGEOM_SPHERE, "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
             "mesh": mujoco.mjtGeom.mjGEOM_MESH}
    s = [float(v) for v in shape.size_m]
    if shape.kind == "box":
        size = [v / 2 for v in s]
    elif shape.kind in ("cylinder", "capsule"):
        size = [s[0], s[1] / 2, 0.0]
    else:  # a sphere's radius; a mesh has its own size
        size = [s[0] if s else 0.0, 0.0, 0.0]
    T = shape.placement.pose()
    kw: dict[str, Any] = {}
    if shape.kind == "mesh":
        kw["meshname"] = f"{obj.instance}/{shape.name}"
    geom = body.add_geom(name=f"{obj.instance}/{shape.name}", rgba=list(shape.rgba),
                         type=kinds[shape.kind], size=size, pos=T.translation_m.tolist(),
                         quat=T.quat_wxyz.tolist(), **kw)
    geom.group = {"solid": SOLID_GROUP, "visual": VISUAL_GROUP,
                  "collision": COLLISION_GROUP}[shape.role]
    geom.contype = geom.conaffinity = 1 if shape.collides else 0
    if not shape.collides:
        geom.density = 0
    elif shape.mass_kg is not None:
        geom.mass = float(shape.mass_kg)
    elif shape.density_kg_m3 is not None:
        geom.density = float(shape.density_kg_m3)
    if shape.friction is not None:
        geom.friction = [float(v) for v in shape.friction]
    if shape.condim is not None:
        geom.condim = int(shape.condim)


def add_object(spec: Any, obj: ObjectModel, T_world_object: Pose | None) -> BuiltObject:
    """Add the object's bodies to ``spec`` (an ``mujoco.MjSpec``) at its pose."""
    import mujoco

    built = BuiltObject(obj.instance, obj)
    bodies: dict[str, Any] = {}
    for link in obj.links:
        if link.parent is None:
            pos, quat = pose_of(T_world_object)
            body = spec.worldbody.add_body(name=obj.instance, pos=pos, quat=quat)
        else:
            pos, quat = pose_of(link.placement.pose(obj.frames))
            body = bodies[link.parent].add_body(name=built.body(link.name), pos=pos, quat=quat)
            # A link on a body welded to the world is not covered by MuJoCo's parent-child
            # filter: a door would touch its frame. Exclude the pair (it fits by design).
            spec.add_exclude(bodyname1=built.body(link.parent), bodyname2=built.body(link.name))
        bodies[link.name] = body
        j = link.joint
        if j is not None and j.kind == "free":
            body.add_freejoint(name=built.element(j.name))
        elif j is not None:
            kind = mujoco.mjtJoint.mjJNT_HINGE if j.kind == "hinge" else mujoco.mjtJoint.mjJNT_SLIDE
            kw: dict[str, Any] = {}
            if j.range is not None:
                kw.update(range=[float(j.range[0]), float(j.range[1])], limited=True)
            joint = body.add_joint(name=built.element(j.name), type=kind,
                                   axis=[float(v) for v in j.axis],
                                   stiffness=[float(j.stiffness), 0, 0],
                                   springref=float(j.spring_ref), damping=[float(j.damping), 0, 0],
                                   armature=float(j.armature), **kw)
            if j.stop_time_constant_s is not None:
                joint.solref_limit = [float(j.stop_time_constant_s), 1.0]
        for shape in link.shapes:
            if shape.kind == "mesh":
                spec.add_mesh(name=built.element(shape.name), file=str(shape.mesh),
                              scale=[float(v) for v in shape.scale])
            _geom(body, obj, shape)
    for latch in obj.latches():
        spec.add_equality(name=built.element(latch.name), type=mujoco.mjtEq.mjEQ_JOINT,
                          name1=built.element(latch.joint), active=True)
    return built

