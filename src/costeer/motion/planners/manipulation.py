"""The manipulation planner: "reach to this hand pose" from the current posture.

The goal becomes a pose constraint on the active end effector at the final time. Two modes
(DRC paper, section 4.2): the other end effectors held at their current poses over the whole
motion, or whole-body motion (``hold=()``). ``free_joints`` limits the motion to some joints
(e.g. one arm of a humanoid); the others stay where they are.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from costeer.geometry import Pose
from costeer.motion.constraints import JointLimits, PoseConstraint
from costeer.motion.constraints.base import Constraint
from costeer.motion.frames import WORLD_FRAME, LinkFrame, as_link_frame
from costeer.motion.planners.base import Planner

__all__ = ["ManipulationPlanner", "ReachRequest"]


@dataclass(frozen=True, eq=False)
class ReachRequest:
    """Reach ``target`` with ``frame`` from ``q_start``."""

    frame: LinkFrame
    target: Pose
    """``T_reference_target`` [m, rad]."""
    q_start: np.ndarray
    reference: str = WORLD_FRAME
    position_tol_m: float = 1e-3
    angle_tol_rad: float = 1e-2
    hold: tuple[LinkFrame, ...] = ()
    """End effectors kept at their start poses during the reach."""
    free_joints: tuple[str, ...] | None = None
    """Joints allowed to move; None: every active joint (whole body)."""
    duration_s: float | None = None


class ManipulationPlanner(Planner[ReachRequest]):
    """A smooth reach to an end-effector pose."""

    name = "manipulation"

    def constraints(self, request: ReachRequest) -> Sequence[Constraint]:
        q0 = self.start(request)
        cs: list[Constraint] = [PoseConstraint(
            as_link_frame(request.frame), request.target, request.reference,
            request.position_tol_m, request.angle_tol_rad, name="reach", window=(1.0, 1.0))]
        for k, frame in enumerate(request.hold):
            f = as_link_frame(frame)
            cs.append(PoseConstraint(f, self.model.fk(q0, f), WORLD_FRAME, 1e-3, 1e-2,
                                     name=f"hold_{f.link}" if k == 0 else f"hold_{f.link}_{k}"))
        if request.free_joints is not None:
            free = set(request.free_joints)
            for j in free:
                self.model.index(j)  # unknown names raise, listing the joints
            held = {n: float(q0[i]) for i, n in enumerate(self.model.position_names)
                    if self.model.active[i] and n not in free}
            if held:
                cs.append(JointLimits.fixed(held, name="held_joints"))
        return cs



