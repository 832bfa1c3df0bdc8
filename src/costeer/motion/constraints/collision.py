"""Minimum distance between every pair of collision geometries (self and obstacles).

Uses Drake's smooth ``MinimumDistanceLowerBoundConstraint`` on the model's scene graph: robot
meshes (as convex hulls) and the obstacle primitives welded to the world. Pairs that already
overlap at the nominal posture are filtered when the model is built (see ``KinematicModel``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from costeer.errors import MotionError
from costeer.motion.constraints.base import Constraint, Window, check_window

if TYPE_CHECKING:
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["MinimumDistanceConstraint"]

_MARGIN_M = 1e-4


@dataclass(frozen=True)
class MinimumDistanceConstraint(Constraint):
    """Every unfiltered geometry pair at least ``min_m`` apart [m]."""

    kind: ClassVar[str] = "minimum_distance"

    min_m: float = 0.01
    influence_m: float = 0.05
    """Pairs farther than ``min_m + influence_m`` do not enter the constraint [m]."""
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        from pydrake.multibody.inverse_kinematics import MinimumDistanceLowerBoundConstraint

        if not model.has_collision_geometry():
            raise MotionError(f"robot {model.name!r} has no collision geometry: "
                              "a minimum-distance constraint needs it")
        c = MinimumDistanceLowerBoundConstraint(model.plant, self.min_m + _MARGIN_M,
                                                model.context, None, self.influence_m)
        prog.AddConstraint(c, q)

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        d, _a, _b = model.min_distance(q, self.min_m + self.influence_m)
        return {"distance_m": max(0.0, self.min_m - d)}

    def closest_pair(self, model: KinematicModel, q: np.ndarray) -> tuple[float, str, str]:
        return model.min_distance(q, self.min_m + self.influence_m)
