"""Cone constraint: the actuated frame stays inside a circular cone with its apex at the target.

Used to approach a small target (a button) from a safe direction: far from the apex the user
may move freely, and the closer the frame gets, the narrower the allowed region becomes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry.constraints._position import PositionConstraint
from costeer.geometry.constraints.base import axis_vector
from costeer.geometry.se3 import Pose

__all__ = ["Cone"]


@dataclass(frozen=True, eq=False)
class Cone(PositionConstraint):
    """Points ``p`` with ``angle(p - apex, axis) <= half_angle_rad``; the cone is convex."""

    apex_m: np.ndarray
    """Apex in world coordinates [m] (the target frame's origin)."""
    axis_w: np.ndarray
    """Unit direction of the cone's axis in world coordinates (the cone opens along it)."""
    half_angle_rad: float
    """Half opening angle, in (0, pi/2)."""

    kind = "cone"

    def __post_init__(self) -> None:
        a = np.asarray(self.axis_w, dtype=float)
        n = np.linalg.norm(a)
        if n < 1e-12:
            raise ValueError("cone axis has zero length")
        if not 0.0 < self.half_angle_rad < np.pi / 2:
            raise ValueError(f"cone half-angle must be in (0, pi/2) rad, got {self.half_angle_rad}")
        object.__setattr__(self, "axis_w", a / n)
        object.__setattr__(self, "apex_m", np.asarray(self.apex_m, dtype=float))

    @classmethod
    def from_frame(cls, T_w_target: Pose, axis: str, half_angle_rad: float) -> Cone:
        """The cone with its apex at the target origin, opening along the target's ``axis``."""
        return cls(T_w_target.translation_m, axis_vector(T_w_target, axis), half_angle_rad)

    def project_point(self, p_w: np.ndarray) -> np.ndarray:
        v = np.asarray(p_w, dtype=float) - self.apex_m
        h = float(v @ self.axis_w)
        radial = v - h * self.axis_w
        r = float(np.linalg.norm(radial))
        tan_a = np.tan(self.half_angle_rad)
        if r <= h * tan_a:
            return np.asarray(p_w, dtype=float)  # inside
        if r * tan_a <= -h:
            return self.apex_m.copy()  # in the polar cone: the apex is closest
        # onto the generator line in the plane of the axis and the point
        e_r = radial / r
        u = np.cos(self.half_angle_rad) * self.axis_w + np.sin(self.half_angle_rad) * e_r
        on_generator: np.ndarray = self.apex_m + float(v @ u) * u
        return on_generator
