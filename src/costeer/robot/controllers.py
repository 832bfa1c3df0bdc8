"""The Cartesian controller: mink differential IK producing joint targets for position servos.

Every control tick (``rate_hz``) the controller moves a setpoint toward the commanded target
at bounded Cartesian speed, solves one differential-IK QP (mink + daqp) for joint velocities
that track the setpoint with the commanded frame while respecting joint position and
velocity limits and, given ``avoid_pairs``, keeping the robot's links clear of each other
(mink's collision-avoidance velocity limit: a Panda folding from a button press to a grasp
otherwise drove link 5 into link 2 at 20 N), and integrates them into the joint targets
sent to the arm's servos. The controller integrates its own commanded configuration (not
the measured one), so a blocked arm presses with the servos' stiffness; the commanded
configuration is kept within ``max_lag_rad`` of the measured one, which bounds that press.
A posture task resolves what the target leaves free (a redundant arm's elbow) towards the
posture given with the target, or home (:meth:`DiffIKController.set_pose_target`).

The kinematic model is the robot alone (any MuJoCo model whose joints are the robot's),
placed where the robot stands, with sites for the frames that can be commanded.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.errors import RobotError, format_choices
from costeer.geometry import Pose

__all__ = ["DEFAULT_LIMITS", "ControllerLimits", "DiffIKController"]


@dataclass(frozen=True)
class ControllerLimits:
    """Speed and safety bounds of the Cartesian controller."""

    linear_speed_mps: float = 0.25
    """Top speed of the setpoint [m/s]."""
    angular_speed_rps: float = 1.0
    """Top angular speed of the setpoint [rad/s]."""
    joint_speed_fraction: float = 0.8
    """Fraction of each joint's URDF speed limit the IK may use."""
    max_lag_rad: float = 0.03
    """Largest allowed gap between commanded and measured joint positions [rad]."""
    self_clearance_m: float = 0.01
    """Distance the IK keeps between links that may touch each other [m] (a velocity limit,
    active within ``self_clearance_m + 0.03`` m); only used with ``avoid_pairs``."""


DEFAULT_LIMITS = ControllerLimits()


