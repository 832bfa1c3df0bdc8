"""Orientation limit: the angle between an axis of the actuated frame and a reference is bounded.

The paper's example: while a bottle is carried or poured, its tilt (the angle between its
axis and the vertical) must stay below a limit so that it does not pour too fast. The
projection is the smallest rotation (geodesic angle) that brings the axis back to the limit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry.constraints.base import Constraint
from costeer.geometry.se3 import Pose, rotation_exp

__all__ = ["OrientationLimit"]


def _unit(v: np.ndarray, what: str) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v)
    if n < 1e-12:
        raise ValueError(f"{what} has zero length")
    unit: np.ndarray = v / n
    return unit


@dataclass(frozen=True, eq=False)
class OrientationLimit(Constraint):
    """Rotations ``R`` with ``angle(R @ axis_local, reference_w) <= max_angle_rad``."""

    axis_local: np.ndarray
    """The constrained axis in the actuated frame's own coordinates (unit)."""
    reference_w: np.ndarray
    """The reference direction in world coordinates (unit), e.g. ``[0, 0, 1]``."""
    max_angle_rad: float
    """Largest allowed angle, in [0, pi]."""

    kind = "orientation_limit"
    unit = "rad"

    def __post_init__(self) -> None:
        object.__setattr__(self, "axis_local", _unit(self.axis_local, "constrained axis"))
        object.__setattr__(self, "reference_w", _unit(self.reference_w, "reference direction"))
        if not 0.0 <= self.max_angle_rad <= np.pi:
            raise ValueError(f"orientation limit must be in [0, pi] rad, got {self.max_angle_rad}")

    def angle(self, pose: Pose) -> float:
        """Current angle [rad] between the constrained axis and the reference."""
        b = pose.rotation @ self.axis_local
        return float(np.arccos(np.clip(b @ self.reference_w, -1.0, 1.0)))

    def distance(self, pose: Pose) -> float:
        return max(0.0, self.angle(pose) - self.max_angle_rad)

    def project(self, pose: Pose) -> Pose:
        b = pose.rotation @ self.axis_local
        phi = float(np.arccos(np.clip(b @ self.reference_w, -1.0, 1.0)))
        if phi <= self.max_angle_rad:
            return pose
        n = np.cross(b, self.reference_w)
        s = np.linalg.norm(n)
        if s < 1e-12:  # axis opposite to the reference: any perpendicular turns it back
            helper = np.eye(3)[int(np.argmin(np.abs(b)))]
            n = np.cross(b, helper)
            s = np.linalg.norm(n)
        R_fix = rotation_exp(n / s * (phi - self.max_angle_rad))
        return Pose(R_fix @ pose.rotation, pose.translation_m)
