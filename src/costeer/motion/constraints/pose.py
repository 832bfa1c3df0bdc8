"""End-effector position, orientation and pose, in the world or in a robot frame.

Positions are bounded in a box expressed in the *target* frame: equal bounds make a bilateral
(equality) constraint, infinite ones a one-sided constraint (e.g. "the hand above the table":
``lower_m=(-inf, -inf, 0)``). Orientation is bounded by the angle to the target rotation.

The solver is handed slightly tighter bounds than the ones stated here (a few 1e-5 m, 80 % of
an angle), so the configuration it returns satisfies the stated bounds themselves, which
every solution is checked against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from costeer.geometry import Pose, angle_between_rotations
from costeer.motion.constraints.base import Constraint, Window, check_window
from costeer.motion.frames import WORLD_FRAME, LinkFrame

if TYPE_CHECKING:
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["OrientationConstraint", "PoseConstraint", "PositionConstraint"]

_INF = math.inf
_POSITION_MARGIN_M = 5e-5
_ANGLE_MARGIN = 0.8


def _drake_rigid(pose: Pose) -> RigidTransform:
    from pydrake.math import RigidTransform, RotationMatrix

    return RigidTransform(RotationMatrix(np.asarray(pose.rotation)), np.asarray(pose.translation_m))


def _drake_rotation(R: np.ndarray) -> RotationMatrix:
    from pydrake.math import RotationMatrix

    return RotationMatrix(np.asarray(R))


def _box_for_solver(lower: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    width = np.where(np.isfinite(upper - lower), upper - lower, _INF)
    margin = np.minimum(_POSITION_MARGIN_M, width / 4.0)
    return lower + margin, upper - margin


def _box_excess_m(p: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> float:
    excess = np.maximum(np.maximum(lower - p, p - upper), 0.0)
    return float(np.linalg.norm(excess))


def _bind_position(model: KinematicModel, prog: MathematicalProgram, q: np.ndarray,
                   frame: LinkFrame, reference: str, target: Pose, lower: np.ndarray,
                   upper: np.ndarray) -> None:
    from pydrake.multibody.inverse_kinematics import PositionConstraint as DrakePosition

    lo, hi = _box_for_solver(lower, upper)
    c = DrakePosition(model.plant, model.frame(reference), _drake_rigid(target), lo, hi,
                      model.frame(frame.link), np.asarray(frame.offset.translation_m),
                      model.context)
    prog.AddConstraint(c, q)


def _bind_orientation(model: KinematicModel, prog: MathematicalProgram, q: np.ndarray,
                      frame: LinkFrame, reference: str, target: Pose, angle_tol_rad: float) -> None:
    from pydrake.multibody.inverse_kinematics import OrientationConstraint as DrakeOrientation

    c = DrakeOrientation(model.plant, model.frame(reference), _drake_rotation(target.rotation),
                         model.frame(frame.link), _drake_rotation(frame.offset.rotation),
                         _ANGLE_MARGIN * angle_tol_rad, model.context)
    prog.AddConstraint(c, q)


@dataclass(frozen=True)
class PositionConstraint(Constraint):
    """The origin of ``frame`` inside a box around ``target`` (box axes: the target's axes)."""

    kind: ClassVar[str] = "position"
    relaxable: ClassVar[bool] = True

    frame: LinkFrame
    target: Pose
    """``T_reference_target``; only its translation matters when the box is a cube."""
    reference: str = WORLD_FRAME
    """``world``, ``robot`` (the robot's root) or a link name."""
    lower_m: tuple[float, float, float] = (-1e-3, -1e-3, -1e-3)
    """Lower box bounds in target coordinates [m]; ``-inf`` for one-sided."""
    upper_m: tuple[float, float, float] = (1e-3, 1e-3, 1e-3)
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        _bind_position(model, prog, q, self.frame, self.reference, self.target,
                       np.asarray(self.lower_m, float), np.asarray(self.upper_m, float))

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        p = self.target.inverse().transform_point(
            model.fk(q, self.frame, self.reference).translation_m)
        return {"position_m": _box_excess_m(p, np.asarray(self.lower_m), np.asarray(self.upper_m))}

    def relaxed(self, position_m: float, angle_rad: float) -> PositionConstraint:
        lo, hi, d = self.lower_m, self.upper_m, position_m
        return replace(self, lower_m=(lo[0] - d, lo[1] - d, lo[2] - d),
                       upper_m=(hi[0] + d, hi[1] + d, hi[2] + d))


@dataclass(frozen=True)
class OrientationConstraint(Constraint):
    """The rotation of ``frame`` within ``angle_tol_rad`` of the target's rotation."""

    kind: ClassVar[str] = "orientation"
    relaxable: ClassVar[bool] = True

    frame: LinkFrame
    target: Pose
    """``T_reference_target``; only its rotation is used."""
    reference: str = WORLD_FRAME
    angle_tol_rad: float = 1e-2
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        _bind_orientation(model, prog, q, self.frame, self.reference, self.target,
                          self.angle_tol_rad)

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        R = model.fk(q, self.frame, self.reference).rotation
        angle = angle_between_rotations(R, self.target.rotation)
        return {"angle_rad": max(0.0, angle - self.angle_tol_rad)}

    def relaxed(self, position_m: float, angle_rad: float) -> OrientationConstraint:
        return replace(self, angle_tol_rad=self.angle_tol_rad + angle_rad)


@dataclass(frozen=True)
class PoseConstraint(Constraint):
    """Position (a cube of half-size ``position_tol_m``) and orientation of ``frame`` at once."""

    kind: ClassVar[str] = "pose"
    relaxable: ClassVar[bool] = True

    frame: LinkFrame
    target: Pose
    """``T_reference_target`` [m, rad]."""
    reference: str = WORLD_FRAME
    position_tol_m: float = 1e-3
    """Half-size of the position box along each target axis [m]."""
    angle_tol_rad: float = 1e-2
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        t = np.full(3, self.position_tol_m)
        _bind_position(model, prog, q, self.frame, self.reference, self.target, -t, t)
        _bind_orientation(model, prog, q, self.frame, self.reference, self.target,
                          self.angle_tol_rad)

    def errors(self, model: KinematicModel, q: np.ndarray) -> tuple[float, float]:
        """(distance [m], angle [rad]) of ``frame`` from the target at ``q``."""
        return model.fk(q, self.frame, self.reference).distance_to(self.target)

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        X = model.fk(q, self.frame, self.reference)
        p = self.target.inverse().transform_point(X.translation_m)
        t = np.full(3, self.position_tol_m)
        angle = angle_between_rotations(X.rotation, self.target.rotation)
        return {"position_m": _box_excess_m(p, -t, t),
                "angle_rad": max(0.0, angle - self.angle_tol_rad)}

    def relaxed(self, position_m: float, angle_rad: float) -> PoseConstraint:
        return replace(self, position_tol_m=self.position_tol_m + position_m,
                       angle_tol_rad=self.angle_tol_rad + angle_rad)
