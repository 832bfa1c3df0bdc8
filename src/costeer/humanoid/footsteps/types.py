"""Values of footstep planning: foot poses, stances, plans."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

__all__ = ["Foot", "FootPose", "FootstepPlan", "Stance", "other_foot", "side_sign"]

Foot = Literal["left", "right"]


def other_foot(foot: Foot) -> Foot:
    return "right" if foot == "left" else "left"


def side_sign(foot: Foot) -> float:
    """+1 for the left foot, -1 for the right: mirrors lateral offsets and yaw limits."""
    return 1.0 if foot == "left" else -1.0


@dataclass(frozen=True)
class FootPose:
    """Where a foot's sole stands: position of the sole frame and heading (level terrain)."""

    foot: Foot
    x_m: float
    y_m: float
    z_m: float
    yaw_rad: float
    patch: str = ""
    """Name of the terrain patch the whole sole lies on ("" when not checked)."""

    @property
    def xy(self) -> np.ndarray:
        return np.array([self.x_m, self.y_m])


@dataclass(frozen=True)
class Stance:
    """Both feet on the ground."""

    left: FootPose
    right: FootPose

    def foot(self, which: Foot) -> FootPose:
        return self.left if which == "left" else self.right

    @staticmethod
    def at(x_m: float, y_m: float, yaw_rad: float, width_m: float, z_m: float = 0.0) -> Stance:
        """Feet side by side, ``width_m`` apart, centred on (x, y) and facing ``yaw_rad``."""
        off = 0.5 * width_m * np.array([-np.sin(yaw_rad), np.cos(yaw_rad)])
        return Stance(FootPose("left", x_m + off[0], y_m + off[1], z_m, yaw_rad),
                      FootPose("right", x_m - off[0], y_m - off[1], z_m, yaw_rad))


@dataclass(frozen=True)
class FootstepPlan:
    """A footstep plan: the steps in order (feet alternate), and how well it meets the goal."""

    steps: tuple[FootPose, ...]
    start: Stance
    goal: Stance
    reached: bool
    """True when both feet end within the planner's tolerances of the goal."""
    cost: float
    """The optimisation's objective (goal error and step regularisation)."""
    position_error_m: float
    """Largest distance of a final foot from its goal [m]."""
    yaw_error_rad: float
    """Largest heading error of a final foot [rad]."""
    searched_n: tuple[int, ...] = ()
    """Step counts the search tried, in order."""

    @property
    def n_steps(self) -> int:
        return len(self.steps)

    def final_stance(self) -> Stance:
        feet = {"left": self.start.left, "right": self.start.right}
        for step in self.steps:
            feet[step.foot] = step
        return Stance(feet["left"], feet["right"])
