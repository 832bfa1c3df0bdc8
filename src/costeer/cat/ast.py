"""Typed, frozen syntax tree of a CAT file (``docs/cat-format.md``).

Values of the CAT language map to plain Python values (``str``, ``float``, ``int``,
``bool``, tuples for lists, mappings for dicts) plus :class:`Ref` for references, which are
resolved against the world only when a plan is grounded.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from costeer.errors import SourceLocation
from costeer.world.facts import Formula, Literal

__all__ = ["Block", "CatAction", "Operation", "Parameter", "Ref", "Use", "Value"]


@dataclass(frozen=True)
class Ref:
    """A dotted reference such as ``micro.sets.open[rob]`` or ``rmset.start_button``."""

    root: str
    """A parameter name without ``?`` or a ``use`` alias."""
    path: tuple[tuple[str, str], ...]
    """Steps after the root: ``("attr", n)`` for ``.n``, ``("index", n)`` for ``[n]``."""
    location: SourceLocation | None = field(default=None, compare=False)

    def __str__(self) -> str:
        text = self.root
        for kind, name in self.path:
            text += f".{name}" if kind == "attr" else f"[{name}]"
        return text


Value = Any
"""A CAT value: str, int, float, bool, :class:`Ref`, tuple of values, or mapping str -> value."""


@dataclass(frozen=True)
class Parameter:
    """A typed PDDL parameter ``?name - _class``."""

    variable: str
    """The variable with its ``?`` (``?micro``)."""
    type: str
    location: SourceLocation | None = field(default=None, compare=False)

    @property
    def name(self) -> str:
        """The name used in references (``micro``)."""
        return self.variable[1:]


@dataclass(frozen=True)
class Use:
    """``use micro.sets.open[rob] as rmset``."""

    ref: Ref
    alias: str
    location: SourceLocation | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Operation:
    """``operation(MOTION_REF, "TYPE", TARGET, key = value, ...)``: one future SCT state."""

    motion_ref: Value
    type: str
    target: Value
    keywords: Mapping[str, Value] = field(default_factory=dict)
    location: SourceLocation | None = field(default=None, compare=False)
    keyword_locations: Mapping[str, SourceLocation] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "keywords", MappingProxyType(dict(self.keywords)))
        object.__setattr__(self, "keyword_locations",
                           MappingProxyType(dict(self.keyword_locations)))


@dataclass(frozen=True)
class Block:
    """``@block.NAME``: operations in file order, local bindings, and a partial effect."""

    name: str
    operations: tuple[Operation, ...]
    bindings: Mapping[str, Value] = field(default_factory=dict)
    effect: tuple[Literal, ...] = ()
    location: SourceLocation | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "bindings", MappingProxyType(dict(self.bindings)))


@dataclass(frozen=True)
class CatAction:
    """One CAT: the PDDL header (parameters, precondition) and the body (uses, blocks)."""

    name: str
    """``_microwave.open``: the file name without ``.cat``."""
    parameters: tuple[Parameter, ...]
    precondition: Formula
    uses: tuple[Use, ...]
    blocks: tuple[Block, ...]
    source: str = "<string>"

    @property
    def effect(self) -> tuple[Literal, ...]:
        """The total effect by the effect tally (``costeer.cat.tally``)."""
        from costeer.cat.tally import tally

        return tally(self.blocks)

    @property
    def operations(self) -> tuple[Operation, ...]:
        return tuple(op for block in self.blocks for op in block.operations)

    def parameter(self, name: str) -> Parameter | None:
        for p in self.parameters:
            if p.name == name or p.variable == name:
                return p
        return None
