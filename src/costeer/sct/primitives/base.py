"""The base of SCT state primitives and their registry.

A primitive turns one grounded CAT operation into the parts of an SCT state. Subclasses
declare their name, accepted keywords and target kinds, and implement ``mapping`` and
``transition`` (and ``constraint`` when they have one); :meth:`Primitive.build` does the
assembly, including the ``end_effector_force`` override and ``timeout`` that every primitive
understands.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, overload

from costeer.errors import CatError, SourceLocation, format_choices
from costeer.sct.model import (
    AXES,
    ConstraintSpec,
    ForceCondition,
    FrameRef,
    MappingSpec,
    Target,
    TransitionSpec,
)

__all__ = ["COMMON_KEYWORDS", "GroundedOperation", "Primitive", "known_operations",
           "primitive", "register"]

COMMON_KEYWORDS = frozenset({"end_effector_force", "timeout"})


@dataclass(frozen=True)
class GroundedOperation:
    """An operation with every reference resolved, plus where it came from (for errors)."""

    type: str
    robot: str
    motion_ref: FrameRef | None
    target: Target
    keywords: Mapping[str, Any]
    where: str
    """``action(args), block NAME, operation N ("type")``: the prefix of error messages."""
    location: SourceLocation | None = None
    keyword_locations: Mapping[str, SourceLocation] = field(default_factory=dict)

    def fail(self, message: str, key: str | None = None) -> CatError:
        loc = self.keyword_locations.get(key, self.location) if key else self.location
        return CatError(f"{self.where}: {message}", loc)

    @overload
    def number(self, key: str, default: float, *, required: bool = False,
               positive: bool = False) -> float: ...
    @overload
    def number(self, key: str, default: None = None, *, required: bool = False,
               positive: bool = False) -> float | None: ...
    def number(self, key: str, default: float | None = None, *, required: bool = False,
               positive: bool = False) -> float | None:
        """The keyword's value as a float (checked), or ``default`` when it is absent."""
        if key not in self.keywords:
            if required:
                raise self.fail(f"keyword {key!r} is required")
            return default
        value = self.keywords[key]
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(f"{key} must be a number, got {value!r}", key)
        if positive and value <= 0:
            raise self.fail(f"{key} must be positive, got {value!r}", key)
        return float(value)

    def axis(self, key: str = "axis", default: str | None = "z") -> str | None:
        value = self.keywords.get(key, default)
        if value is None:
            return None
        if value not in AXES:
            raise self.fail(f"{key} must be one of {', '.join(AXES)}, got {value!r}", key)
        return str(value)

    def choice(self, key: str, options: tuple[str, ...], default: str) -> str:
        value = self.keywords.get(key, default)
        if value not in options:
            raise self.fail(f"{key} = {value!r} is not known; "
                            f"{format_choices(str(value), options, 'values')}", key)
        return str(value)


class Primitive(ABC):
    """A registered operation type: the blueprint of one SCT state."""

    name: ClassVar[str]
    keywords: ClassVar[frozenset[str]] = frozenset()
    """Keywords beyond :data:`COMMON_KEYWORDS`."""
    target_kinds: ClassVar[frozenset[str]] = frozenset({"frame"})
    needs_frame: ClassVar[bool] = True
    """Whether the motion reference must be a frame (not just the robot)."""
    default_timeout_s: ClassVar[float] = 60.0

    @classmethod
    def accepted_keywords(cls) -> frozenset[str]:
        return cls.keywords | COMMON_KEYWORDS

    @abstractmethod
    def mapping(self, op: GroundedOperation) -> MappingSpec:
        """How the command moves the actuated frame in this state."""

    def constraint(self, op: GroundedOperation) -> ConstraintSpec:
        """The active constraint; none by default."""
        return ConstraintSpec("none")

    @abstractmethod
    def transition(self, op: GroundedOperation) -> TransitionSpec:
        """When the state is left (before the force override and timeout are applied)."""

    def build(self, op: GroundedOperation) -> tuple[MappingSpec, ConstraintSpec, TransitionSpec]:
        """Check the operation and assemble the state's mapping, constraint and transition."""
        if op.target.kind not in self.target_kinds:
            raise op.fail(f"the target must be a {' or '.join(sorted(self.target_kinds))} "
                          f"for {self.name!r}, got a {op.target.kind}")
        if self.needs_frame and op.motion_ref is None:
            raise op.fail(f"the motion reference of {self.name!r} must be a frame "
                          "(e.g. rob.frames.hand), not the robot itself")
        transition = self.transition(op)
        force = op.keywords.get("end_effector_force")
        if force is not None:
            transition = _replace(transition, force=_force(op, force))
        timeout = op.number("timeout", self.default_timeout_s, positive=True)
        transition = _replace(transition, timeout_s=timeout)
        return self.mapping(op), self.constraint(op), transition


def _replace(spec: TransitionSpec, **changes: Any) -> TransitionSpec:
    from dataclasses import replace

    return replace(spec, **changes)


def _force(op: GroundedOperation, value: Any) -> ForceCondition:
    if not isinstance(value, Mapping) or set(value) != {"axis", "value"}:
        raise op.fail("end_effector_force must be a dict {axis: \"x\", value: F}",
                      "end_effector_force")
    axis, f = value["axis"], value["value"]
    if axis not in AXES:
        raise op.fail(f"end_effector_force axis must be one of {', '.join(AXES)}, "
                      f"got {axis!r}", "end_effector_force")
    if isinstance(f, bool) or not isinstance(f, int | float) or f <= 0:
        raise op.fail(f"end_effector_force value must be a positive number of newtons, "
                      f"got {f!r}", "end_effector_force")
    return ForceCondition(str(axis), float(f))


_REGISTRY: dict[str, Primitive] = {}


def register(cls: type[Primitive]) -> type[Primitive]:
    """Class decorator: make an operation type known by its ``name``."""
    _REGISTRY[cls.name] = cls()
    return cls


def primitive(name: str) -> Primitive:
    try:
        return _REGISTRY[name]
    except KeyError:
        raise CatError(f"unknown operation type {name!r}; "
                       f"{format_choices(name, _REGISTRY, 'operation types')}") from None


def known_operations() -> dict[str, frozenset[str]]:
    """Operation type -> accepted keywords, for validating CAT libraries."""
    return {name: p.accepted_keywords() for name, p in sorted(_REGISTRY.items())}
