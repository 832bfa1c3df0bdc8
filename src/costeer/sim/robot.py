"""``SimRobot``: the robot interface (:class:`costeer.robot.Robot`) on the MuJoCo simulation.

Readings come from the model's sensors (joint position/velocity sensors, the wrist
force/torque sensor); commands go to the differential-IK controller
(:class:`costeer.robot.controllers.DiffIKController`), which the simulation ticks at its
control rate between physics steps.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from costeer.errors import RobotError
from costeer.geometry import Pose
from costeer.robot.controllers import DEFAULT_LIMITS, ControllerLimits, DiffIKController
from costeer.robot.interface import WORLD_FRAME, RobotInfo, RobotState, Wrench, wrench_in
from costeer.robot.mjcf import WRIST_SITE, finger_actuator_names, squeeze_m
from costeer.sim.ik_model import build_ik_model, self_collision_pairs

if TYPE_CHECKING:
    from costeer.sim.simulation import Simulation

__all__ = ["SimRobot"]


class SimRobot:
    """One simulated robot instance; implements :class:`costeer.robot.Robot`."""

    def __init__(self, sim: Simulation, instance: str, control_rate_hz: float,
                 limits: ControllerLimits = DEFAULT_LIMITS):
        self._sim = sim
        scene_robot = sim.scene.robots[instance]
        d = scene_robot.description
        self.description = d
        m = sim.model
        name = scene_robot.name
        self._arm = [m.joint(name(j)) for j in d.arm_joints]
        self._pos_adr = np.array([m.sensor(name(f"{j}_pos")).adr[0] for j in d.arm_joints])
        self._vel_adr = np.array([m.sensor(name(f"{j}_vel")).adr[0] for j in d.arm_joints])
        self._finger_adr = np.array([m.sensor(name(f"{j}_pos")).adr[0] for j in d.finger_joints])
        self._force_adr = int(m.sensor(name("wrist_force")).adr[0])
        self._torque_adr = int(m.sensor(name("wrist_torque")).adr[0])
        self._site = m.site(name(WRIST_SITE)).id
        self._wrist = m.body(name(d.wrist_link)).id
        self._arm_act = np.array([m.actuator(name(f"{j}_servo")).id for j in d.arm_joints])
        self._finger_act = np.array([m.actuator(name(a)).id
                                     for a in finger_actuator_names(d.spec)])
        lo = np.array([lim.lower for lim in d.finger_limits])
        hi = np.array([lim.upper for lim in d.finger_limits])
        self._finger_speed = np.array([lim.velocity for lim in d.finger_limits])
        self._finger_target = np.array(d.finger_open, dtype=float)
        self._squeeze = np.array([squeeze_m(d.spec, i) for i in range(len(d.finger_joints))])
        self._travel_end = np.where(self._squeeze < 0, lo, hi)
        ik_model = build_ik_model(sim.scene, instance)
        self.controller = DiffIKController(
            ik_model, [name(j) for j in d.arm_joints],
            [lim.velocity for lim in d.arm_limits], d.home, rate_hz=control_rate_hz,
            limits=limits, avoid_pairs=self_collision_pairs(ik_model))
        self._info = RobotInfo(
            instance=instance, model=d.name, joint_names=d.arm_joints,
            finger_joints=d.finger_joints, hand_frame=name(d.hand_link),
            wrist_frame=name(d.wrist_link),
            q_lower=np.array([lim.lower for lim in d.arm_limits]),
            q_upper=np.array([lim.upper for lim in d.arm_limits]),
            qd_max=np.array([limits.joint_speed_fraction * lim.velocity
                             for lim in d.arm_limits]),
            finger_lower=lo, finger_upper=hi, control_rate_hz=control_rate_hz)

    # -- reading ------------------------------------------------------------------------------
    @property
    def info(self) -> RobotInfo:
        return self._info

    @property
    def time_s(self) -> float:
        return float(self._sim.data.time)

    def q(self) -> np.ndarray:
        return self._sim.data.sensordata[self._pos_adr].copy()

    def state(self, frames: Sequence[str] = ()) -> RobotState:
        data = self._sim.data
        return RobotState(
            time_s=float(data.time), joint_names=self._info.joint_names,
            q=data.sensordata[self._pos_adr], qd=data.sensordata[self._vel_adr],
            fingers=data.sensordata[self._finger_adr], wrench=self._wrist_wrench(),
            frames={f: self.frame_pose(f) for f in frames}, mode=self.controller.mode)

    def frame_pose(self, name: str) -> Pose:
        return self._sim.frame_pose(name)

    def frame_names(self) -> tuple[str, ...]:
        return tuple(self._sim.scene.frames)

    def wrench(self, frame: str = WORLD_FRAME) -> Wrench:
        return wrench_in(self._wrist_wrench(), frame, self.frame_pose)

    def _wrist_wrench(self) -> Wrench:
        """Sensor reading minus the hand's static load, as environment-on-robot, wrist frame.

        MuJoCo's force/torque sensors report the force the parent link exerts on the hand
        subtree. At rest that balances gravity and the environment's wrench; compensating
        gravity leaves the environment's, with its sign flipped.
        """
        m, data = self._sim.model, self._sim.data
        R = data.site_xmat[self._site].reshape(3, 3)
        p = data.site_xpos[self._site]
        f_parent = R @ data.sensordata[self._force_adr:self._force_adr + 3]
        t_parent = R @ data.sensordata[self._torque_adr:self._torque_adr + 3]
        weight = m.body_subtreemass[self._wrist] * m.opt.gravity
        lever = data.subtree_com[self._wrist] - p
        f_env = -f_parent - weight
        t_env = -t_parent - np.cross(lever, weight)
        return Wrench(R.T @ f_env, R.T @ t_env, self._info.wrist_frame)

    # -- commanding -----------------------------------------------------------------------
    def command_pose(self, frame: str, T_world_target: Pose, *,
                     track_orientation: bool = True,
                     posture: Sequence[float] | np.ndarray | None = None) -> None:
        info = self._sim.scene.frames.get(frame)
        if info is not None and info.robot not in (None, self._info.instance):
            raise RobotError(f"frame {frame!r} is fixed to robot {info.robot!r}, "
                             f"not to {self._info.instance!r}")
        if info is not None and info.robot is None:
            raise RobotError(f"frame {frame!r} is not fixed to the robot; command a link "
                             f"(e.g. {self._info.hand_frame!r}) or a frame with 'link:'")
        self.controller.set_pose_target(frame, T_world_target, track_orientation, posture)

    def command_joints(self, q: Sequence[float] | np.ndarray) -> None:
        self.controller.set_joint_target(q)

    def command_fingers(self, targets: Sequence[float] | np.ndarray) -> None:
        values = np.asarray(targets, dtype=float)
        n = len(self._info.finger_joints)
        if values.shape != (n,):
            raise RobotError(f"{self._info.instance!r} has {n} finger joints "
                             f"({', '.join(self._info.finger_joints)}); got {list(values)}")
        self._finger_target = np.clip(values, self._info.finger_lower, self._info.finger_upper)

    def hold(self) -> None:
        self.controller.hold(self.q())

    def step(self, duration_s: float) -> None:
        self._sim.step(duration_s)

    # -- called by the simulation ---------------------------------------------------------
    def reset(self) -> None:
        self._finger_target = np.array(self.description.finger_open, dtype=float)
        self.controller.reset(self.q())
        data = self._sim.data
        data.ctrl[self._arm_act] = self.q()
        data.ctrl[self._finger_act] = self._finger_goal()

    def _finger_goal(self) -> np.ndarray:
        """The servo targets: a finger commanded to the end of its travel on the closing side
        (the Panda's 0 m) aims :func:`~costeer.robot.mjcf.squeeze_m` past it, so what it
        closes on is held with the spec's grasp force whatever its width; with nothing to
        hold, the joint's limit stops it where it stopped before."""
        at_end = np.abs(self._finger_target - self._travel_end) <= 1e-9
        goal = self._finger_target + np.where(at_end, self._squeeze, 0.0)
        if len(self._finger_act) == 1:  # coupled fingers: one motor
            return np.array([float(np.mean(goal))])
        return goal

    def control_tick(self) -> None:
        data = self._sim.data
        data.ctrl[self._arm_act] = self.controller.update(self.q())
        dt = self.controller.dt_s
        speed = self._finger_speed[: len(self._finger_act)] * dt
        current = data.ctrl[self._finger_act]
        data.ctrl[self._finger_act] = current + np.clip(self._finger_goal() - current,
                                                        -speed, speed)
