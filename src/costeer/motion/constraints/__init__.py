"""The constraint library of the IK and trajectory engine (DRC paper, section 4.1).

One family per file: joint limits and linear joint equalities (``joints``), end-effector
position, orientation and pose in the world or a robot frame (``pose``), gaze cones
(``gaze``), distance between frames (``distance``), centre of mass and quasi-static balance
(``com``) and minimum distance between collision geometries (``collision``).
"""

from costeer.motion.constraints.base import CHECK_SLACK, Constraint, Window, in_window
from costeer.motion.constraints.collision import MinimumDistanceConstraint
from costeer.motion.constraints.com import ComPositionConstraint, QuasiStaticBalance
from costeer.motion.constraints.distance import FrameDistanceConstraint
from costeer.motion.constraints.gaze import GazeConstraint
from costeer.motion.constraints.joints import JointLimits, LinearJointEquality
from costeer.motion.constraints.pose import (
    OrientationConstraint,
    PoseConstraint,
    PositionConstraint,
)

__all__ = [
    "CHECK_SLACK",
    "ComPositionConstraint",
    "Constraint",
    "FrameDistanceConstraint",
    "GazeConstraint",
    "JointLimits",
    "LinearJointEquality",
    "MinimumDistanceConstraint",
    "OrientationConstraint",
    "PoseConstraint",
    "PositionConstraint",
    "QuasiStaticBalance",
    "Window",
    "in_window",
]
