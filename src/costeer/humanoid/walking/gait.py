"""A walking schedule from a footstep plan: phases, the ZMP reference, the CoM plan, swing paths.

Timeline: a first weight shift (double support) onto the first stance foot; then per step a
single-support phase (the swing foot travels) and a double-support phase (the ZMP moves to the
foot that just landed); finally the ZMP returns between the feet and the robot stands still.
The ZMP sits under the stance sole's centre in single support and moves linearly in double
support; :func:`~costeer.humanoid.walking.lipm.zmp_preview` turns it into the CoM plan.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.humanoid.footsteps.types import Foot, FootPose, FootstepPlan, other_foot
from costeer.humanoid.walking.lipm import ComPlan, zmp_preview
from costeer.humanoid.walking.swing import SwingPath

__all__ = ["GaitOptions", "GaitPlan", "Phase", "Reference", "plan_gait"]


@dataclass(frozen=True)
class GaitOptions:
    """Timing and shape of the gait."""

    single_support_s: float = 0.7
    double_support_s: float = 0.35
    first_shift_s: float = 1.0
    final_rest_s: float = 1.2
    com_height_m: float = 0.64
    """CoM height above the ZMP's ground [m] (the pendulum's z_c)."""
    clearance_m: float = 0.06
    """Swing sole's height above the higher of its start and end [m]."""
    dt_s: float = 0.01
    sole_centre_m: tuple[float, float] = (0.0375, 0.0)
    """Centre of the sole in the foot frame (x, y) [m]: where the ZMP is aimed."""


@dataclass(frozen=True)
class Phase:
    t0_s: float
    t1_s: float
    stance: tuple[Foot, ...]
    """Feet in contact during the phase."""
    swing: SwingPath | None = None


@dataclass(frozen=True)
class Reference:
    """What the controller tracks at one instant."""

    com_m: np.ndarray
    com_vel_m_s: np.ndarray
    com_acc_m_s2: np.ndarray
    yaw_rad: float
    """Heading of the pelvis [rad]."""
    stance: tuple[Foot, ...]
    feet: dict[Foot, FootPose]
    """Where each foot is planned to be (stance feet: their footholds)."""
    swing: tuple[Foot, np.ndarray, np.ndarray, np.ndarray, float] | None
    """(foot, position, velocity, acceleration, yaw) of the swing sole, if any."""
    posture_rad: np.ndarray | None = None
    """Joint targets per actuator (a whole-body posture being moved to); None: standing."""
    pelvis_R: np.ndarray | None = None
    """Pelvis orientation target (3x3, world); None: upright at ``yaw_rad``."""


@dataclass(frozen=True)
class GaitPlan:
    phases: tuple[Phase, ...]
    com: ComPlan
    height_ref_m: np.ndarray
    """Ground height under the ZMP reference along the plan [m]."""
    yaw_ref_rad: np.ndarray
    options: GaitOptions
    footholds: tuple[dict[Foot, FootPose], ...]
    """Per phase, the foothold of each foot at the phase's start."""

    @property
    def duration_s(self) -> float:
        return self.phases[-1].t1_s

    def phase_index(self, t: float) -> int:
        for i, phase in enumerate(self.phases):
            if t < phase.t1_s:
                return i
        return len(self.phases) - 1

    def reference(self, t: float) -> Reference:
        i = self.phase_index(t)
        phase = self.phases[i]
        xy, vxy, axy = self.com.sample(t)
        dt = self.options.dt_s
        k = int(np.clip(t / dt, 0, len(self.height_ref_m) - 2))
        a = float(np.clip(t / dt - k, 0, 1))
        h = (1 - a) * self.height_ref_m[k] + a * self.height_ref_m[k + 1]
        vh = (self.height_ref_m[k + 1] - self.height_ref_m[k]) / dt
        yaw = (1 - a) * self.yaw_ref_rad[k] + a * self.yaw_ref_rad[k + 1]
        com = np.array([xy[0], xy[1], h + self.options.com_height_m])
        swing = None
        if phase.swing is not None:
            s = (t - phase.t0_s) / (phase.t1_s - phase.t0_s)
            p, v, acc, yaw_s = phase.swing.at(s)
            swing = (phase.swing.foot, p, v, acc, yaw_s)
        return Reference(com, np.array([vxy[0], vxy[1], vh]), np.array([axy[0], axy[1], 0.0]),
                         float(yaw), phase.stance, self.footholds[i], swing)


def _centre(pose: FootPose, options: GaitOptions) -> np.ndarray:
    c, s = np.cos(pose.yaw_rad), np.sin(pose.yaw_rad)
    dx, dy = options.sole_centre_m
    return np.array([pose.x_m + c * dx - s * dy, pose.y_m + s * dx + c * dy, pose.z_m])


def plan_gait(plan: FootstepPlan, com0_xy: np.ndarray,
              options: GaitOptions = GaitOptions()) -> GaitPlan:
    """Phases, ZMP reference and CoM plan for walking ``plan`` from the CoM at ``com0_xy``."""
    feet: dict[Foot, FootPose] = {"left": plan.start.left, "right": plan.start.right}
    phases: list[Phase] = []
    holds: list[dict[Foot, FootPose]] = []
    knots: list[tuple[float, np.ndarray, float]] = []  # (t, zmp xyz, yaw)

    def mid() -> np.ndarray:
        return 0.5 * (_centre(feet["left"], options) + _centre(feet["right"], options))

    def mid_yaw() -> float:
        return 0.5 * (feet["left"].yaw_rad + feet["right"].yaw_rad)

    t = 0.0
    knots.append((t, mid(), mid_yaw()))
    for step in plan.steps:
        stance = other_foot(step.foot)
        shift = options.first_shift_s if not phases else options.double_support_s
        phases.append(Phase(t, t + shift, ("left", "right")))
        holds.append(dict(feet))
        t += shift
        knots.append((t, _centre(feet[stance], options), mid_yaw()))
        swing = SwingPath(step.foot, feet[step.foot], step, options.clearance_m,
                          options.single_support_s)
        phases.append(Phase(t, t + options.single_support_s, (stance,), swing))
        holds.append(dict(feet))
        t += options.single_support_s
        knots.append((t, _centre(feet[stance], options), 0.5 * (step.yaw_rad +
                                                                 feet[stance].yaw_rad)))
        feet[step.foot] = step
    shift = options.first_shift_s if not phases else options.double_support_s
    phases.append(Phase(t, t + shift + options.final_rest_s, ("left", "right")))
    holds.append(dict(feet))
    t += shift
    knots.append((t, mid(), mid_yaw()))
    t += options.final_rest_s
    knots.append((t, mid(), mid_yaw()))

    dt = options.dt_s
    times = np.arange(0.0, t + 1e-9, dt)
    kt = np.array([k[0] for k in knots])
    kp = np.array([k[1] for k in knots])
    ky = np.array([k[2] for k in knots])
    zmp = np.stack([np.interp(times, kt, kp[:, j]) for j in range(3)], axis=1)
    yaw = np.interp(times, kt, ky)
    com = zmp_preview(zmp[:, :2], dt, options.com_height_m, np.asarray(com0_xy, float))
    # the CoM's height follows the ground under the ZMP, smoothed over a step
    window = max(1, round((options.single_support_s + options.double_support_s) / dt))
    kernel = np.ones(window) / window
    height = np.convolve(np.pad(zmp[:, 2], (window, window), mode="edge"), kernel, "same")
    height = height[window:-window]
    return GaitPlan(tuple(phases), com, height, yaw, options, tuple(holds))
