"""Objects a robot holds: their collision shapes attached to a link while they are carried.

After a grasp the mug moves with the hand, so the motions that carry it must be checked with
it: the object's shapes (taken from the simulated scene, like the static obstacles) are
registered in the model's scene-graph *context* on the holding link, at their pose relative
to it at the moment of the grasp, and removed at the release. Contacts that exist at the
moment of the grasp are expected: with robot parts (the fingers around it) they are
filtered for as long as the object is held; with the scene (the table under the mug) they
are allowed during the next motion only, the one that lifts the object off its support.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from costeer.motion.model import KinematicModel, Obstacle, _rigid, _shape
from costeer.motion.scene import instance_of_obstacle

__all__ = ["Attachment", "allow_support_contact", "attach", "detach"]

_CONTACT_M = 2e-3  # closer than this at the grasp counts as touching


@dataclass(frozen=True)
class Attachment:
    """An object attached to a robot link (see :func:`attach`)."""

    instance: str
    link: str
    geometry_ids: tuple[Any, ...]
    supports: tuple[str, ...]
    """Scene instances the object touched when it was grasped (e.g. the table)."""


def _manager(model: KinematicModel) -> Any:
    return model.scene_graph.collision_filter_manager(
        model.scene_graph.GetMyMutableContextFromRoot(model.root_context))


def _set(ids: Sequence[Any]) -> Any:
    from pydrake.geometry import GeometrySet

    return GeometrySet(list(ids))


def attach(model: KinematicModel, instance: str, shapes: Sequence[Obstacle], link: str,
           q: Any) -> Attachment:
    """Attach ``shapes`` (world poses at configuration ``q``) to ``link`` of ``model``."""
    from pydrake.geometry import CollisionFilterDeclaration, GeometryInstance, ProximityProperties

    sg_context = model.scene_graph.GetMyMutableContextFromRoot(model.root_context)
    body = model.plant.GetBodyByName(link)
    frame_id = model.plant.GetBodyFrameIdOrThrow(body.index())
    T_world_link = model.fk(q, link)
    ids = []
    for s in shapes:
        geometry = GeometryInstance(_rigid(T_world_link.inverse() @ s.pose), _shape(s),
                                    f"held/{s.name}")
        geometry.set_proximity_properties(ProximityProperties())
        ids.append(model.scene_graph.RegisterGeometry(sg_context, model.plant.get_source_id(),
                                                      frame_id, geometry))
    held = {model._geometry_label(g) for g in ids}
    by_name = model._geometry_by_name
    robot, supports = [], set()
    for _d, a, b in model.distances(q, _CONTACT_M):
        if (a in held) == (b in held):
            continue
        other = b if a in held else a
        inst = instance_of_obstacle(other)
        if inst is None:
            robot.append(by_name[other])
        elif inst != instance:
            supports.add(inst)
    if robot:
        _manager(model).Apply(CollisionFilterDeclaration().ExcludeBetween(
            _set(ids), _set(robot)))
    return Attachment(instance, link, tuple(ids), tuple(sorted(supports)))


def detach(model: KinematicModel, attachment: Attachment) -> None:
    """Remove an attached object's shapes from the model."""
    sg_context = model.scene_graph.GetMyMutableContextFromRoot(model.root_context)
    for g in attachment.geometry_ids:
        model.scene_graph.RemoveGeometry(sg_context, model.plant.get_source_id(), g)


@contextmanager
def allow_support_contact(model: KinematicModel, attachments: Sequence[Attachment]
                          ) -> Iterator[None]:
    """Within the block, held objects may touch the scene instances they rested on."""
    from pydrake.geometry import CollisionFilterDeclaration

    by_name = model._geometry_by_name
    ids = []
    for a in attachments:
        prefixes = tuple(f"world:{s}/" for s in a.supports)
        support = [g for n, g in by_name.items() if prefixes and n.startswith(prefixes)]
        if support:
            ids.append((a.geometry_ids, support))
    manager = _manager(model)
    filters = [manager.ApplyTransient(CollisionFilterDeclaration().ExcludeBetween(
        _set(held), _set(support))) for held, support in ids]
    try:
        yield
    finally:
        for f in filters:
            manager.RemoveDeclaration(f)
