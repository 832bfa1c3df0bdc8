"""Following a planned joint path at the rate whoever steers asks for.

A point-to-point state (``reach_full_pose``) with a planned motion
(:class:`costeer.motion.online.JointPath`) is still steered in the person's command space:
the state's :class:`~costeer.execution.mappings.PathStartStop` turns the command into a signed
rate (go, stop, back), ramped as before; the follower turns the rate into progress along the
path, braking so that it stops at either end without a jump, and gives the joint set-point
and the link pose there. A hand-over between sources changes nothing but who gives the rate.
"""

from __future__ import annotations

import math

import numpy as np

from costeer.geometry import Pose
from costeer.motion.online import JointPath

__all__ = ["PathFollower"]


class PathFollower:
    """Progress along a :class:`JointPath`, in seconds at full speed."""

    def __init__(self, path: JointPath, ramp_s: float):
        self.path = path
        self.ramp_s = ramp_s
        """Time the rate takes from 0 to full; it sets the braking distance too [s]."""
        self.t_s = 0.0
        self.done_s: float | None = None
        """Robot time when the end of the path was reached (None: not yet)."""

    def advance(self, rate: float, dt_s: float) -> tuple[np.ndarray, Pose]:
        """Move by ``rate`` (fraction of full speed, negative: back) for ``dt_s``."""
        remaining = self.path.duration_s - self.t_s if rate > 0 else self.t_s
        if self.ramp_s > 0:  # brake into the ends: stopping distance r^2 ramp_s / 2
            limit = math.sqrt(max(2.0 * remaining / self.ramp_s, 0.0))
            rate = float(np.clip(rate, -limit, limit))
        step = rate * dt_s
        if abs(step) >= remaining - 1e-9 and abs(rate) > 0:
            step = math.copysign(remaining, rate)
        self.t_s = min(max(self.t_s + step, 0.0), self.path.duration_s)
        return self.path.at(self.t_s)

    @property
    def at_end(self) -> bool:
        return self.t_s >= self.path.duration_s - 1e-9

    def here(self) -> tuple[np.ndarray, Pose]:
        return self.path.at(self.t_s)
