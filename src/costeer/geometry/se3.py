"""Rigid transforms in SE(3) as small frozen values.

Conventions (see ``docs/conventions.md``): positions in metres, angles in radians,
quaternions ordered ``wxyz`` (as MuJoCo, Drake and the world format), roll-pitch-yaw as
fixed-axis XYZ (``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``). A pose named ``T_ab`` maps
coordinates in frame ``b`` to frame ``a`` ("a from b"); ``T_wa @ T_ab == T_wb``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Pose",
    "angle_between_rotations",
    "matrix_from_quat",
    "matrix_from_rpy",
    "quat_from_matrix",
    "rotation_exp",
    "rotation_log",
    "rpy_from_matrix",
]


def _frozen(array: np.ndarray) -> np.ndarray:
    out = np.array(array, dtype=float, copy=True)
    out.setflags(write=False)
    return out


def matrix_from_rpy(rpy: Sequence[float]) -> np.ndarray:
    """Rotation matrix of fixed-axis XYZ roll, pitch, yaw [rad]."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def rpy_from_matrix(R: np.ndarray) -> np.ndarray:
    """Fixed-axis XYZ roll, pitch, yaw [rad] of a rotation matrix (pitch in [-pi/2, pi/2])."""
    R = np.asarray(R, dtype=float)
    sp = -R[2, 0]
    pitch = np.arcsin(np.clip(sp, -1.0, 1.0))
    if abs(sp) < 1.0 - 1e-9:
        roll = np.arctan2(R[2, 1], R[2, 2])
        yaw = np.arctan2(R[1, 0], R[0, 0])
    else:  # gimbal lock: put everything into yaw
        roll = 0.0
        yaw = np.arctan2(-R[0, 1], R[1, 1])
    return np.array([roll, pitch, yaw])


def matrix_from_quat(quat_wxyz: Sequence[float]) -> np.ndarray:
    """Rotation matrix of a (not necessarily unit) quaternion ``wxyz``."""
    q = np.asarray(quat_wxyz, dtype=float)
    n = np.linalg.norm(q)
    if n < 1e-12:
        raise ValueError("quaternion has zero norm")
    w, x, y, z = q / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_matrix(R: np.ndarray) -> np.ndarray:
    """Unit quaternion ``wxyz`` with ``w >= 0`` of a rotation matrix."""
    R = np.asarray(R, dtype=float)
    t = np.trace(R)
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q_unit: np.ndarray = np.asarray(q) / np.linalg.norm(q)
    return -q_unit if q_unit[0] < 0 else q_unit


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def rotation_exp(omega: Sequence[float] | np.ndarray) -> np.ndarray:
    """Rotation matrix of a rotation vector [rad] (axis times angle), Rodrigues' formula."""
    w = np.asarray(omega, dtype=float)
    theta = float(np.linalg.norm(w))
    K = _skew(w)
    if theta < 1e-9:
        R = np.eye(3) + K + 0.5 * K @ K
    else:
        R = np.eye(3) + math.sin(theta) / theta * K + (1 - math.cos(theta)) / theta**2 * K @ K
    return np.asarray(R, dtype=float)


def rotation_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector [rad] of a rotation matrix; the inverse of :func:`rotation_exp`."""
    q = quat_from_matrix(R)
    w, v = q[0], q[1:]
    s = np.linalg.norm(v)
    if s < 1e-12:
        return np.asarray(2.0 * v)  # small-angle limit
    angle = 2.0 * np.arctan2(s, w)
    return np.asarray(v / s * angle)


def angle_between_rotations(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Geodesic angle [rad] between two rotations, in [0, pi]."""
    R = np.asarray(R_a).T @ np.asarray(R_b)
    c = (np.trace(R) - 1.0) / 2.0
    s = 0.5 * np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return float(np.arctan2(s, c))  # precise near 0 and pi, unlike arccos


