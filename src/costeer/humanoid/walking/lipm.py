"""Centre-of-mass plans on the linear inverted pendulum by ZMP preview control (Kajita 2003).

The cart-table model ``p = c - (z_c / g) c''`` with jerk as input, discretised at ``dt``; the
preview controller (Katayama's optimal servo with an integral of the ZMP error) tracks a ZMP
reference known ``preview_s`` ahead. Each horizontal axis is planned on its own.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

__all__ = ["ComPlan", "preview_gains", "zmp_preview"]

GRAVITY = 9.81


@dataclass(frozen=True)
class ComPlan:
    """A sampled CoM trajectory (rows are times ``t_s``), with the ZMP it realises."""

    t_s: np.ndarray
    com_m: np.ndarray
    """(T, 2) horizontal CoM position [m]."""
    com_vel_m_s: np.ndarray
    com_acc_m_s2: np.ndarray
    zmp_m: np.ndarray
    """(T, 2) ZMP of the pendulum along the plan [m]."""
    zmp_ref_m: np.ndarray

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration at time ``t`` (linear interpolation, clamped)."""
        dt = self.t_s[1] - self.t_s[0]
        k = float(np.clip(t / dt, 0, len(self.t_s) - 1.000001))
        i, a = int(k), k - int(k)

        def lerp(x: np.ndarray) -> np.ndarray:
            return (1 - a) * x[i] + a * x[i + 1]

        return lerp(self.com_m), lerp(self.com_vel_m_s), lerp(self.com_acc_m_s2)


def _system(dt: float, z_c: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    A = np.array([[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]])
    B = np.array([[dt ** 3 / 6], [dt * dt / 2], [dt]])
    C = np.array([[1, 0, -z_c / GRAVITY]])
    return A, B, C


@lru_cache(maxsize=16)
def preview_gains(dt: float, z_c: float, preview_steps: int, q_e: float = 1.0,
                  r: float = 1e-6) -> tuple[float, np.ndarray, np.ndarray]:
    """``(Gi, Gx, Gd)``: integral gain, state gain and preview gains of the optimal servo."""
    from scipy.linalg import solve_discrete_are

    A, B, C = _system(dt, z_c)
    A1 = np.block([[np.eye(1), C @ A], [np.zeros((3, 1)), A]])
    B1 = np.vstack([C @ B, B])
    Q = np.zeros((4, 4))
    Q[0, 0] = q_e
    R = np.array([[r]])
    P = solve_discrete_are(A1, B1, Q, R)
    S = R + B1.T @ P @ B1
    K = np.linalg.solve(S, B1.T @ P @ A1)
    Gi, Gx = float(K[0, 0]), K[0, 1:]
    Ac = A1 - B1 @ K
    I1 = np.array([[1.0], [0.0], [0.0], [0.0]])
    X = -Ac.T @ P @ I1
    Gd = np.empty(preview_steps)
    Gd[0] = -Gi
    for j in range(1, preview_steps):
        Gd[j] = float(np.linalg.solve(S, B1.T @ X)[0, 0])
        X = Ac.T @ X
    return Gi, Gx, Gd


def zmp_preview(zmp_ref: np.ndarray, dt: float, z_c: float, com0: np.ndarray,
                preview_s: float = 1.6) -> ComPlan:
    """The CoM trajectory whose pendulum ZMP tracks ``zmp_ref`` ((T, 2), sampled at ``dt``).

    The reference is held at its last value beyond its end, so the plan comes to rest.
    """
    steps = round(preview_s / dt)
    Gi, Gx, Gd = preview_gains(dt, z_c, steps)
    A, B, C = _system(dt, z_c)
    T = len(zmp_ref)
    padded = np.vstack([zmp_ref, np.repeat(zmp_ref[-1:], steps + 1, axis=0)])
    x = np.zeros((3, 2))
    x[0] = com0
    err = np.zeros(2)
    com, vel, acc, zmp = (np.empty((T, 2)) for _ in range(4))
    for k in range(T):
        com[k], vel[k], acc[k] = x[0], x[1], x[2]
        p = (C @ x)[0]
        zmp[k] = p
        err += p - zmp_ref[k]
        u = -Gi * err - Gx @ x - Gd @ padded[k + 1:k + 1 + steps]
        x = A @ x + B @ np.atleast_2d(u)
    t = np.arange(T) * dt
    return ComPlan(t, com, vel, acc, zmp, zmp_ref.copy())
