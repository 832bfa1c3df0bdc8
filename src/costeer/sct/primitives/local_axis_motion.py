"""``local_axis_motion``: the person steers a 1-D translation along one axis of the target
frame (its pose taken when the state is entered) until the displacement reaches a threshold."""

from __future__ import annotations

from costeer.sct.model import ConstraintSpec, MappingSpec, TransitionSpec
from costeer.sct.primitives.base import GroundedOperation, Primitive, register


@register
class LocalAxisMotion(Primitive):
    name = "local_axis_motion"
    keywords = frozenset({"axis", "threshold", "speed"})

    def mapping(self, op: GroundedOperation) -> MappingSpec:
        axis = op.axis("axis", None)
        if axis is None:
            raise op.fail("keyword 'axis' is required (x, y, z, -x, -y or -z)")
        return MappingSpec("axis_1d", axis=axis, speed_mps=op.number("speed", 0.08,
                                                                      positive=True))

    def constraint(self, op: GroundedOperation) -> ConstraintSpec:
        return ConstraintSpec("line", op.axis("axis", None) or "z")

    def transition(self, op: GroundedOperation) -> TransitionSpec:
        return TransitionSpec("displacement", axis=op.axis("axis", None),
                              threshold=op.number("threshold", required=True, positive=True))
