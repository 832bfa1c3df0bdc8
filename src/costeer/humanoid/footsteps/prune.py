"""Cheap necessary conditions that skip step counts and assignments that cannot reach."""

from __future__ import annotations

import numpy as np

from costeer.humanoid.footsteps.problem import FootstepProblem, wrap
from costeer.humanoid.footsteps.regions import project_onto
from costeer.humanoid.footsteps.types import Foot, FootPose

__all__ = ["chain_possible", "gaps", "may_reach"]


def may_reach(problem: FootstepProblem, stance0: FootPose, last_foot: Foot, n: int) -> bool:
    """A necessary condition: no step moves farther than the reach's radius or turns more."""
    reach = problem.reach
    turn = max(abs(v) for v in reach.dyaw_rad)
    goal = problem.goal.foot(last_foot)
    far = float(np.linalg.norm(goal.xy - stance0.xy))
    return far <= n * reach.radius_m + 1e-9 and \
        abs(wrap(goal.yaw_rad - stance0.yaw_rad)) <= n * turn + 1e-9


def gaps(path: tuple, start_xy: np.ndarray,
          finals: dict[int, np.ndarray]) -> dict[int, list[float]]:
    """Distances from the stance foot (key -1) and each final foothold to each path patch."""
    out = {}
    for key, xy in ((-1, start_xy), *finals.items()):
        out[key] = [float(np.linalg.norm(project_onto(np.asarray(p.vertices_xy_m, float), xy)
                                         - xy)) for p in path]
    return out


def chain_possible(assignment: tuple[int, ...], gaps: dict[int, list[float]],
                    radius: float) -> bool:
    """A necessary condition for an assignment: step i can get to its patch in i steps and
    from there to each final foothold in the steps left."""
    for i, k in enumerate(assignment):
        if gaps[-1][k] > (i + 1) * radius:
            return False
        for j, row in gaps.items():
            if j > i and row[k] > (j - i) * radius:
                return False
    return True
