"""Who moves a humanoid's walking goal: the target itself (supervised autonomy) or a person
with a joystick (shared control), here simulated.

:class:`SimulatedJoystick` stands for a person who pushes the stick towards the stance they
want the robot on: the walking goal moves from where the robot stands towards it at
``speed_mps`` (and turns at ``turn_rad_s``), imprecisely (a seeded, slowly varying error of
direction and speed, as a person's hand gives), and settles on it when close (a person lets
go once the marker sits on the spot). The footsteps are replanned from the measured feet to
the goal as it moves.
"""

from __future__ import annotations

import numpy as np

__all__ = ["SimulatedJoystick"]


class SimulatedJoystick:
    """A simulated person steering a walking goal (see the module); seeded."""

    def __init__(self, seed: int = 0, speed_mps: float = 0.3, turn_rad_s: float = 0.4,
                 direction_noise_rad: float = 0.25, snap_m: float = 0.06):
        self.rng = np.random.default_rng(seed)
        self.speed_mps = speed_mps
        self.turn_rad_s = turn_rad_s
        self.direction_noise_rad = direction_noise_rad
        self.snap_m = snap_m
        self._bias = 0.0

    def steer(self, goal: np.ndarray, target: np.ndarray, dt_s: float) -> np.ndarray:
        """The goal (x, y, yaw) after ``dt_s`` seconds of pushing it towards ``target``."""
        goal, target = np.asarray(goal, float), np.asarray(target, float)
        delta = target[:2] - goal[:2]
        dist = float(np.linalg.norm(delta))
        d_yaw = float(np.arctan2(np.sin(target[2] - goal[2]), np.cos(target[2] - goal[2])))
        if dist <= self.snap_m and abs(d_yaw) <= 0.1:
            return target.copy()
        self._bias = 0.7 * self._bias + 0.3 * float(self.rng.normal(0, self.direction_noise_rad))
        out = goal.copy()
        if dist > 0:
            heading = np.arctan2(delta[1], delta[0]) + (self._bias if dist > 2 * self.snap_m
                                                        else 0.0)
            move = min(dist, self.speed_mps * dt_s * float(self.rng.uniform(0.7, 1.0)))
            out[:2] += move * np.array([np.cos(heading), np.sin(heading)])
        out[2] += float(np.clip(d_yaw, -self.turn_rad_s * dt_s, self.turn_rad_s * dt_s))
        return out
