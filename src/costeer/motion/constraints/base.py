"""What every kinematic constraint is: a small frozen value that can bind itself to a program.

A constraint knows three things: how to add itself to a Drake ``MathematicalProgram`` on one
knot's configuration variables (:meth:`Constraint.bind`), how far a configuration violates it
in its own units (:meth:`Constraint.violations`, used to verify every solution instead of
trusting the solver's status), and how to print and save itself. Pose-like constraints are
also *relaxable* (DRC paper, Figure 9): :meth:`Constraint.relaxed` widens their tolerances.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Self

import numpy as np

from costeer.errors import MotionError
from costeer.geometry import Pose

if TYPE_CHECKING:
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["CHECK_SLACK", "Constraint", "Window", "in_window", "to_jsonable"]

Window = tuple[float, float]
"""A time window as fractions of the trajectory duration, ``0 <= start <= end <= 1``."""

CHECK_SLACK: Mapping[str, float] = {"m": 2e-5, "rad": 2e-4, "": 1e-5}
"""Slack per unit when verifying a solution: violations at or below it count as satisfied."""


def in_window(window: Window | None, s: float) -> bool:
    """True when normalized time ``s`` lies in ``window`` (None means always)."""
    if window is None:
        return True
    return window[0] - 1e-9 <= s <= window[1] + 1e-9


def to_jsonable(value: Any) -> Any:
    """Pose, arrays, tuples and nested dataclasses as JSON-friendly values."""
    if isinstance(value, Pose):
        return value.to_dict()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        d = {"type": type(value).__name__}
        d.update({f.name: to_jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)})
        return d
    if isinstance(value, np.ndarray):
        return [to_jsonable(v) for v in value.tolist()]
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


@dataclass(frozen=True)
class Constraint:
    """Base of the constraint library; subclasses implement ``bind`` and ``violations``."""

    kind: ClassVar[str] = "constraint"
    relaxable: ClassVar[bool] = False

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        """Add this constraint on configuration variables ``q`` of program ``prog``."""
        raise NotImplementedError

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        """How far ``q`` is outside the constraint, per named unit (``position_m``...); >= 0."""
        raise NotImplementedError

    # -- shared behaviour ---------------------------------------------------------------
    @property
    def label(self) -> str:
        """The constraint's name, or its kind when it has none."""
        return getattr(self, "name", "") or self.kind

    @property
    def window_(self) -> Window | None:
        return getattr(self, "window", None)

    def with_name(self, name: str) -> Self:
        """A copy with this name (every constraint class has ``name`` and ``window`` fields)."""
        changes: dict[str, object] = {"name": name}
        return dataclasses.replace(self, **changes)

    def with_window(self, window: Window | None) -> Self:
        """A copy active in this time window (``None``: the whole trajectory)."""
        changes: dict[str, object] = {"window": window}
        return dataclasses.replace(self, **changes)

    def satisfied(self, model: KinematicModel, q: np.ndarray) -> bool:
        """True when every violation is within :data:`CHECK_SLACK` of its unit."""
        return all(v <= CHECK_SLACK[_unit(k)] for k, v in self.violations(model, q).items())

    def relaxed(self, position_m: float, angle_rad: float) -> Constraint:
        """A copy with tolerances widened by these amounts (only for relaxable constraints)."""
        raise MotionError(f"constraint {self.label!r} ({self.kind}) cannot be relaxed")

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly description; ``type`` names the class."""
        return to_jsonable(self)

    def describe(self) -> str:
        return f"{self.kind} {self.label!r}"


def _unit(key: str) -> str:
    for unit in ("rad", "m"):
        if key.endswith("_" + unit):
            return unit
    return ""


def check_window(window: Window | None) -> None:
    if window is not None and not (0.0 <= window[0] <= window[1] <= 1.0):
        raise MotionError(f"time window {window} must satisfy 0 <= start <= end <= 1 "
                          "(fractions of the trajectory duration)")
