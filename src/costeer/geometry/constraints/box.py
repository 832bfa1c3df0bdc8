"""Box constraint: the actuated frame stays inside an oriented box (a workspace region).

Also serves as the executor's workspace limit: a box in the robot base frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from costeer.geometry.constraints._position import PositionConstraint
from costeer.geometry.se3 import Pose

__all__ = ["Box"]


@dataclass(frozen=True, eq=False)
class Box(PositionConstraint):
    """Points whose coordinates in the box frame lie within ``+-half_extents_m``."""

    T_w_box: Pose
    """Pose of the box centre and axes in the world [m]."""
    half_extents_m: np.ndarray
    """Half sizes along the box's x, y, z [m], each >= 0."""

    kind = "box"

    def __post_init__(self) -> None:
        h = np.asarray(self.half_extents_m, dtype=float)
        if h.shape != (3,) or np.any(h < 0):
            raise ValueError(f"box half extents must be three values >= 0, got {h}")
        object.__setattr__(self, "half_extents_m", h)

    @classmethod
    def from_bounds(cls, lower_m: Sequence[float] | np.ndarray,
                    upper_m: Sequence[float] | np.ndarray) -> Box:
        """An axis-aligned box in world coordinates from its lower and upper corners [m]."""
        lo, hi = np.asarray(lower_m, dtype=float), np.asarray(upper_m, dtype=float)
        if np.any(hi < lo):
            raise ValueError(f"box upper corner {hi} is below its lower corner {lo}")
        return cls(Pose(np.eye(3), (lo + hi) / 2), (hi - lo) / 2)

    def project_point(self, p_w: np.ndarray) -> np.ndarray:
        R, c = self.T_w_box.rotation, self.T_w_box.translation_m
        local = R.T @ (np.asarray(p_w, dtype=float) - c)
        clipped = np.clip(local, -self.half_extents_m, self.half_extents_m)
        if np.array_equal(local, clipped):
            return np.asarray(p_w, dtype=float)
        on_box: np.ndarray = R @ clipped + c
        return on_box
