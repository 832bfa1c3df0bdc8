"""What a footstep planner is asked: the problem, its weights, and small angle helpers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.humanoid.footsteps.reachability import G1_REACHABILITY, Reachability
from costeer.humanoid.footsteps.types import Stance
from costeer.humanoid.g1 import G1
from costeer.humanoid.terrain import Terrain

__all__ = ["W_GOAL", "W_STEP", "W_YAW_REF", "FootstepProblem", "wrap"]

W_GOAL = 1000.0
"""Weight of a final foot's squared distance to its goal [1/m^2]."""
W_STEP = 1.0
"""Weight of a step's squared deviation from the relaxed stance offset [1/m^2]."""
W_YAW_REF = 0.1


def wrap(a: float) -> float:
    """An angle in [-pi, pi) [rad]."""
    return float((a + np.pi) % (2 * np.pi) - np.pi)


@dataclass(frozen=True)
class FootstepProblem:
    """What to plan: a terrain, where the feet are, where they should end."""

    terrain: Terrain
    start: Stance
    goal: Stance
    reach: Reachability = G1_REACHABILITY
    sole_corners_m: tuple[tuple[float, float], ...] = G1.sole_corners_m
    margin_m: float = 0.01
    """Distance the sole keeps from its patch's edges [m]."""
    position_tol_m: float = 0.01
    yaw_tol_rad: float = 0.02
