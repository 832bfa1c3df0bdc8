"""Obstacles for the motion engine, from the world file and the object templates.

The scene is computed, never read from a simulator: each object's template
(:mod:`costeer.objects`) gives its collision shapes at joint positions and a pose
(:func:`costeer.objects.shapes_at`). :func:`scene_shapes` places them as the world file says
(joints as its initial facts imply: a shut door); :func:`live_shapes` places them where a
measurement source says they are now (the simulation's ground truth, or on a real robot its
perception and encoders): only the numbers come from there.

The static part (links fixed to the world: table, microwave housing) becomes obstacles
built into the robot models. Moving parts (a door on its hinge) and the robots are left out
of a whole-SCT check's obstacles: a door moves during the plan. Free objects (a mug) are
returned separately, so that a held object can be attached to the hand that carries it
(:mod:`costeer.motion.attached`). Live shapes include moving parts where they are, and a
part still moving is an obstacle along the rest of its travel.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Protocol

import numpy as np

from costeer.geometry import Pose
from costeer.motion.model import Obstacle
from costeer.objects import ObjectModel, object_models
from costeer.objects.shapes import PlacedShape, moving_links, shapes_at
from costeer.objects.state import ObjectState, initial_state

if TYPE_CHECKING:
    from costeer.world import World

__all__ = ["MeasurementSource", "SceneShapes", "instance_of_obstacle", "live_shapes",
           "obstacles_from_world", "scene_shapes", "shapes_from_states", "world_states"]


@dataclass(frozen=True)
class SceneShapes:
    """The collision shapes of a scene at one instant, by how they can move."""

    static: list[Obstacle]
    """Links fixed to the world (table, microwave housing)."""
    moving: Mapping[str, list[Obstacle]]
    """Parts on a hinge or slide (a door, a button), by instance, at their current pose."""
    free: Mapping[str, list[Obstacle]]
    """Loose objects (a mug), by instance, at their current pose."""


class MeasurementSource(Protocol):
    """What measures the objects: the simulation, or a real robot's perception."""

    def object_models(self) -> Mapping[str, ObjectModel]:
        ...

    def object_states(self) -> Mapping[str, ObjectState]:
        ...


def _obstacle(shape: PlacedShape) -> Obstacle:
    return Obstacle(shape.name, shape.kind, shape.size_m, shape.T_world_shape)


def world_states(world: World, models: Mapping[str, ObjectModel]) -> dict[str, ObjectState]:
    """Every object as the world file has it: its pose, joints as the initial facts imply."""
    out = {}
    for name, model in models.items():
        joints, latched = initial_state(model, world.init)
        pose = world.instances[name].pose
        out[name] = ObjectState(pose if pose is not None else Pose.identity(), joints, {},
                                latched)
    return out


def obstacles_from_world(world: World) -> list[Obstacle]:
    """Static collision geometry of a world's objects as obstacles named ``instance/shape``."""
    return scene_shapes(world)[0]


def scene_shapes(world: World) -> tuple[list[Obstacle], dict[str, list[Obstacle]]]:
    """(static obstacles, shapes of each free object by instance), at the initial poses."""
    models = object_models(world)
    shapes = shapes_from_states(models, world_states(world, models), sweep=False)
    return shapes.static, dict(shapes.free)


def live_shapes(source: MeasurementSource) -> SceneShapes:
    """The shapes where ``source`` measures the objects now (e.g. a ``costeer.sim.Simulation``)."""
    return shapes_from_states(source.object_models(), source.object_states())


_MOVING_RAD_S = 0.02
"""A hinge or slide faster than this [rad/s or m/s] is still moving (a door swinging open)."""
_SWEEP_STEP = 0.15
"""Spacing of the copies of a moving part along the rest of its travel [rad or m]."""
_SLIDE_SCALE = 0.05
"""Slides: speed threshold and copy spacing scaled by this (metres are not radians)."""


def shapes_from_states(models: Mapping[str, ObjectModel], states: Mapping[str, ObjectState],
                       *, sweep: bool = True) -> SceneShapes:
    """Static, moving and free shapes of ``models`` at ``states`` (plus swept copies)."""
    static: list[Obstacle] = []
    moving: dict[str, list[Obstacle]] = {}
    free: dict[str, list[Obstacle]] = {}
    for name, model in models.items():
        if name not in states:
            continue
        state = states[name]
        movers = moving_links(model)
        for shape in shapes_at(model, state.T_world_object, state.joints_q):
            if model.is_free:
                free.setdefault(name, []).append(_obstacle(shape))
            elif shape.link in movers:
                moving.setdefault(name, []).append(_obstacle(shape))
            else:
                static.append(_obstacle(shape))
        if sweep and not model.is_free:
            for shape in _swept(model, state):
                moving.setdefault(name, []).append(_obstacle(shape))
    return SceneShapes(static, MappingProxyType(moving), MappingProxyType(free))


def _subtree(model: ObjectModel, link: str) -> set[str]:
    out = {link}
    for k in model.links:
        if k.parent in out:
            out.add(k.name)
    return out


def _swept(model: ObjectModel, state: ObjectState) -> list[PlacedShape]:
    """Copies of still-moving parts along their travel to the joint limit they move towards.

    A door released a moment ago is still swinging; a motion planned around where it is now
    would meet it where it stops. The part is therefore an obstacle everywhere between.
    """
    out: list[PlacedShape] = []
    for link in model.links:
        j = link.joint
        if j is None or j.kind == "free" or j.range is None:
            continue
        v = float(state.joints_qd.get(j.name, 0.0))
        scale = 1.0 if j.kind == "hinge" else _SLIDE_SCALE
        if abs(v) < _MOVING_RAD_S * scale:
            continue
        q_now = float(state.joints_q.get(j.name, 0.0))
        end = float(j.range[1] if v > 0 else j.range[0])
        count = max(2, int(np.ceil(abs(end - q_now) / (_SWEEP_STEP * scale))) + 1)
        links = _subtree(model, link.name)
        for k, q in enumerate(np.linspace(q_now, end, count)[1:], start=1):
            joints = {**state.joints_q, j.name: float(q)}
            out.extend(shapes_at(model, state.T_world_object, joints, links=links,
                                 suffix=f"~{k}"))
    return out


def instance_of_obstacle(label: str) -> str | None:
    """The instance of a geometry label ``world:<instance>/<shape>`` (None for robot parts)."""
    if not label.startswith("world:"):
        return None
    return label[len("world:"):].split("/", 1)[0]
