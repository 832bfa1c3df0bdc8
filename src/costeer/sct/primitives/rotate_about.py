"""``rotate_about`` (beyond the paper's four): a coupled mapping where the person's
translation input drives a rotation of the actuated frame about an axis of the target frame,
as when pouring from a bottle; ``tilt_limit`` is an orientation limit on that rotation."""

from __future__ import annotations

from costeer.sct.model import ConstraintSpec, MappingSpec, TransitionSpec
from costeer.sct.primitives.base import GroundedOperation, Primitive, register


@register
class RotateAbout(Primitive):
    name = "rotate_about"
    keywords = frozenset({"axis", "threshold", "tilt_limit", "angular_speed"})

    def mapping(self, op: GroundedOperation) -> MappingSpec:
        return MappingSpec("coupled_rotation", axis=op.axis("axis", "x"),
                           angular_speed_radps=op.number("angular_speed", 0.4, positive=True)
                           or 0.4)

    def constraint(self, op: GroundedOperation) -> ConstraintSpec:
        limit = op.number("tilt_limit", None, positive=True)
        if limit is None:
            return ConstraintSpec("none")
        return ConstraintSpec("orientation_limit", "z", {"max_angle_rad": limit})

    def transition(self, op: GroundedOperation) -> TransitionSpec:
        threshold = op.number("threshold", required=True, positive=True)
        limit = op.number("tilt_limit", None, positive=True)
        if limit is not None and threshold is not None and threshold > limit:
            raise op.fail(f"threshold {threshold} rad exceeds tilt_limit {limit} rad: the state "
                          "could never be left", "threshold")
        return TransitionSpec("angle_reached", axis=op.axis("axis", "x"), threshold=threshold)
