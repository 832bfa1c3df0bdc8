"""Pure geometry: SE(3) poses and the active-constraint shapes of SCT states."""

from costeer.geometry.constraints import (
    Box,
    Cone,
    Constraint,
    Line,
    OrientationLimit,
    Plane,
    Sphere,
    Unconstrained,
)
from costeer.geometry.se3 import (
    Pose,
    angle_between_rotations,
    matrix_from_quat,
    matrix_from_rpy,
    quat_from_matrix,
    rotation_exp,
    rotation_log,
    rpy_from_matrix,
)

__all__ = [
    "Box",
    "Cone",
    "Constraint",
    "Line",
    "OrientationLimit",
    "Plane",
    "Pose",
    "Sphere",
    "Unconstrained",
    "angle_between_rotations",
    "matrix_from_quat",
    "matrix_from_rpy",
    "quat_from_matrix",
    "rotation_exp",
    "rotation_log",
    "rpy_from_matrix",
]
