"""Where the swing foot may land relative to the stance foot: a polyhedron in (x, y, z, yaw).

As in the DRC planner, reachability is a convex set written in the stance foot's frame for a
left swing foot; a right swing foot uses its mirror image (y and yaw change sign). The (x, y)
part is a polygon ``A @ (dx, dy) <= b``; height and heading changes are intervals.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from costeer.humanoid.footsteps.types import Foot, FootPose, side_sign

__all__ = ["G1_REACHABILITY", "Reachability"]


@dataclass(frozen=True)
class Reachability:
    """Step limits of a biped, for a left swing foot in the right (stance) foot's frame."""

    A_xy: tuple[tuple[float, float], ...]
    b_xy: tuple[float, ...]
    dz_m: tuple[float, float]
    """Range of the swing sole's height above the stance sole [m]."""
    dyaw_rad: tuple[float, float]
    """Range of the swing foot's heading minus the stance foot's (left swing) [rad]."""
    nominal_width_m: float
    """Side-to-side distance of a relaxed stance [m]; steps are pulled towards it."""

    def halfplanes(self, swing: Foot) -> tuple[np.ndarray, np.ndarray]:
        """``(A, b)`` on (dx, dy) in the stance frame for the given swing foot (mirrored)."""
        return _halfplanes(self.A_xy, self.b_xy, side_sign(swing))

    def yaw_range(self, swing: Foot) -> tuple[float, float]:
        lo, hi = self.dyaw_rad
        return (lo, hi) if swing == "left" else (-hi, -lo)

    def allows(self, stance: FootPose, swing: FootPose, tol: float = 1e-6) -> bool:
        """Whether ``swing`` is a reachable step from ``stance`` (the other foot)."""
        c, s = np.cos(stance.yaw_rad), np.sin(stance.yaw_rad)
        d = np.array([[c, s], [-s, c]]) @ (swing.xy - stance.xy)
        A, b = self.halfplanes(swing.foot)
        dz = swing.z_m - stance.z_m
        lo, hi = self.yaw_range(swing.foot)
        dyaw = swing.yaw_rad - stance.yaw_rad
        return bool(np.all(A @ d <= b + tol) and self.dz_m[0] - tol <= dz <= self.dz_m[1] + tol
                    and lo - tol <= dyaw <= hi + tol)

    @property
    def radius_m(self) -> float:
        """The farthest a step can land from its stance foot [m] (the polygon's far vertex)."""
        return _radius(self.A_xy, self.b_xy)

    @property
    def max_reach_m(self) -> float:
        """An upper bound of the step's horizontal length (for the patch graph)."""
        return 0.6


@lru_cache(maxsize=32)
def _halfplanes(A_xy: tuple, b_xy: tuple, sign: float) -> tuple[np.ndarray, np.ndarray]:
    A = np.asarray(A_xy, dtype=float) * np.array([1.0, sign])
    b = np.asarray(b_xy, dtype=float)
    A.setflags(write=False)
    b.setflags(write=False)
    return A, b


@lru_cache(maxsize=32)
def _radius(A_xy: tuple, b_xy: tuple) -> float:
    A, b = np.asarray(A_xy, float), np.asarray(b_xy, float)
    best = 0.0
    for i in range(len(b)):
        for j in range(i + 1, len(b)):
            M = A[[i, j]]
            if abs(np.linalg.det(M)) < 1e-12:
                continue
            v = np.linalg.solve(M, b[[i, j]])
            if np.all(A @ v <= b + 1e-9):
                best = max(best, float(np.linalg.norm(v)))
    return best


G1_REACHABILITY = Reachability(
    # forward <= 0.25, back <= 0.15, width 0.18..0.34, the two outer-front/back corners cut
    A_xy=((1.0, 0.0), (-1.0, 0.0), (0.0, -1.0), (0.0, 1.0), (1.0, 1.0), (-1.0, 1.0)),
    b_xy=(0.25, 0.15, -0.18, 0.34, 0.55, 0.45),
    dz_m=(-0.12, 0.12),
    dyaw_rad=(-0.1, 0.4),
    nominal_width_m=0.24,
)
