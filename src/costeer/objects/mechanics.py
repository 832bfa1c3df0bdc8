"""What a template says beyond geometry: mechanisms, facts, supports and regions.

Numeric fields are :class:`~costeer.objects.expr.Expr` values as loaded and floats once
resolved (``Num`` in :mod:`costeer.objects.model`); a fact's ``holds`` stays a condition,
evaluated against measurements (:mod:`costeer.objects.state`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from costeer.objects.expr import Expr

__all__ = ["Detent", "FactRule", "Latch", "Region", "StartState", "Support"]

Num = float | Expr


def _frozen(d: Mapping[str, Any] | None) -> Mapping[str, Any]:
    return MappingProxyType(dict(d or {}))


@dataclass(frozen=True)
class Latch:
    """A catch that pins ``joint`` at 0 until ``release`` has travelled ``release_at``.

    Engaged, it lets go when the release joint reaches ``release_at``; released, it catches
    again once ``joint`` has opened past ``arm_above`` and come back below ``catch_below``
    with the release joint back below ``rearm_below``.
    """

    name: str
    joint: str
    release: str
    release_at: Num
    rearm_below: Num
    arm_above: Num
    catch_below: Num
    kind: str = "latch"


@dataclass(frozen=True)
class Detent:
    """A joint position that holds: within ``width`` of ``at``, a force pulls it there.

    The force rises linearly to ``force`` at ``width / 2`` and falls back to 0 at ``width``
    (a bump the hand must push over) [N or N m].
    """

    name: str
    joint: str
    at: Num
    width: Num
    force: Num
    kind: str = "detent"


@dataclass(frozen=True)
class StartState:
    """Joint positions and mechanism states to start from."""

    joints: Mapping[str, Num] = field(default_factory=dict)
    mechanisms: Mapping[str, bool] = field(default_factory=dict)
    """Latch name -> engaged."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "joints", _frozen(self.joints))
        object.__setattr__(self, "mechanisms", _frozen(self.mechanisms))


@dataclass(frozen=True)
class FactRule:
    """A fact ``(predicate INSTANCE)`` read from the physics, and what it means at the start."""

    predicate: str
    holds: Expr
    """A condition over joint positions, latch states (1 engaged) and parameters."""
    if_true: StartState = field(default_factory=StartState)
    if_false: StartState = field(default_factory=StartState)


@dataclass(frozen=True)
class Support:
    """A horizontal surface of a link that free objects rest on: ``(on OBJECT INSTANCE)``."""

    name: str
    link: str
    x_m: tuple[Num, Num]
    y_m: tuple[Num, Num]
    z_m: Num
    tolerance_m: Num = 0.01
    max_tilt_rad: Num | None = None
    """An object tilted more than this does not rest on it; None: any tilt."""


@dataclass(frozen=True)
class Region:
    """A named box of a link's space (a cavity), e.g. for "inside" queries."""

    name: str
    link: str
    min_m: tuple[Num, Num, Num]
    max_m: tuple[Num, Num, Num]
