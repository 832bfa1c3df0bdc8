"""SCT state primitives, one file per operation type, registered by name on import."""

from costeer.sct.primitives import (  # noqa: F401  (importing registers them)
    local_axis_motion,
    move_fingers,
    reach_full_pose,
    reach_position,
    rotate_about,
    walk_to,
)
from costeer.sct.primitives.base import (
    COMMON_KEYWORDS,
    GroundedOperation,
    Primitive,
    known_operations,
    primitive,
    register,
)

__all__ = ["COMMON_KEYWORDS", "GroundedOperation", "Primitive", "known_operations",
           "primitive", "register"]
