"""Joint-space constraints: tighter joint limits (or fixed joints) and linear equalities.

The model's own joint limits are always imposed; :class:`JointLimits` adds tighter ones, for
example to hold the non-arm joints of a humanoid at their current values.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from costeer.motion.constraints.base import Constraint, Window, check_window

if TYPE_CHECKING:
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["JointLimits", "LinearJointEquality"]


@dataclass(frozen=True)
class JointLimits(Constraint):
    """``lower[j] <= q[j] <= upper[j]`` for the named joints [rad or m]."""

    kind: ClassVar[str] = "joint_limits"

    lower: Mapping[str, float] = field(default_factory=dict)
    upper: Mapping[str, float] = field(default_factory=dict)
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)
        object.__setattr__(self, "lower", MappingProxyType(dict(self.lower)))
        object.__setattr__(self, "upper", MappingProxyType(dict(self.upper)))

    @classmethod
    def fixed(cls, values: Mapping[str, float], name: str = "",
              window: Window | None = None) -> JointLimits:
        """Hold joints at given values (a posture goal, or joints not allowed to move)."""
        return cls(lower=values, upper=values, name=name, window=window)

    def bounds(self, model: KinematicModel) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) per position of ``model``; unbounded joints get -inf / inf."""
        lo = np.full(model.nq, -math.inf)
        hi = np.full(model.nq, math.inf)
        for k, v in self.lower.items():
            lo[model.index(k)] = v
        for k, v in self.upper.items():
            hi[model.index(k)] = v
        return lo, hi

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        lo, hi = self.bounds(model)
        lo, hi = np.maximum(lo, model.lower), np.minimum(hi, model.upper)
        prog.AddBoundingBoxConstraint(lo, hi, q)

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        lo, hi = self.bounds(model)
        excess = np.maximum(np.maximum(lo - q, q - hi), 0.0)
        return {"joint": float(excess.max(initial=0.0))}


@dataclass(frozen=True)
class LinearJointEquality(Constraint):
    """``sum_j coefficients[j] * q[j] == value`` (e.g. left/right symmetry: ``q_l - q_r = 0``)."""

    kind: ClassVar[str] = "joint_equality"

    coefficients: Mapping[str, float]
    value: float = 0.0
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)
        object.__setattr__(self, "coefficients", MappingProxyType(dict(self.coefficients)))

    def _row(self, model: KinematicModel) -> np.ndarray:
        a = np.zeros(model.nq)
        for k, v in self.coefficients.items():
            a[model.index(k)] = v
        return a

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        prog.AddLinearEqualityConstraint(self._row(model).reshape(1, -1), [self.value], q)

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        return {"joint": abs(float(self._row(model) @ q) - self.value)}
