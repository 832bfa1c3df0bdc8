"""Gaze (cone) constraints: an axis of a robot frame points at a target within a cone.

For a camera this is "look at the object"; for a tool it is "approach along this direction".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from costeer.motion.constraints.base import Constraint, Window, check_window
from costeer.motion.frames import WORLD_FRAME, LinkFrame

if TYPE_CHECKING:
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["GazeConstraint"]

_ANGLE_MARGIN = 0.9


@dataclass(frozen=True)
class GazeConstraint(Constraint):
    """The ray from ``frame`` along ``axis`` passes within ``cone_half_angle_rad`` of a point."""

    kind: ClassVar[str] = "gaze"
    relaxable: ClassVar[bool] = True

    frame: LinkFrame
    target_m: tuple[float, float, float]
    """The point looked at, in ``reference`` coordinates [m]."""
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    """The gaze direction in ``frame`` coordinates (normalized when bound)."""
    reference: str = WORLD_FRAME
    cone_half_angle_rad: float = 0.05
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)

    def _axis_in_link(self) -> np.ndarray:
        a = np.asarray(self.axis, float)
        return self.frame.offset.rotation @ (a / np.linalg.norm(a))

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        from pydrake.multibody.inverse_kinematics import GazeTargetConstraint

        c = GazeTargetConstraint(model.plant, model.frame(self.frame.link),
                                 np.asarray(self.frame.offset.translation_m), self._axis_in_link(),
                                 model.frame(self.reference), np.asarray(self.target_m, float),
                                 _ANGLE_MARGIN * self.cone_half_angle_rad, model.context)
        prog.AddConstraint(c, q)

    def angle_rad(self, model: KinematicModel, q: np.ndarray) -> float:
        """Angle between the gaze ray and the direction to the target [rad]."""
        X = model.fk(q, self.frame, self.reference)
        a = np.asarray(self.axis, float)
        ray = X.rotation @ (a / np.linalg.norm(a))
        to_target = np.asarray(self.target_m, float) - X.translation_m
        n = np.linalg.norm(to_target)
        if n < 1e-12:
            return 0.0
        return math.acos(float(np.clip(ray @ to_target / n, -1.0, 1.0)))

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        return {"angle_rad": max(0.0, self.angle_rad(model, q) - self.cone_half_angle_rad)}

    def relaxed(self, position_m: float, angle_rad: float) -> GazeConstraint:
        return replace(self, cone_half_angle_rad=self.cone_half_angle_rad + angle_rad)
