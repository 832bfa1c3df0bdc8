"""Planner classes (DRC paper, section 4.2): canonical requests in a few words.

``ManipulationPlanner`` (reach a hand pose; other end effectors held or whole body free),
``EndPosePlanner`` (a base placement together with the reach) and ``PosturePlanner`` (a joint
goal to a smooth trajectory). Whole-body and footstep planners come with a humanoid model and
subclass :class:`Planner` the same way.
"""

from costeer.motion.planners.base import MotionPlan, Planner
from costeer.motion.planners.end_pose import (
    EndPoseGoal,
    EndPosePlanner,
    EndPoseRequest,
    base_pose,
)
from costeer.motion.planners.manipulation import ManipulationPlanner, ReachRequest
from costeer.motion.planners.posture import PosturePlanner, PostureRequest

__all__ = [
    "EndPoseGoal",
    "EndPosePlanner",
    "EndPoseRequest",
    "ManipulationPlanner",
    "MotionPlan",
    "Planner",
    "PosturePlanner",
    "PostureRequest",
    "ReachRequest",
    "base_pose",
]
