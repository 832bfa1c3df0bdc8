"""What every object class model provides, and small helpers to build MuJoCo geometry.

An object class model turns one world-file instance into MuJoCo bodies under the world body,
parameterised by the instance's properties (documented defaults fill the gaps). Its root body
is named after the instance and placed at the instance's pose, so the world-file frames of the
instance become sites on it and move with it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Protocol

import numpy as np

from costeer.errors import WorldError
from costeer.world import Instance

__all__ = [
    "COLLISION_GROUP",
    "SOLID_GROUP",
    "VISUAL_GROUP",
    "BuiltObject",
    "ObjectModel",
    "add_box",
    "add_cylinder",
    "add_free_body",
    "pose_of",
    "properties",
]

SOLID_GROUP = 1
"""Geoms that collide and are rendered (primitive object geometry)."""
VISUAL_GROUP = 2
"""Geoms that are rendered only (the robot's visual meshes, a microwave's window)."""
COLLISION_GROUP = 3
"""Geoms that collide and are hidden (the robot's collision meshes)."""


@dataclass(frozen=True)
class BuiltObject:
    """What a class model built for one instance: names the simulation looks up later."""

    instance: str
    model: str
    """The class model used (``_microwave``), possibly an ancestor of the instance's class."""
    params: Mapping[str, float] = field(default_factory=dict)
    """Resolved numeric parameters (properties merged over defaults) [SI units]."""
    parts: Mapping[str, str] = field(default_factory=dict)
    """Role -> MuJoCo element name, e.g. ``{"door_joint": "lab_microwave/door_hinge"}``."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", MappingProxyType(dict(self.params)))
        object.__setattr__(self, "parts", MappingProxyType(dict(self.parts)))


class ObjectModel(Protocol):
    """A class model: documented parameter defaults and a builder."""

    defaults: Mapping[str, float]

    def build(self, spec: Any, instance: Instance, params: Mapping[str, float],
              facts: frozenset[str]) -> BuiltObject:
        """Add the instance's bodies to ``spec`` (an ``mujoco.MjSpec``)."""
        ...


def properties(instance: Instance, defaults: Mapping[str, float]) -> dict[str, float]:
    """The instance's numeric properties over the model's defaults; a bad value is an error."""
    out = dict(defaults)
    for key, default in defaults.items():
        if key not in instance.properties:
            continue
        value = instance.properties[key]
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise WorldError(f"instance {instance.name!r}: property {key!r} must be a number "
                             f"(default {default}), got {value!r}")
        if value <= 0 and default > 0:
            raise WorldError(f"instance {instance.name!r}: property {key!r} must be positive, "
                             f"got {value!r}")
        out[key] = float(value)
    return out


def _geom(body: Any, name: str, collide: bool, rgba: tuple[float, ...], **kw: Any) -> Any:
    geom = body.add_geom(name=name, rgba=list(rgba), **kw)
    geom.group = SOLID_GROUP if collide else VISUAL_GROUP
    geom.contype = geom.conaffinity = 1 if collide else 0
    if not collide:
        geom.density = 0
    return geom


def add_box(body: Any, name: str, half_m: tuple[float, float, float],
            pos: tuple[float, float, float], rgba: tuple[float, ...], *, collide: bool = True,
            **kw: Any) -> Any:
    """A box geom: solid (contact and rendered) or visual only."""
    import mujoco

    return _geom(body, name, collide, rgba, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half_m),
                 pos=list(pos), **kw)


def add_cylinder(body: Any, name: str, radius_m: float, half_length_m: float,
                 pos: tuple[float, float, float], rgba: tuple[float, ...], *,
                 axis: str = "z", collide: bool = True, **kw: Any) -> Any:
    """A cylinder geom along a body axis: solid or visual only."""
    import mujoco

    quat = {"z": [1, 0, 0, 0], "x": [np.cos(np.pi / 4), 0, np.sin(np.pi / 4), 0],
            "y": [np.cos(np.pi / 4), -np.sin(np.pi / 4), 0, 0]}[axis]
    return _geom(body, name, collide, rgba, type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                 size=[radius_m, half_length_m, 0], pos=list(pos), quat=quat, **kw)


def pose_of(instance: Instance) -> tuple[list[float], list[float]]:
    """MuJoCo ``pos`` and ``quat`` (wxyz) of an instance's pose (origin when it has none)."""
    if instance.pose is None:
        return [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
    return (instance.pose.translation_m.tolist(), instance.pose.quat_wxyz.tolist())


def add_free_body(spec: Any, instance: Instance) -> Any:
    """A body at the instance's pose on a free joint ``<name>/free`` (a loose object)."""
    pos, quat = pose_of(instance)
    body = spec.worldbody.add_body(name=instance.name, pos=pos, quat=quat)
    body.add_freejoint(name=f"{instance.name}/free")
    return body
