"""Swing-foot paths: lift, travel, set down, with continuous velocity and acceleration.

The sole rises to ``clearance`` above the higher of its start and end while barely moving
forward, travels at that height, and comes straight down, so it clears the edge of a step it
climbs. Each coordinate is a quintic "smootherstep" of its own sub-interval of the phase.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.humanoid.footsteps.types import Foot, FootPose

__all__ = ["SwingPath"]


def _smooth(s: float, a: float, b: float) -> tuple[float, float, float]:
    """Quintic 0 -> 1 over s in [a, b]: value, d/ds, d2/ds2."""
    if s <= a:
        return 0.0, 0.0, 0.0
    if s >= b:
        return 1.0, 0.0, 0.0
    w = b - a
    u = (s - a) / w
    return (u ** 3 * (10 - 15 * u + 6 * u * u), 30 * u * u * (1 - u) ** 2 / w,
            60 * u * (1 - u) * (1 - 2 * u) / (w * w))


@dataclass(frozen=True)
class SwingPath:
    foot: Foot
    start: FootPose
    end: FootPose
    clearance_m: float
    duration_s: float = 0.7

    def at(self, s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """Sole position, velocity, acceleration (world) and yaw at phase ``s`` in [0, 1]."""
        s = float(np.clip(s, 0.0, 1.0))
        p0 = np.array([self.start.x_m, self.start.y_m, self.start.z_m])
        p1 = np.array([self.end.x_m, self.end.y_m, self.end.z_m])
        top = max(p0[2], p1[2]) + self.clearance_m
        T = self.duration_s
        h, dh, ddh = _smooth(s, 0.2, 0.8)
        pos = p0 + h * (p1 - p0)
        vel = dh * (p1 - p0) / T
        acc = ddh * (p1 - p0) / T ** 2
        up, dup, ddup = _smooth(s, 0.0, 0.35)
        down, ddown, dddown = _smooth(s, 0.65, 1.0)
        pos[2] = p0[2] + up * (top - p0[2]) - down * (top - p1[2])
        vel[2] = (dup * (top - p0[2]) - ddown * (top - p1[2])) / T
        acc[2] = (ddup * (top - p0[2]) - dddown * (top - p1[2])) / T ** 2
        yaw = self.start.yaw_rad + h * (self.end.yaw_rad - self.start.yaw_rad)
        return pos, vel, acc, float(yaw)
