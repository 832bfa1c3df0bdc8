"""``move_fingers``: the robot moves the fingers to the target configuration; the person waits."""

from __future__ import annotations

from costeer.sct.model import MappingSpec, TransitionSpec
from costeer.sct.primitives.base import GroundedOperation, Primitive, register


@register
class MoveFingers(Primitive):
    name = "move_fingers"
    target_kinds = frozenset({"fingers"})
    needs_frame = False
    default_timeout_s = 10.0

    def mapping(self, op: GroundedOperation) -> MappingSpec:
        return MappingSpec("none")

    def transition(self, op: GroundedOperation) -> TransitionSpec:
        return TransitionSpec("fingers_done")
