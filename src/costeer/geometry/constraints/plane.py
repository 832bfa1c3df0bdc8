"""Plane constraint: the actuated frame stays in a plane through the target.

Used for sweeping motions (pushing a door shut at a constant height): two directions stay
free, the third (the plane's normal) is locked.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry.constraints._position import PositionConstraint
from costeer.geometry.constraints.base import axis_vector
from costeer.geometry.se3 import Pose

__all__ = ["Plane"]


@dataclass(frozen=True, eq=False)
class Plane(PositionConstraint):
    """Points ``p`` with ``(p - origin) . normal == 0``."""

    origin_m: np.ndarray
    """A point of the plane in world coordinates [m] (the target frame's origin)."""
    normal_w: np.ndarray
    """Unit normal of the plane in world coordinates."""

    kind = "plane"

    def __post_init__(self) -> None:
        n_vec = np.asarray(self.normal_w, dtype=float)
        n = np.linalg.norm(n_vec)
        if n < 1e-12:
            raise ValueError("plane normal has zero length")
        object.__setattr__(self, "normal_w", n_vec / n)
        object.__setattr__(self, "origin_m", np.asarray(self.origin_m, dtype=float))

    @classmethod
    def from_frame(cls, T_w_target: Pose, normal_axis: str) -> Plane:
        """The plane through the target origin whose normal is the target's ``normal_axis``."""
        return cls(T_w_target.translation_m, axis_vector(T_w_target, normal_axis))

    def project_point(self, p_w: np.ndarray) -> np.ndarray:
        p = np.asarray(p_w, dtype=float)
        on_plane = p - float((p - self.origin_m) @ self.normal_w) * self.normal_w
        return np.asarray(on_plane, dtype=float)
