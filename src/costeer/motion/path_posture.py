"""The checked posture at a set-point along a Cartesian path: the controller's posture target.

A Cartesian state's check (:func:`costeer.motion.cartesian.check_cartesian`) follows the
path with one arm configuration per waypoint, each IK seeded with and staying near the
previous one. The Cartesian controller (:class:`~costeer.robot.controllers.DiffIKController`)
tracks the same hand path, and resolves a redundant arm's remaining freedom with its posture
task, which pulls towards home unless told otherwise. Along a line the two drifted apart: on
demo 1's insertion (Panda, wide seed 15) joint 3 ended 1.0 rad and joint 5 0.9 rad from the
check's posture, link 5 on the table, ``not_tracking`` in a line the check had accepted.

:class:`PostureGuide` gives the controller the check's configuration at the set-point (the
point of the path nearest it) as its posture target instead, so that the arm moves through
the postures that were checked: the hand follows the set-point as before (the frame task
outweighs the posture task a thousand times), the arm's redundancy follows the check.
"""

from __future__ import annotations

import numpy as np

from costeer.geometry import Pose, rotation_log
from costeer.motion.online import JointPath

__all__ = ["ANGLE_M_PER_RAD", "PostureGuide"]

ANGLE_M_PER_RAD = 0.2
"""How a rotation counts against a translation when finding the nearest point [m/rad] (the
posture library ranks its postures with the same weight)."""


def _vee_sin(M: np.ndarray) -> np.ndarray:
    """``sin(angle) * axis`` of rotations ``M`` (..., 3, 3): their rotation vectors for the
    small angles between neighbouring points of a path and a set-point on it."""
    return 0.5 * np.stack([M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0],
                           M[..., 1, 0] - M[..., 0, 1]], axis=-1)


class PostureGuide:
    """Arm configurations along a checked path, looked up by the commanded link's pose."""

    def __init__(self, path: JointPath):
        self.path = path
        self._q = np.asarray(path.q, float)
        self._p = np.array([T.translation_m for T in path.T_w_link])
        self._R = np.array([T.rotation for T in path.T_w_link])
        self._dp = np.diff(self._p, axis=0)
        self._w = np.array([rotation_log(a.T @ b) for a, b in zip(self._R, self._R[1:],
                                                                  strict=False)]).reshape(-1, 3)

    def at(self, T_w_link: Pose) -> np.ndarray:
        """The arm configuration [rad] (``path.joint_names``) at the point of the path nearest
        ``T_w_link``: between the two samples of the nearest segment, distances counting
        position plus :data:`ANGLE_M_PER_RAD` per radian; the ends beyond them."""
        if len(self._q) == 1:
            return self._q[0].copy()
        k2 = ANGLE_M_PER_RAD ** 2
        dp_set = T_w_link.translation_m - self._p[:-1]
        r_set = _vee_sin(np.einsum("nji,jk->nik", self._R[:-1], T_w_link.rotation))
        num = np.einsum("ni,ni->n", self._dp, dp_set) + k2 * np.einsum("ni,ni->n", self._w,
                                                                       r_set)
        den = np.einsum("ni,ni->n", self._dp, self._dp) + k2 * np.einsum("ni,ni->n", self._w,
                                                                         self._w)
        s = np.clip(np.divide(num, den, out=np.zeros_like(num), where=den > 1e-12), 0.0, 1.0)
        miss = (np.sum((dp_set - s[:, None] * self._dp) ** 2, axis=1)
                + k2 * np.sum((r_set - s[:, None] * self._w) ** 2, axis=1))
        i = int(np.argmin(miss))
        return (1.0 - s[i]) * self._q[i] + s[i] * self._q[i + 1]
