"""Footstep planning: reachability, terrain patches, a fixed-N search over N = 1..10."""

from costeer.humanoid.footsteps.planner import FootstepPlanner, FootstepProblem
from costeer.humanoid.footsteps.qp import QP, QPResult, solve_daqp, solve_drake
from costeer.humanoid.footsteps.reachability import G1_REACHABILITY, Reachability
from costeer.humanoid.footsteps.sample import random_steps, sole_patch
from costeer.humanoid.footsteps.types import Foot, FootPose, FootstepPlan, Stance

__all__ = [
    "G1_REACHABILITY",
    "QP",
    "Foot",
    "FootPose",
    "FootstepPlan",
    "FootstepPlanner",
    "FootstepProblem",
    "QPResult",
    "Reachability",
    "Stance",
    "random_steps",
    "sole_patch",
    "solve_daqp",
    "solve_drake",
]
