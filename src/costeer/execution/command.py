"""The normalised command space shared by people, the Automaton and scripts.

A command is what a 3-D joystick gives: three axes in [-1, 1] expressed in the *input
frame* (by default the user's frame, which is the world frame: +X ahead, +Y left, +Z up) and
a set of pressed buttons. Every source produces these values, so an input mapping never
knows, and never needs to know, who is steering.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["BUTTONS", "Command", "Shaping"]

BUTTONS = frozenset({"go", "back", "autonomy", "manual", "stop"})
"""Buttons a source may press: ``go``/``back`` start a path motion forwards/backwards,
``autonomy``/``manual`` ask the arbiter to hand over, ``stop`` holds the robot still."""


@dataclass(frozen=True, eq=False)
class Command:
    """One sample of a command source at time ``time_s``."""

    axes: np.ndarray
    """Three axes, each clipped to [-1, 1], in the input frame (read-only copy)."""
    buttons: frozenset[str] = field(default_factory=frozenset)
    """Pressed buttons (see :data:`BUTTONS`)."""
    time_s: float = 0.0
    """When the command was produced [s], on the executor's clock; used for staleness."""

    def __post_init__(self) -> None:
        a = np.clip(np.asarray(self.axes, dtype=float).reshape(3), -1.0, 1.0)
        if not np.all(np.isfinite(a)):
            a = np.zeros(3)
        a.setflags(write=False)
        object.__setattr__(self, "axes", a)
        object.__setattr__(self, "buttons", frozenset(self.buttons))
        unknown = self.buttons - BUTTONS
        if unknown:
            raise ValueError(f"unknown buttons {sorted(unknown)}; valid: {sorted(BUTTONS)}")

    @classmethod
    def zero(cls, time_s: float = 0.0) -> Command:
        return cls(np.zeros(3), frozenset(), time_s)

    def pressed(self, button: str) -> bool:
        return button in self.buttons


@dataclass(frozen=True)
class Shaping:
    """Deadband and velocity scaling: how far the stick must move, how fast full stick goes."""

    deadband: float = 0.05
    """Stick magnitudes below this fraction of full scale give no motion (sensor noise, tremor)."""
    max_speed_m_s: float = 0.12
    """Translation speed at full stick [m/s]."""
    max_rate_rad_s: float = 0.6
    """Rotation rate at full stick [rad/s]."""

    def __post_init__(self) -> None:
        if not 0.0 <= self.deadband < 1.0:
            raise ValueError(f"deadband must be in [0, 1), got {self.deadband}")
        if self.max_speed_m_s <= 0 or self.max_rate_rad_s <= 0:
            raise ValueError("max_speed_m_s and max_rate_rad_s must be > 0")

    def shape(self, value: np.ndarray) -> np.ndarray:
        """Remove the deadband from a vector (or scalar) and rescale to keep full range.

        The magnitude ``m`` becomes ``(m - deadband) / (1 - deadband)`` (0 below the deadband)
        and is clipped to 1; the direction is kept.
        """
        v = np.asarray(value, dtype=float)
        m = float(np.linalg.norm(v))
        if m <= self.deadband:
            return np.zeros_like(v)
        scaled = min(1.0, (m - self.deadband) / (1.0 - self.deadband))
        return v * (scaled / m)

    def unshape(self, value: np.ndarray) -> np.ndarray:
        """The raw stick value whose :meth:`shape` is ``value`` (magnitude <= 1).

        The Automaton uses it to ask for an exact speed in the person's command space.
        """
        v = np.asarray(value, dtype=float)
        m = float(np.linalg.norm(v))
        if m < 1e-12:
            return np.zeros_like(v)
        raw = self.deadband + (1.0 - self.deadband) * min(m, 1.0)
        return v * (raw / m)
