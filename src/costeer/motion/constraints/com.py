"""Centre of mass: its position in a box, and quasi-static balance.

Quasi-static balance (DRC paper, section 4.1) keeps the ground projection of the centre of
mass inside the support polygon: the convex hull of the contact points (feet, wheels), shrunk
by a safety margin. The whole-body planner passes the contact points at their planned poses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from costeer.errors import MotionError
from costeer.motion.constraints.base import Constraint, Window, check_window

if TYPE_CHECKING:
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["ComPositionConstraint", "QuasiStaticBalance", "support_halfplanes"]

_MARGIN_M = 2e-5


@dataclass(frozen=True)
class ComPositionConstraint(Constraint):
    """The robot's centre of mass in the world box ``[lower_m, upper_m]``."""

    kind: ClassVar[str] = "com_position"

    lower_m: tuple[float, float, float] = (-math.inf, -math.inf, -math.inf)
    upper_m: tuple[float, float, float] = (math.inf, math.inf, math.inf)
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        from pydrake.multibody.inverse_kinematics import ComPositionConstraint as DrakeCom

        r = prog.NewContinuousVariables(3, "com")
        lo = np.asarray(self.lower_m, float) + _MARGIN_M
        hi = np.asarray(self.upper_m, float) - _MARGIN_M
        prog.AddBoundingBoxConstraint(lo, hi, r)
        c = DrakeCom(model.plant, None, model.plant.world_frame(), model.context)
        prog.AddConstraint(c, np.concatenate([q, r]))
        prog.SetInitialGuess(r, model.com_w(model.nominal_q))

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        c = model.com_w(q)
        lo, hi = np.asarray(self.lower_m, float), np.asarray(self.upper_m, float)
        return {"com_m": float(np.linalg.norm(np.maximum(np.maximum(lo - c, c - hi), 0.0)))}


def support_halfplanes(points_xy: np.ndarray, margin_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, b) with ``A @ p <= b`` for the support polygon shrunk by ``margin_m``."""
    from scipy.spatial import ConvexHull

    pts = np.asarray(points_xy, float).reshape(-1, 2)
    if len(pts) < 3:
        raise MotionError(f"a support polygon needs at least 3 contact points, got {len(pts)}")
    hull = ConvexHull(pts)
    A = hull.equations[:, :2]  # unit outward normals
    b = -hull.equations[:, 2] - margin_m
    return A, b


@dataclass(frozen=True)
class QuasiStaticBalance(Constraint):
    """The CoM's ground projection inside the support polygon of ``support_xy_m`` (world)."""

    kind: ClassVar[str] = "quasi_static"

    support_xy_m: tuple[tuple[float, float], ...]
    """Contact points on the ground, world x, y [m]; their convex hull is the polygon."""
    margin_m: float = 0.02
    """The CoM stays at least this far inside every edge [m]."""
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)
        support_halfplanes(np.asarray(self.support_xy_m), self.margin_m)

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        from pydrake.multibody.inverse_kinematics import ComInPolyhedronConstraint

        A2, b = support_halfplanes(np.asarray(self.support_xy_m), self.margin_m + _MARGIN_M)
        A = np.zeros((len(b), 3))
        A[:, :2] = A2
        c = ComInPolyhedronConstraint(model.plant, None, model.plant.world_frame(), A,
                                      np.full(len(b), -math.inf), b, model.context)
        prog.AddConstraint(c, q)

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        A, b = support_halfplanes(np.asarray(self.support_xy_m), self.margin_m)
        c = model.com_w(q)[:2]
        return {"com_m": float(max(0.0, (A @ c - b).max()))}
