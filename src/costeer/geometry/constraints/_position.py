"""Shared assembly for constraints on the translation only: subclasses project a point."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from costeer.geometry.constraints.base import Constraint
from costeer.geometry.se3 import Pose

__all__ = ["PositionConstraint"]


class PositionConstraint(Constraint):
    """A constraint on the position of the actuated frame; its rotation is left free.

    Subclasses implement :meth:`project_point` (closest allowed point, world coordinates [m]);
    the pose projection and the distance follow from it.
    """

    unit = "m"

    @abstractmethod
    def project_point(self, p_w: np.ndarray) -> np.ndarray:
        """The allowed point closest to ``p_w`` [m]."""

    def project(self, pose: Pose) -> Pose:
        p = pose.translation_m
        q = self.project_point(p)
        if np.array_equal(p, q):
            return pose
        return Pose(pose.rotation, q)

    def distance(self, pose: Pose) -> float:
        p = pose.translation_m
        return float(np.linalg.norm(p - self.project_point(p)))
