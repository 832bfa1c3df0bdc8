"""The base of every active constraint: a closed allowed set of poses of the actuated frame.

A constraint needs only :meth:`Constraint.project` (the closest allowed pose) and
:meth:`Constraint.distance` (how far a pose is from the allowed set); ``contains`` and
``clamp_motion`` are assembled from them. Position constraints (cone, line, plane, box,
sphere) change only the translation and measure metres; the orientation limit changes only the
rotation and measures radians. All geometry is expressed in the world frame: a constraint is
built from ``T_w_target``, the pose of the frame that defines it, at the moment it is used.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from costeer.geometry.se3 import Pose

__all__ = ["Constraint", "Unconstrained", "axis_vector"]


def axis_vector(T_w_frame: Pose, axis: str) -> np.ndarray:
    """Unit vector in world coordinates of a local axis (``"x"``, ``"-z"`` ...) of a frame."""
    try:
        return np.array(T_w_frame.axis(axis), dtype=float)
    except KeyError:
        raise ValueError(f"unknown axis {axis!r}; valid axes: x, y, z, -x, -y, -z") from None


class Constraint(ABC):
    """A closed set of allowed poses; subclasses give the projection and the distance."""

    kind: str = "constraint"
    """Family name as used in CAT files and SCT states (``"cone"``, ``"line"`` ...)."""
    unit: str = "m"
    """Unit of :meth:`distance`: ``"m"`` for position constraints, ``"rad"`` for rotation."""

    @abstractmethod
    def project(self, pose: Pose) -> Pose:
        """The allowed pose closest to ``pose`` (``pose`` itself when it is allowed)."""

    @abstractmethod
    def distance(self, pose: Pose) -> float:
        """Distance from ``pose`` to the allowed set (0 inside), in :attr:`unit`."""

    def contains(self, pose: Pose, tol: float = 1e-9) -> bool:
        """Whether ``pose`` is allowed, up to ``tol`` (in :attr:`unit`)."""
        return self.distance(pose) <= tol


@dataclass(frozen=True)
class Unconstrained(Constraint):
    """Every pose is allowed (the ``"none"`` constraint)."""

    kind = "none"

    def project(self, pose: Pose) -> Pose:
        return pose

    def distance(self, pose: Pose) -> float:
        return 0.0
