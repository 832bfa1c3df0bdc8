"""The end-pose planner: where to put the base so that a manipulation can be done.

Given time-indexed end-effector goals, it searches at once for a smooth manipulation
trajectory and one base placement held for the whole of it (DRC paper, section 4.2: "a
feasible constant standing posture"). For costeer's wheelchair robots the base is the
wheelchair's planar pose (x, y, yaw; build the model with ``planar_base=True``); for a
humanoid it would be the floating base and leg joints. The start knot is free: the plan
begins at the posture it finds, from which the robot then drives (or walks) there.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from costeer.errors import MotionError
from costeer.geometry import Pose
from costeer.motion.constraints import JointLimits, PoseConstraint
from costeer.motion.constraints.base import Constraint
from costeer.motion.frames import WORLD_FRAME, LinkFrame, as_link_frame
from costeer.motion.planners.base import MotionPlan, Planner
from costeer.motion.trajectory import TrajectoryOptions

if TYPE_CHECKING:
    from costeer.motion.model import KinematicModel

__all__ = ["EndPoseGoal", "EndPosePlanner", "EndPoseRequest", "base_pose"]


@dataclass(frozen=True)
class EndPoseGoal:
    """One end-effector goal at a time fraction of the manipulation (0: start, 1: end)."""

    frame: LinkFrame
    target: Pose
    at: float = 1.0
    position_tol_m: float = 1e-3
    angle_tol_rad: float = 1e-2


@dataclass(frozen=True, eq=False)
class EndPoseRequest:
    goals: tuple[EndPoseGoal, ...]
    q_start: np.ndarray
    """Current configuration: the base and arm start from (and stay close to) it."""
    base_joints: tuple[str, ...] = ("base_x", "base_y", "base_qz")
    base_range_m: float = 1.5
    """How far the base may move from its current place along x and y [m]."""
    duration_s: float | None = None


def base_pose(model: KinematicModel, q: np.ndarray, base_joints: Sequence[str]) -> Pose:
    """The planar base pose (x, y, yaw) in ``q``, as a pose of the base mount's frame."""
    x, y, yaw = (float(q[model.index(j)]) for j in base_joints)
    return Pose.from_xyz_rpy([x, y, 0.0], [0.0, 0.0, yaw])


class EndPosePlanner(Planner[EndPoseRequest]):
    """A base placement and the manipulation from it, solved together."""

    name = "end_pose"

    def constraints(self, request: EndPoseRequest) -> Sequence[Constraint]:
        missing = [j for j in request.base_joints if j not in self.model.position_names]
        if missing:
            raise MotionError(f"end-pose planning needs a movable base: joint {missing[0]!r} "
                              f"is not in the model (build it with planar_base=True); "
                              f"joints: {', '.join(self.model.position_names)}")
        q0 = self.start(request)
        cs: list[Constraint] = []
        for k, g in enumerate(request.goals):
            cs.append(PoseConstraint(as_link_frame(g.frame), g.target, WORLD_FRAME,
                                     g.position_tol_m, g.angle_tol_rad, name=f"goal_{k}",
                                     window=(g.at, g.at)))
        r = request.base_range_m
        lo = {j: float(q0[self.model.index(j)]) - r for j in request.base_joints[:2]}
        hi = {j: float(q0[self.model.index(j)]) + r for j in request.base_joints[:2]}
        cs.append(JointLimits(lower=lo, upper=hi, name="base_range"))
        return cs

    def trajectory_options(self, request: EndPoseRequest) -> TrajectoryOptions:
        base = super().trajectory_options(request)
        return replace(base, fix_start=False, constant_joints=tuple(request.base_joints))

    def plan(self, request: EndPoseRequest) -> MotionPlan:
        """The plan; ``base_pose(model, plan.q_final, request.base_joints)`` is the placement."""
        return super().plan(request)
