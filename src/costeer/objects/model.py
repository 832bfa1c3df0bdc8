"""Object templates as typed frozen values (the DRC paper's OTDF, section 5.1).

One :class:`Template` describes an object class: its parameters, a tree of links on hinge,
slide or free joints, primitive shapes, named frames, mechanisms (latch, detent), the facts
the physics can read back, the surfaces other objects rest on, and named regions. Numeric
fields hold :class:`~costeer.objects.expr.Expr` values as loaded; :func:`costeer.objects.resolve`
turns a template plus an instance's properties into an :class:`ObjectModel` whose numeric
fields are floats. The format is ``docs/object-templates.md``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

import numpy as np

from costeer.errors import WorldError, format_choices
from costeer.geometry import Pose
from costeer.objects.expr import Expr
from costeer.objects.mechanics import Detent, FactRule, Latch, Region, StartState, Support

__all__ = [
    "JOINT_KINDS",
    "SHAPE_KINDS",
    "SHAPE_ROLES",
    "Detent",
    "FactRule",
    "Frame",
    "Joint",
    "Latch",
    "Link",
    "Num",
    "ObjectModel",
    "Parameter",
    "Placement",
    "Region",
    "Shape",
    "StartState",
    "Support",
    "Template",
]

Num = float | Expr
"""A number: an :class:`Expr` in a loaded template, a float once resolved."""

SHAPE_KINDS: Mapping[str, int] = MappingProxyType(
    {"box": 3, "cylinder": 2, "sphere": 1, "capsule": 2, "mesh": 0})
"""Shape kind -> number of ``size_m`` values: box (x, y, z full extents), cylinder and capsule
(radius, length of the axis along the shape's Z; a capsule's length excludes its caps),
sphere (radius), mesh (none: ``mesh`` and ``scale``)."""
SHAPE_ROLES = ("solid", "visual", "collision")
"""``solid``: collides and is drawn; ``visual``: drawn only; ``collision``: collides, hidden."""
JOINT_KINDS = ("hinge", "slide", "free")


def _frozen(d: Mapping[str, Any] | None) -> Mapping[str, Any]:
    return MappingProxyType(dict(d or {}))


@dataclass(frozen=True)
class Parameter:
    """A template parameter that a world instance's ``properties`` may set."""

    name: str
    default: float
    min: float | None = None
    max: float | None = None
    unit: str = ""
    doc: str = ""
    where: str = ""
    """``file:line:col`` of its declaration."""


@dataclass(frozen=True)
class Placement:
    """Where a link, shape or frame sits in its parent link: ``xyz``/``rpy``, or a frame."""

    xyz: tuple[Num, Num, Num] = (0.0, 0.0, 0.0)
    rpy: tuple[Num, Num, Num] = (0.0, 0.0, 0.0)
    frame: str | None = None
    """A named frame of the object (template or world file) to sit at instead."""
    align: Literal["full", "z"] = "full"
    """With ``frame``: take its whole rotation, or only its Z axis (a canonical X, Y)."""

    def pose(self, frames: Mapping[str, Pose] | None = None) -> Pose:
        """``T_parent_this`` of a resolved placement (``frames``: the object's frames)."""
        if self.frame is None:
            return Pose.from_xyz_rpy([float(v) for v in self.xyz], [float(v) for v in self.rpy])
        frame = (frames or {})[self.frame]
        if self.align == "full":
            return frame
        return Pose(frame_with_z(frame.axis("z")), frame.translation_m)


def frame_with_z(z: np.ndarray) -> np.ndarray:
    """A rotation whose Z is ``z``, X horizontal where it can be (the canonical X, Y)."""
    z = np.asarray(z, dtype=float) / np.linalg.norm(z)
    helper = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


@dataclass(frozen=True)
class Shape:
    """A primitive shape fixed to a link (its frame is the shape's centre)."""

    name: str
    kind: str
    size_m: tuple[Num, ...]
    placement: Placement = field(default_factory=Placement)
    role: str = "solid"
    rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
    mass_kg: Num | None = None
    density_kg_m3: Num | None = None
    friction: tuple[Num, Num, Num] | None = None
    """Sliding, torsional, rolling (MuJoCo's order); None: the simulator's default."""
    condim: int | None = None
    mesh: str | None = None
    """A mesh file (absolute path once loaded) for ``kind: mesh``."""
    scale: tuple[Num, Num, Num] = (1.0, 1.0, 1.0)

    @property
    def collides(self) -> bool:
        return self.role != "visual"