class DiffIKController:
    """Tracks a pose target (or joint target) for one robot; one :meth:`update` per tick."""

    def __init__(self, model: Any, arm_joints: Sequence[str], velocity_limits: Sequence[float],
                 home: Sequence[float], *, rate_hz: float = 100.0,
                 limits: ControllerLimits = DEFAULT_LIMITS,
                 avoid_pairs: Sequence[tuple[str, str]] = ()):
        import mink

        self.model = model
        self.dt_s = 1.0 / rate_hz
        self.limits = limits
        self.arm_joints = tuple(arm_joints)
        self._qadr = np.array([model.joint(j).qposadr[0] for j in arm_joints])
        self._dadr = np.array([model.joint(j).dofadr[0] for j in arm_joints])
        self.configuration = mink.Configuration(model)
        frozen = sorted(set(range(model.nv)) - set(self._dadr.tolist()))
        self._constraints = [mink.DofFreezingTask(model, frozen)] if frozen else []
        speeds = {j: limits.joint_speed_fraction * v
                  for j, v in zip(arm_joints, velocity_limits, strict=True)}
        self._ik_limits = [mink.ConfigurationLimit(model),
                           mink.VelocityLimit(model, speeds)]
        if avoid_pairs:  # the IK steers around its own body instead of pushing through it
            self._ik_limits.append(mink.CollisionAvoidanceLimit(
                model, [([a], [b]) for a, b in avoid_pairs],
                minimum_distance_from_collisions=limits.self_clearance_m,
                collision_detection_distance=limits.self_clearance_m + 0.03))
        self._posture = mink.PostureTask(model, cost=1e-3)
        self._q_home = self.configuration.q.copy()
        self._q_home[self._qadr] = home
        self._posture.set_target(self._q_home)
        self._q_cmd = self.configuration.q.copy()
        self.failed_ticks = 0
        """Control ticks whose IK QP had no solution (the arm held still for them)."""
        self._mode = "hold"
        self._task: Any = None
        self._frame: tuple[str, str] | None = None
        self._track_orientation = True
        self._target: Pose | None = None
        self._setpoint: Pose | None = None
        self._joint_target: np.ndarray | None = None
        self._qd_max = np.array([speeds[j] for j in arm_joints])

    # -- commands -------------------------------------------------------------------------
    @property
    def mode(self) -> str:
        return self._mode

    def frame_type(self, name: str) -> str:
        """``site`` or ``body`` for a commandable frame name of the kinematic model."""
        import mujoco

        if mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, name) >= 0:
            return "site"
        if mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name) >= 0:
            return "body"
        names = [self.model.site(i).name for i in range(self.model.nsite)]
        names += [self.model.body(i).name for i in range(1, self.model.nbody)]
        raise RobotError(f"frame {name!r} is not fixed to the robot; "
                         f"{format_choices(name, names, 'commandable frames')}")

    def set_pose_target(self, frame: str, T_world_target: Pose, track_orientation: bool,
                        posture: Sequence[float] | np.ndarray | None = None) -> None:
        """Track ``T_world_target`` with ``frame``; the posture task pulls what the target
        leaves free (a redundant arm's elbow) towards ``posture`` (arm joint positions
        [rad]), or towards home when None. Execution gives the configurations a Cartesian
        path was checked with, so the arm moves through them rather than drifting towards
        home along a line (:mod:`costeer.motion.path_posture`)."""
        import mink

        if posture is None:
            self._posture.set_target(self._q_home)
        else:
            q_posture = self._q_home.copy()
            q_posture[self._qadr] = np.asarray(posture, dtype=float)
            self._posture.set_target(q_posture)

        kind = self.frame_type(frame)
        if (self._mode != "pose" or self._frame != (frame, kind)
                or self._track_orientation != track_orientation):
            self._task = mink.FrameTask(frame, kind, position_cost=1.0,
                                        orientation_cost=0.5 if track_orientation else 0.0,
                                        lm_damping=1e-3)
            self._frame = (frame, kind)
            self._track_orientation = track_orientation
            self._setpoint = self._commanded_pose()
        self._target = T_world_target
        self._mode = "pose"

    def set_joint_target(self, q: Sequence[float] | np.ndarray) -> None:
        target = np.asarray(q, dtype=float)
        if target.shape != (len(self.arm_joints),):
            raise RobotError(f"joint target needs {len(self.arm_joints)} values "
                             f"({', '.join(self.arm_joints)}), got {target.shape}")
        lo = self.model.jnt_range[[self.model.joint(j).id for j in self.arm_joints], 0]
        hi = self.model.jnt_range[[self.model.joint(j).id for j in self.arm_joints], 1]
        limited = hi > lo
        target = np.where(limited, np.clip(target, lo, hi), target)
        self._joint_target = target
        self._mode = "joints"

    def hold(self, q_measured: np.ndarray) -> None:
        """Drop any target and hold the measured arm configuration."""
        self._q_cmd[self._qadr] = q_measured
        self._mode = "hold"
        self._task = self._frame = self._target = self._setpoint = None

    def reset(self, q_measured: np.ndarray) -> None:
        self.hold(q_measured)

    # -- the control tick -------------------------------------------------------------------
    def update(self, q_measured: np.ndarray) -> np.ndarray:
        """One tick: the arm joint targets [rad] for the servos."""
        import mink

        lag = self._q_cmd[self._qadr] - q_measured
        bound = self.limits.max_lag_rad
        self._q_cmd[self._qadr] = q_measured + np.clip(lag, -bound, bound)
        if self._mode == "joints" and self._joint_target is not None:
            step = np.clip(self._joint_target - self._q_cmd[self._qadr],
                           -self._qd_max * self.dt_s, self._qd_max * self.dt_s)
            self._q_cmd[self._qadr] += step
        elif self._mode == "pose" and self._task is not None:
            assert self._setpoint is not None and self._target is not None
            self._setpoint = self._advance(self._setpoint, self._target)
            self.configuration.update(self._q_cmd)
            self._task.set_target(mink.SE3.from_matrix(self._setpoint.as_matrix()))
            try:
                velocity = mink.solve_ik(self.configuration, [self._task, self._posture],
                                         self.dt_s, "daqp", damping=1e-4,
                                         limits=self._ik_limits, constraints=self._constraints)
            except mink.NoSolutionFound:
                self.failed_ticks += 1  # no feasible step this tick: stay where commanded
            else:
                self._q_cmd = self.configuration.integrate(velocity, self.dt_s)
        return self._q_cmd[self._qadr].copy()

    def _advance(self, setpoint: Pose, target: Pose) -> Pose:
        linear, angular = setpoint.distance_to(target)
        s = 1.0
        if linear > 0:
            s = min(s, self.limits.linear_speed_mps * self.dt_s / linear)
        if angular > 0 and self._track_orientation:
            s = min(s, self.limits.angular_speed_rps * self.dt_s / angular)
        return target if s >= 1.0 else setpoint.interpolate(target, s)

    def _commanded_pose(self) -> Pose:
        assert self._frame is not None
        self.configuration.update(self._q_cmd)
        T = self.configuration.get_transform_frame_to_world(*self._frame)
        return Pose.from_matrix(T.as_matrix())
