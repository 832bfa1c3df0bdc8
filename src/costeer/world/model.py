"""The object database (ODB): classes, instances, frames, properties, object-robot sets.

Values here are frozen: a loaded world is never changed in place. Poses that change during
execution (objects moved, a door opened) live in :class:`costeer.world.state.WorldState`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, TypeVar

from costeer.errors import SourceLocation, WorldError, format_choices
from costeer.geometry import Pose
from costeer.world.facts import Atom, Formula

__all__ = [
    "WORLD",
    "Fingers",
    "FrameSpec",
    "Instance",
    "SetEntry",
    "World",
]

_K = TypeVar("_K")
_V = TypeVar("_V")

WORLD = "world"
"""Name of the world frame in ``relative_to``."""


@dataclass(frozen=True)
class FrameSpec:
    """A named frame: ``offset`` relative to an instance, the world, or a robot link."""

    name: str
    offset: Pose
    """``T_anchor_frame``: the frame in its anchor's coordinates [m, rad]."""
    relative_to: str | None = None
    """An instance name, ``"world"``, or None for the instance that holds the frame."""
    link: str | None = None
    """A robot link the frame is fixed to (then ``relative_to`` is None)."""


@dataclass(frozen=True)
class Fingers:
    """A finger configuration: one target per finger joint (metres or radians, robot-specific)."""

    values: tuple[float, ...]


SetEntry = FrameSpec | Fingers | Any
"""An object-robot set entry: a frame, a finger configuration, or a property value."""


def _frozen_map(d: Mapping[_K, _V] | None) -> Mapping[_K, _V]:
    return MappingProxyType(dict(d or {}))


@dataclass(frozen=True)
class Instance:
    """One object instance (or robot instance) of the ODB."""

    name: str
    class_name: str
    pose: Pose | None = None
    """``T_world_instance`` at load time; None for an instance without a place (e.g. at origin)."""
    robot: str | None = None
    """For a robot instance: the name of the robot model it drives (e.g. ``panda_wheelchair``)."""
    properties: Mapping[str, Any] = field(default_factory=dict)
    frames: Mapping[str, FrameSpec] = field(default_factory=dict)
    sets: Mapping[str, Mapping[str, Mapping[str, SetEntry]]] = field(default_factory=dict)
    """``sets[set_name][robot_instance][entry_name]``."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "properties", _frozen_map(self.properties))
        object.__setattr__(self, "frames", _frozen_map(self.frames))
        object.__setattr__(
            self,
            "sets",
            _frozen_map({k: _frozen_map({r: _frozen_map(e) for r, e in v.items()})
                         for k, v in self.sets.items()}),
        )

    @property
    def is_robot(self) -> bool:
        return self.robot is not None


@dataclass(frozen=True)
class World:
    """A loaded world file: class hierarchy, instances, initial facts and default goal."""

    classes: Mapping[str, str | None]
    """class -> parent class (None for a root)."""
    instances: Mapping[str, Instance]
    init: frozenset[Atom]
    goal: Formula | None = None
    source: str = "<memory>"
    meta: Mapping[str, Any] = field(default_factory=dict)
    fact_locations: Mapping[Atom, SourceLocation] = field(
        default_factory=dict, compare=False, repr=False)
    """Where each ``init`` fact and goal atom is written, for messages about them."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "classes", _frozen_map(self.classes))
        object.__setattr__(self, "instances", _frozen_map(self.instances))
        object.__setattr__(self, "meta", _frozen_map(self.meta))
        object.__setattr__(self, "fact_locations", _frozen_map(self.fact_locations))

    # -- class hierarchy ----------------------------------------------------------------
    def ancestors(self, class_name: str) -> list[str]:
        """The class and its parents up to the root, in that order."""
        out, seen = [], set()
        current: str | None = class_name
        while current is not None and current not in seen:
            out.append(current)
            seen.add(current)
            current = self.classes.get(current)
        return out

    def is_subclass(self, class_name: str, of: str) -> bool:
        return of in self.ancestors(class_name)

    def instances_of(self, class_name: str) -> list[Instance]:
        """Instances of a class or any of its subclasses, in file order."""
        return [i for i in self.instances.values() if self.is_subclass(i.class_name, class_name)]

    def instance(self, name: str) -> Instance:
        try:
            return self.instances[name]
        except KeyError:
            raise WorldError(
                f"unknown instance {name!r}; {format_choices(name, self.instances, 'instances')}"
            ) from None

    @property
    def robots(self) -> list[Instance]:
        return [i for i in self.instances.values() if i.is_robot]

    def with_instance_pose(self, name: str, pose: Pose) -> World:
        """A copy of the world with one instance moved (e.g. an operator's correction)."""
        from dataclasses import replace

        inst = replace(self.instance(name), pose=pose)
        return replace(self, instances={**self.instances, name: inst})