@dataclass(frozen=True, eq=False)
class Pose:
    """A rigid transform ``T_ab``: rotation (3x3) and translation [m], both read-only copies."""

    rotation: np.ndarray
    """3x3 rotation matrix, orthonormal with determinant +1."""
    translation_m: np.ndarray
    """Translation [m], the origin of frame ``b`` expressed in frame ``a``."""

    def __post_init__(self) -> None:
        R = np.asarray(self.rotation, dtype=float)
        p = np.asarray(self.translation_m, dtype=float)
        if R.shape != (3, 3) or p.shape != (3,):
            raise ValueError(f"Pose needs a 3x3 rotation and a 3-vector, got {R.shape}, {p.shape}")
        if not (np.all(np.isfinite(R)) and np.all(np.isfinite(p))):
            raise ValueError("Pose has non-finite entries")
        object.__setattr__(self, "rotation", _frozen(R))
        object.__setattr__(self, "translation_m", _frozen(p))

    # -- construction -------------------------------------------------------------------
    @classmethod
    def identity(cls) -> Pose:
        return cls(np.eye(3), np.zeros(3))

    @classmethod
    def from_xyz_rpy(cls, xyz: Sequence[float], rpy: Sequence[float] = (0, 0, 0)) -> Pose:
        return cls(matrix_from_rpy(rpy), np.asarray(xyz, dtype=float))

    @classmethod
    def from_xyz_quat(cls, xyz: Sequence[float], quat_wxyz: Sequence[float]) -> Pose:
        return cls(matrix_from_quat(quat_wxyz), np.asarray(xyz, dtype=float))

    @classmethod
    def from_matrix(cls, T: np.ndarray) -> Pose:
        T = np.asarray(T, dtype=float)
        return cls(T[:3, :3], T[:3, 3])

    # -- views --------------------------------------------------------------------------
    @property
    def quat_wxyz(self) -> np.ndarray:
        return quat_from_matrix(self.rotation)

    @property
    def rpy(self) -> np.ndarray:
        return rpy_from_matrix(self.rotation)

    def as_matrix(self) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = self.rotation
        T[:3, 3] = self.translation_m
        return T

    def axis(self, name: str) -> np.ndarray:
        """Unit vector of a local axis (``x``, ``y``, ``z``, ``-x`` ...) in the parent frame."""
        sign = -1.0 if name.startswith("-") else 1.0
        index = {"x": 0, "y": 1, "z": 2}[name.lstrip("+-")]
        return np.asarray(sign * self.rotation[:, index], dtype=float)

    # -- algebra ------------------------------------------------------------------------
    def __matmul__(self, other: Pose) -> Pose:
        return Pose(
            self.rotation @ other.rotation,
            self.rotation @ other.translation_m + self.translation_m,
        )

    def inverse(self) -> Pose:
        Rt = self.rotation.T
        return Pose(Rt, -Rt @ self.translation_m)

    def transform_point(self, point: Sequence[float] | np.ndarray) -> np.ndarray:
        p: np.ndarray = self.rotation @ np.asarray(point, dtype=float) + self.translation_m
        return p

    def distance_to(self, other: Pose) -> tuple[float, float]:
        """(translation distance [m], rotation angle [rad]) to another pose."""
        d = float(np.linalg.norm(self.translation_m - other.translation_m))
        return d, angle_between_rotations(self.rotation, other.rotation)

    def interpolate(self, other: Pose, s: float) -> Pose:
        """Geodesic interpolation: ``s=0`` gives self, ``s=1`` gives other."""
        dR = rotation_exp(s * rotation_log(self.rotation.T @ other.rotation))
        p = (1 - s) * self.translation_m + s * other.translation_m
        return Pose(self.rotation @ dR, p)

    def __eq__(self, other: object) -> bool:
        """Exact equality (use :meth:`isclose` for tolerances)."""
        if not isinstance(other, Pose):
            return NotImplemented
        return bool(np.array_equal(self.rotation, other.rotation)
                    and np.array_equal(self.translation_m, other.translation_m))

    def __hash__(self) -> int:
        return hash((self.rotation.tobytes(), self.translation_m.tobytes()))

    def isclose(self, other: Pose, atol_m: float = 1e-9, atol_rad: float = 1e-9) -> bool:
        d, a = self.distance_to(other)
        return d <= atol_m and a <= atol_rad

    def to_dict(self) -> dict[str, list[float]]:
        """JSON-friendly ``{"xyz": [...], "quat_wxyz": [...]}``."""
        return {
            "xyz": [round(float(v), 9) for v in self.translation_m],
            "quat_wxyz": [round(float(v), 9) for v in self.quat_wxyz],
        }

    def __repr__(self) -> str:
        xyz = ", ".join(f"{v:.4g}" for v in self.translation_m)
        rpy = ", ".join(f"{v:.4g}" for v in self.rpy)
        return f"Pose(xyz=[{xyz}], rpy=[{rpy}])"
