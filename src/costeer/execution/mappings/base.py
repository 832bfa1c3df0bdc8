"""Input mappings: a normalised command becomes a displacement of the actuated frame.

A mapping only needs :meth:`InputMapping.displacement`; the pose update is assembled here.
Displacements are expressed in world coordinates: a translation [m] and a rotation vector
[rad] applied about a pivot point (the actuated frame's origin unless the mapping says
otherwise), so that a pouring mapping can turn a bottle about its tip.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np

from costeer.execution.command import Command, Shaping
from costeer.geometry import Pose, rotation_exp

__all__ = ["Displacement", "InputMapping", "MappingContext", "NoMotion"]

_ZERO = np.zeros(3)
_ZERO.setflags(write=False)


@dataclass(frozen=True, eq=False)
class MappingContext:
    """What a mapping may look at to turn a command into motion (all in world coordinates)."""

    T_w_actuated: Pose
    """Current set-point of the actuated frame."""
    T_w_target: Pose
    """The state's target frame (it defines the task axes)."""
    T_w_entry: Pose
    """Set-point of the actuated frame when the state was entered (path start)."""
    dt_s: float
    """Tick period [s]."""
    R_w_input: np.ndarray = field(default_factory=lambda: np.eye(3))
    """Rotation from the input frame (the user's) to the world; identity by default."""


@dataclass(frozen=True, eq=False)
class Displacement:
    """A small rigid motion for one tick, in world coordinates."""

    translation_m: np.ndarray = field(default_factory=lambda: _ZERO)
    """Translation of the pivot [m]."""
    rotation_rad: np.ndarray = field(default_factory=lambda: _ZERO)
    """Rotation vector [rad] (axis times angle), applied about ``pivot_m``."""
    pivot_m: np.ndarray | None = None
    """Point the rotation is about [m]; None means the actuated frame's origin."""

    @property
    def is_zero(self) -> bool:
        return not (np.any(self.translation_m) or np.any(self.rotation_rad))

    def apply(self, T_w_actuated: Pose) -> Pose:
        """The actuated frame's pose after this displacement."""
        if self.is_zero:
            return T_w_actuated
        p = T_w_actuated.translation_m
        dR = rotation_exp(self.rotation_rad)
        pivot = p if self.pivot_m is None else np.asarray(self.pivot_m, dtype=float)
        p_new = pivot + dR @ (p - pivot) + self.translation_m
        return Pose(dR @ T_w_actuated.rotation, p_new)


class InputMapping(ABC):
    """Maps a :class:`Command` to a :class:`Displacement` for one tick."""

    kind: str = "mapping"
    """Name as in SCT states (``"translation_3d"``, ``"axis_1d"`` ...)."""

    def __init__(self, shaping: Shaping | None = None):
        self.shaping = shaping or Shaping()

    @abstractmethod
    def displacement(self, command: Command, ctx: MappingContext) -> Displacement:
        """The motion this command asks for during one tick of ``ctx.dt_s``."""

    def axes_in_world(self, command: Command, ctx: MappingContext) -> np.ndarray:
        """The command's axes rotated into world coordinates (not yet shaped)."""
        return ctx.R_w_input @ command.axes

    def propose(self, command: Command, ctx: MappingContext) -> Pose:
        """The next set-point of the actuated frame, before constraints."""
        return self.displacement(command, ctx).apply(ctx.T_w_actuated)


class NoMotion(InputMapping):
    """The ``"none"`` mapping: the person waits (finger motions); the frame holds still."""

    kind = "none"

    def displacement(self, command: Command, ctx: MappingContext) -> Displacement:
        return Displacement()
