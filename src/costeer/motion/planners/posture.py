"""The posture planner: a joint-space goal to a smooth trajectory (DRC paper, section 4.2).

Useful to move to a scripted configuration (home, a tucked arm before moving through a
doorway). The goal is a joint constraint at the final time; the smoothness costs shape the
motion in between.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from costeer.motion.constraints import JointLimits
from costeer.motion.constraints.base import Constraint
from costeer.motion.planners.base import Planner

__all__ = ["PosturePlanner", "PostureRequest"]


@dataclass(frozen=True, eq=False)
class PostureRequest:
    """Move from ``q_start`` to the joint values in ``goal`` (other joints: free, nominal)."""

    goal: Mapping[str, float]
    q_start: np.ndarray
    duration_s: float | None = None


class PosturePlanner(Planner[PostureRequest]):
    """A smooth joint-space move."""

    name = "posture"

    def constraints(self, request: PostureRequest) -> Sequence[Constraint]:
        return [JointLimits.fixed(dict(request.goal), name="posture_goal", window=(1.0, 1.0))]
