"""Clamped cubic splines through uniformly spaced knots, as linear maps of the knot values.

With zero velocity at both ends, the knot velocities and accelerations of the cubic spline
through ``k`` knots are linear in the knot positions: ``v = Mv @ q`` and ``a = Ma @ q``. The
trajectory optimizer turns its velocity and acceleration costs into one quadratic form with
them, and :func:`spline` evaluates the same curve afterwards.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["knot_derivative_maps", "spline"]


@lru_cache(maxsize=32)
def knot_derivative_maps(knots: int, duration_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(Mv, Ma), each ``knots x knots``: knot velocities [1/s] and accelerations [1/s^2]."""
    k, h = knots, duration_s / (knots - 1)
    # Interior rows: v[j-1] + 4 v[j] + v[j+1] = 3/h (q[j+1] - q[j-1]); v[0] = v[k-1] = 0.
    A = np.zeros((k, k))
    B = np.zeros((k, k))
    A[0, 0] = A[-1, -1] = 1.0
    for j in range(1, k - 1):
        A[j, j - 1], A[j, j], A[j, j + 1] = 1.0, 4.0, 1.0
        B[j, j - 1], B[j, j + 1] = -3.0 / h, 3.0 / h
    Mv = np.linalg.solve(A, B)
    Ma = np.zeros((k, k))
    eye = np.eye(k)
    for j in range(k - 1):  # acceleration at the start of segment j
        Ma[j] = 6.0 * (eye[j + 1] - eye[j]) / h**2 - (4.0 * Mv[j] + 2.0 * Mv[j + 1]) / h
    j = k - 2  # at the end of the last segment
    Ma[k - 1] = -6.0 * (eye[j + 1] - eye[j]) / h**2 + (2.0 * Mv[j] + 4.0 * Mv[j + 1]) / h
    for m in (Mv, Ma):
        m.setflags(write=False)
    return Mv, Ma


def spline(times_s: np.ndarray, knots_q: np.ndarray):  # -> scipy CubicSpline
    """The clamped cubic spline through ``knots_q`` (rows) at ``times_s``."""
    from scipy.interpolate import CubicSpline

    return CubicSpline(np.asarray(times_s), np.asarray(knots_q), axis=0, bc_type="clamped")
