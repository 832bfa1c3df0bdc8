"""Loose objects in the motion check: at rest, or attached to the hand that holds them.

A mug on the table is an obstacle like the table, until it is grasped; then it moves with
the hand, so the motions that carry it are checked with it; after the release it rests
where it was put. The object's shapes (taken from the simulated scene, like the static
obstacles) are registered in the model's scene-graph *context*, on the world frame while
the object rests (named ``<instance>/<geom>``, so that a state meant to touch it may) and on
the holding link while it is carried, at their pose relative to it at the grasp. Contacts
that exist at the moment of the grasp are expected: with robot parts (the fingers around
it) they are filtered for as long as the object is held; with the scene (the table under
the mug) they are allowed during the next motion only, the one that lifts it off.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from costeer.motion.model import KinematicModel, Obstacle, _rigid, _shape
from costeer.motion.scene import instance_of_obstacle

if TYPE_CHECKING:
    import numpy.typing as npt
    from pydrake.geometry import CollisionFilterManager, FrameId, GeometryId, GeometrySet

__all__ = ["Attachment", "LooseObjects", "allow_start_contact", "allow_support_contact", "attach",
           "detach", "release", "rest"]

_CONTACT_M = 2e-3  # closer than this at the grasp counts as touching


@dataclass(frozen=True)
class Attachment:
    """An object attached to a robot link (see :func:`attach`)."""

    instance: str
    link: str
    """The holding link, or ``world`` for an object at rest."""
    geometry_ids: tuple[GeometryId, ...]
    supports: tuple[str, ...]
    """Scene instances the object touched when it was grasped (e.g. the table)."""
    shapes: tuple[Obstacle, ...] = ()
    """The shapes with their poses in the link's frame (``T_link_shape``)."""
    touching: tuple[GeometryId, ...] = ()
    """Geometries it touched when attached or put down (the table under a grasped mug, the
    fingers around a released one): contact with them is allowed for the next motion."""


def _manager(model: KinematicModel) -> CollisionFilterManager:
    return model.scene_graph.collision_filter_manager(
        model.scene_graph.GetMyMutableContextFromRoot(model.root_context))


def _set(ids: Sequence[GeometryId]) -> GeometrySet:
    from pydrake.geometry import GeometrySet

    return GeometrySet(list(ids))


def _register(model: KinematicModel, frame_id: FrameId, shapes: Sequence[Obstacle], prefix: str
              ) -> list[GeometryId]:
    from pydrake.geometry import GeometryInstance, ProximityProperties

    sg_context = model.scene_graph.GetMyMutableContextFromRoot(model.root_context)
    ids = []
    for s in shapes:
        geometry = GeometryInstance(_rigid(s.pose), _shape(s), f"{prefix}{s.name}")
        geometry.set_proximity_properties(ProximityProperties())
        ids.append(model.scene_graph.RegisterGeometry(sg_context, model.plant.get_source_id(),
                                                      frame_id, geometry))
    return ids


def rest(model: KinematicModel, instance: str, shapes: Sequence[Obstacle]) -> Attachment:
    """Put a loose object's ``shapes`` (world poses) in the scene as an obstacle."""
    ids = _register(model, model.scene_graph.world_frame_id(), shapes, "")
    return Attachment(instance, "world", tuple(ids), (), tuple(shapes))


def attach(model: KinematicModel, instance: str, shapes: Sequence[Obstacle], link: str,
           q: npt.ArrayLike) -> Attachment:
    """Attach ``shapes`` (world poses at configuration ``q``) to ``link`` of ``model``."""
    from pydrake.geometry import CollisionFilterDeclaration

    body = model.plant.GetBodyByName(link)
    frame_id = model.plant.GetBodyFrameIdOrThrow(body.index())
    T_link_world = model.fk(q, link).inverse()
    local = [replace(s, pose=T_link_world @ s.pose) for s in shapes]
    ids = _register(model, frame_id, local, "held/")
    held = {model._geometry_label(g) for g in ids}
    by_name = model._geometry_by_name
    robot, scene, supports = [], [], set()
    for _d, a, b in model.distances(q, _CONTACT_M):
        if (a in held) == (b in held):
            continue
        other = b if a in held else a
        inst = instance_of_obstacle(other)
        if inst is None:
            robot.append(by_name[other])
        elif inst != instance:
            supports.add(inst)
            scene.append(by_name[other])
    if robot:
        _manager(model).Apply(CollisionFilterDeclaration().ExcludeBetween(_set(ids), _set(robot)))
    return Attachment(instance, link, tuple(ids), tuple(sorted(supports)), tuple(local),
                      tuple(scene))