@dataclass(frozen=True)
class Joint:
    """The joint of a link to its parent (hinge: about ``axis``; slide: along it; free)."""

    name: str
    kind: str
    axis: tuple[Num, Num, Num] = (0.0, 0.0, 1.0)
    range: tuple[Num, Num] | None = None
    """Lower and upper limit [rad or m]; None: unlimited."""
    stiffness: Num = 0.0
    """Spring [N m/rad or N/m]; its force is ``-stiffness * (q - spring_ref)``."""
    spring_ref: Num = 0.0
    """Where the spring is relaxed [rad or m] (``preload / stiffness`` when given a preload)."""
    damping: Num = 0.0
    armature: Num = 0.0
    stop_time_constant_s: Num | None = None
    """Stiffness of the limit stops as a time constant (critically damped); None: default."""


@dataclass(frozen=True)
class Link:
    """A rigid body of the object; the root link (no parent) is the instance's frame."""

    name: str
    parent: str | None
    placement: Placement = field(default_factory=Placement)
    """``T_parent_link`` at joint position 0 (the joint acts in the link's frame)."""
    joint: Joint | None = None
    shapes: tuple[Shape, ...] = ()


@dataclass(frozen=True)
class Frame:
    """A named frame in the object's (root link's) coordinates."""

    name: str
    placement: Placement


@dataclass(frozen=True)
class Template:
    """One object class, as loaded from ``library/objects/<name>.yaml``."""

    class_name: str
    source: str
    description: str = ""
    parameters: Mapping[str, Parameter] = field(default_factory=dict)
    derived: Mapping[str, Expr] = field(default_factory=dict)
    """Named expressions over parameters (and earlier derived values), in file order."""
    links: tuple[Link, ...] = ()
    frames: Mapping[str, Frame] = field(default_factory=dict)
    mechanisms: tuple[Latch | Detent, ...] = ()
    facts: tuple[FactRule, ...] = ()
    supports: tuple[Support, ...] = ()
    regions: tuple[Region, ...] = ()
    symmetry: Mapping[str, Any] = field(default_factory=dict)
    """For perception (next issue): e.g. ``{axis: z, except: [handle]}``; carried, not used."""
    features: Mapping[str, Any] = field(default_factory=dict)
    """For perception: named features to fit (edges, handles); carried, not used."""

    def __post_init__(self) -> None:
        for name in ("parameters", "derived", "frames", "symmetry", "features"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))

    @property
    def root(self) -> Link:
        return next(link for link in self.links if link.parent is None)

    def link(self, name: str) -> Link:
        for link in self.links:
            if link.name == name:
                return link
        raise WorldError(f"template {self.class_name!r} has no link {name!r}; "
                         f"{format_choices(name, [k.name for k in self.links], 'links')}")


@dataclass(frozen=True)
class ObjectModel:
    """A template resolved for one instance: every number computed, frames as poses."""

    instance: str
    template: Template
    params: Mapping[str, float]
    """Parameters (properties over defaults) and derived values [SI units]."""
    links: tuple[Link, ...]
    frames: Mapping[str, Pose]
    """``T_object_frame`` of the template's frames, overridden by the world file's."""
    mechanisms: tuple[Latch | Detent, ...]
    facts: tuple[FactRule, ...]
    supports: tuple[Support, ...]
    regions: tuple[Region, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", _frozen(self.params))
        object.__setattr__(self, "frames", _frozen(self.frames))

    @property
    def class_name(self) -> str:
        """The class of the template (the instance's class or an ancestor)."""
        return self.template.class_name

    @property
    def is_free(self) -> bool:
        """True for a loose object (its root link hangs on a free joint)."""
        root = self.links[0]
        return root.joint is not None and root.joint.kind == "free"

    @property
    def joints(self) -> tuple[Joint, ...]:
        """The hinge and slide joints, in link order."""
        return tuple(k.joint for k in self.links if k.joint is not None and k.joint.kind != "free")

    def joint(self, name: str) -> Joint:
        for j in self.joints:
            if j.name == name:
                return j
        raise WorldError(f"{self.instance!r} ({self.class_name}) has no joint {name!r}; "
                         f"{format_choices(name, [j.name for j in self.joints], 'joints')}")

    def latches(self) -> tuple[Latch, ...]:
        return tuple(m for m in self.mechanisms if isinstance(m, Latch))

    def detents(self) -> tuple[Detent, ...]:
        return tuple(m for m in self.mechanisms if isinstance(m, Detent))
