"""``reach_position``: the person steers the actuated frame in translation, optionally inside
a constraint defined by the target frame's axes (a cone on its Z axis, a line, a plane)."""

from __future__ import annotations

from costeer.sct.model import ConstraintSpec, MappingSpec, TransitionSpec
from costeer.sct.primitives.base import GroundedOperation, Primitive, register

CONSTRAINTS = ("none", "cone", "line", "plane", "box", "sphere")


@register
class ReachPosition(Primitive):
    name = "reach_position"
    keywords = frozenset({"use_constraint", "axis", "cone_angle", "tolerance",
                          "angle_tolerance", "speed", "radius", "half_extents", "shortfall"})

    def mapping(self, op: GroundedOperation) -> MappingSpec:
        return MappingSpec("translation_3d", speed_mps=op.number("speed", 0.10, positive=True))

    def constraint(self, op: GroundedOperation) -> ConstraintSpec:
        kind = op.choice("use_constraint", CONSTRAINTS, "none")
        axis = op.axis("axis", "z") or "z"
        params: dict[str, float] = {}
        if kind == "cone":
            params["half_angle_rad"] = op.number("cone_angle", 0.35, positive=True) or 0.35
        elif kind == "sphere":
            params["radius_m"] = op.number("radius", required=True, positive=True) or 0.0
        elif kind == "box":
            extents = op.keywords.get("half_extents")
            if (not isinstance(extents, tuple) or len(extents) != 3
                    or not all(isinstance(v, int | float) and v > 0 for v in extents)):
                raise op.fail("a box constraint needs half_extents = [hx, hy, hz] in metres",
                              "half_extents")
            params.update(hx_m=float(extents[0]), hy_m=float(extents[1]), hz_m=float(extents[2]))
        if "shortfall" in op.keywords:  # checked here; chosen by costeer.motion.shortfall
            shortfall = op.number("shortfall", 0.0)
            if shortfall < 0 or kind != "line":
                raise op.fail("shortfall (how far short of the target the line may stop, "
                              f"in metres) must be >= 0 on a line, got {shortfall!r} on a "
                              f"{kind!r} constraint", "shortfall")
        return ConstraintSpec(kind, axis, params)  # type: ignore[arg-type]

    def transition(self, op: GroundedOperation) -> TransitionSpec:
        return TransitionSpec(
            "position_reached",
            tolerance_m=op.number("tolerance", 0.005, positive=True),
            angle_tolerance_rad=op.number("angle_tolerance", 0.1, positive=True),
        )