def release(model: KinematicModel, attachment: Attachment, q: npt.ArrayLike) -> Attachment:
    """Detach a held object and leave it at rest where the hand is at configuration ``q``."""
    T_world_link = model.fk(q, attachment.link)
    detach(model, attachment)
    put = rest(model, attachment.instance,
               [replace(s, pose=T_world_link @ s.pose) for s in attachment.shapes])
    ids = set(put.geometry_ids)
    by_name = model._geometry_by_name
    robot = []
    for _d, a, b in model.distances(q, _CONTACT_M):
        ga, gb = by_name.get(a), by_name.get(b)
        if (ga in ids) != (gb in ids):
            other, label = (gb, b) if ga in ids else (ga, a)
            if instance_of_obstacle(label) is None:
                robot.append(other)
    return replace(put, touching=tuple(robot))


def detach(model: KinematicModel, attachment: Attachment) -> None:
    """Remove an attached object's shapes from the model."""
    sg_context = model.scene_graph.GetMyMutableContextFromRoot(model.root_context)
    for g in attachment.geometry_ids:
        model.scene_graph.RemoveGeometry(sg_context, model.plant.get_source_id(), g)


@contextmanager
def allow_support_contact(model: KinematicModel, attachments: Sequence[Attachment]
                          ) -> Iterator[None]:
    """Within the block, objects may touch what they touched when attached or put down."""
    from pydrake.geometry import CollisionFilterDeclaration

    manager = _manager(model)
    filters = [manager.ApplyTransient(CollisionFilterDeclaration().ExcludeBetween(
        _set(a.geometry_ids), _set(a.touching))) for a in attachments if a.touching]
    try:
        yield
    finally:
        for f in filters:
            manager.RemoveDeclaration(f)


@contextmanager
def allow_start_contact(model: KinematicModel, q: npt.ArrayLike, within_m: float = _CONTACT_M
                        ) -> Iterator[None]:
    """Within the block, the pairs closer than ``within_m`` at ``q`` are not checked.

    A motion planned from a measured configuration can start in contact, or closer than the
    clearance it keeps: fingers that have just opened around a mug, a fingertip resting on a
    button. Those pairs are filtered for this motion only; every other pair is checked.
    """
    from pydrake.geometry import CollisionFilterDeclaration

    by_name = model._geometry_by_name
    manager = _manager(model)
    filters = [manager.ApplyTransient(CollisionFilterDeclaration().ExcludeBetween(
        _set([by_name[a]]), _set([by_name[b]])))
        for _d, a, b in model.distances(q, within_m) if a in by_name and b in by_name]
    try:
        yield
    finally:
        for f in filters:
            manager.RemoveDeclaration(f)


class LooseObjects:
    """The loose objects in one robot's model during an SCT check: at rest, or held by it.

    Objects another robot carries stay at rest in this model (one model per robot).
    """

    def __init__(self, model: KinematicModel, shapes: Mapping[str, Sequence[Obstacle]]):
        self.model = model
        self.resting = {inst: rest(model, inst, s) for inst, s in shapes.items()}
        self.held: list[Attachment] = []
        self.fresh: list[Attachment] = []
        """Objects grasped or put down since the last motion: they may still touch what they
        touched then (the support they are lifted off, the fingers that let them go)."""

    @property
    def held_names(self) -> tuple[str, ...]:
        return tuple(a.instance for a in self.held)

    def grasp(self, instance: str, link: str, q: npt.ArrayLike) -> None:
        """``instance`` now moves with ``link`` (from its pose at rest)."""
        resting = self.resting.pop(instance, None)
        if resting is None or instance in self.held_names:
            return
        world_shapes = list(resting.shapes)
        detach(self.model, resting)
        a = attach(self.model, instance, world_shapes, link, q)
        self.held.append(a)
        self.fresh.append(a)

    def release(self, instance: str, q: npt.ArrayLike) -> None:
        """``instance`` stays where the hand leaves it."""
        for a in [a for a in self.held if a.instance == instance]:
            self.held.remove(a)
            self.resting[instance] = release(self.model, a, q)
            self.fresh.append(self.resting[instance])

    def clear(self) -> None:
        """Remove every registered shape: the model is as it was built."""
        for a in [*self.held, *self.resting.values()]:
            detach(self.model, a)
        self.held, self.fresh, self.resting = [], [], {}
