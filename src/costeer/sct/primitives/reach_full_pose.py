"""``reach_full_pose``: the person starts/stops a point-to-point motion to the target pose."""

from __future__ import annotations

from costeer.sct.model import MappingSpec, TransitionSpec
from costeer.sct.primitives.base import GroundedOperation, Primitive, register


@register
class ReachFullPose(Primitive):
    name = "reach_full_pose"
    keywords = frozenset({"tolerance", "angle_tolerance", "speed"})

    def mapping(self, op: GroundedOperation) -> MappingSpec:
        return MappingSpec("path_start_stop", speed_mps=op.number("speed", 0.15, positive=True))

    def transition(self, op: GroundedOperation) -> TransitionSpec:
        return TransitionSpec(
            "pose_reached",
            tolerance_m=op.number("tolerance", 0.005, positive=True),
            angle_tolerance_rad=op.number("angle_tolerance", 0.05, positive=True),
        )
