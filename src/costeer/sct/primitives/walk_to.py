"""``walk_to``: a humanoid walks until its feet stand on the target stance frame.

The target is a stance frame of an object (the table template's ``stance_front``: on the
floor where the midpoint of the feet should end, +X the heading to face). The executor plans
footsteps from the measured feet to that stance and walks them; in supervised autonomy the
planned steps are approved first, in shared control the person steers the walking goal
(forward, sideways, turn) and the steps are replanned as it moves. The state is left when
both feet stand within ``tolerance`` of the stance (and ``angle_tolerance`` of its heading).
"""

from __future__ import annotations

from costeer.sct.model import MappingSpec, TransitionSpec
from costeer.sct.primitives.base import GroundedOperation, Primitive, register


@register
class WalkTo(Primitive):
    name = "walk_to"
    keywords = frozenset({"tolerance", "angle_tolerance", "max_steps", "speed"})
    needs_frame = False
    default_timeout_s = 120.0

    def mapping(self, op: GroundedOperation) -> MappingSpec:
        if op.motion_ref is not None:
            raise op.fail("the motion reference of 'walk_to' is the robot itself (rob), "
                          "not one of its frames")
        steps = op.number("max_steps", 10, positive=True)
        if steps != int(steps) or steps > 20:
            raise op.fail(f"max_steps must be a whole number of steps up to 20, got {steps:g}",
                          "max_steps")
        return MappingSpec("walk_goal", speed_mps=op.number("speed", 0.3, positive=True))

    def transition(self, op: GroundedOperation) -> TransitionSpec:
        return TransitionSpec(
            "stance_reached",
            tolerance_m=op.number("tolerance", 0.05, positive=True),
            angle_tolerance_rad=op.number("angle_tolerance", 0.1, positive=True),
            threshold=op.number("max_steps", 10, positive=True),
        )
