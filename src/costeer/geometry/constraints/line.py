"""Line constraint: the actuated frame moves only along a line through the target.

Used for the last centimetres of a push or an insertion: only the motion along the target's
axis remains, so a person's sideways error cannot miss the button or hit the rim.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry.constraints._position import PositionConstraint
from costeer.geometry.constraints.base import axis_vector
from costeer.geometry.se3 import Pose

__all__ = ["Line"]


@dataclass(frozen=True, eq=False)
class Line(PositionConstraint):
    """Points ``origin + s * direction`` for every real ``s``."""

    origin_m: np.ndarray
    """A point of the line in world coordinates [m] (the target frame's origin)."""
    direction_w: np.ndarray
    """Unit direction of the line in world coordinates."""

    kind = "line"

    def __post_init__(self) -> None:
        d = np.asarray(self.direction_w, dtype=float)
        n = np.linalg.norm(d)
        if n < 1e-12:
            raise ValueError("line direction has zero length")
        object.__setattr__(self, "direction_w", d / n)
        object.__setattr__(self, "origin_m", np.asarray(self.origin_m, dtype=float))

    @classmethod
    def from_frame(cls, T_w_target: Pose, axis: str) -> Line:
        """The line through the target origin along the target's ``axis``."""
        return cls(T_w_target.translation_m, axis_vector(T_w_target, axis))

    def project_point(self, p_w: np.ndarray) -> np.ndarray:
        v = np.asarray(p_w, dtype=float) - self.origin_m
        p = self.origin_m + float(v @ self.direction_w) * self.direction_w
        return np.asarray(p, dtype=float)
