"""The running simulation: physics, mechanisms and robot controllers on one clock.

``Simulation(scene)`` owns the ``MjData``. :meth:`Simulation.step` advances physics at the
scene's timestep, runs every robot's controller at its control rate (ticks fall on fixed
physics steps, so runs are reproducible) and the objects' mechanisms (latches, detents)
after every step. :meth:`Simulation.object_states` gives the measurements (object poses,
joint positions, latches) that the motion engine and the facts readback work from.
The same world, seed and command sequence give bit-identical trajectories.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from costeer.errors import InputError, RobotError, format_choices
from costeer.geometry import Pose
from costeer.objects import ObjectModel
from costeer.objects.state import ObjectState, initial_state
from costeer.robot.controllers import DEFAULT_LIMITS, ControllerLimits
from costeer.sim.mechanisms import Detent, Latch
from costeer.sim.robot import SimRobot
from costeer.sim.scene import Scene
from costeer.world import WORLD

__all__ = ["CONTROL_RATE_HZ", "Simulation"]

CONTROL_RATE_HZ = 100.0
"""Default rate of the Cartesian controllers [Hz]."""


class Simulation:
    """A MuJoCo simulation of a scene with its robots."""

    def __init__(self, scene: Scene, *, control_rate_hz: float = CONTROL_RATE_HZ,
                 limits: ControllerLimits = DEFAULT_LIMITS):
        import mujoco

        self.scene = scene
        self.model = scene.model
        self.data = mujoco.MjData(self.model)
        dt = float(self.model.opt.timestep)
        self.steps_per_tick = max(1, round(1.0 / (control_rate_hz * dt)))
        rate = 1.0 / (self.steps_per_tick * dt)
        self.latches = {(name, spec.name): Latch.of(self.model, built, spec)
                        for name, built in scene.objects.items()
                        for spec in built.object.latches()}
        """Latches by (instance, latch name)."""
        self.detents = [Detent.of(self.model, built, spec) for built in scene.objects.values()
                        for spec in built.object.detents()]
        self._joints = {name: {j.name: self.model.joint(built.element(j.name))
                               for j in built.object.joints}
                        for name, built in scene.objects.items()}
        self.robots = {name: SimRobot(self, name, rate, limits) for name in scene.robots}
        self._steps = 0
        self.reset()

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def robot(self, instance: str | None = None) -> SimRobot:
        """A robot by instance name; the only one when ``instance`` is None."""
        if instance is None and len(self.robots) == 1:
            return next(iter(self.robots.values()))
        if instance not in self.robots:
            raise RobotError(f"unknown robot instance {instance!r}; "
                             f"{format_choices(str(instance), self.robots, 'robot instances')}")
        return self.robots[instance]

    def reset(self) -> None:
        """Robots at home with open hands, objects at their poses, doors as the facts say."""
        import mujoco

        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        for robot in self.scene.robots.values():
            desc = robot.description
            for joint, value in zip(desc.arm_joints, desc.home, strict=True):
                d.qpos[m.joint(robot.name(joint)).qposadr[0]] = value
            for joint, value in zip(desc.finger_joints, desc.finger_open, strict=True):
                d.qpos[m.joint(robot.name(joint)).qposadr[0]] = value
        init = self.scene.world.init
        for name, built in self.scene.objects.items():
            joints, latched = initial_state(built.object, init)
            for joint, q in joints.items():
                d.qpos[self._joints[name][joint].qposadr[0]] = q
            for latch, engaged in latched.items():
                self.latches[(name, latch)].set(d, latched=engaged)
        mujoco.mj_forward(m, d)
        for sim_robot in self.robots.values():
            sim_robot.reset()
        mujoco.mj_forward(m, d)  # sensors with the servos holding the initial configuration
        self._steps = 0

    def step(self, duration_s: float) -> None:
        """Advance by ``duration_s`` (rounded to whole physics steps)."""
        import mujoco

        if duration_s < 0:
            raise InputError(f"step duration must be >= 0, got {duration_s}")
        n = round(duration_s / self.model.opt.timestep)
        m, d = self.model, self.data
        robots = list(self.robots.values())
        mechanisms: list[Latch | Detent] = [*self.latches.values(), *self.detents]
        k = self.steps_per_tick
        # Between calls the data are "after mj_step1": positions, velocities, frames and the
        # joint sensors belong to the current state; the wrist force/torque reading (an
        # acceleration-stage sensor) is one physics step old, like a real sensor's latency.
        for _ in range(n):
            if self._steps % k == 0:
                for robot in robots:
                    robot.control_tick()
            mujoco.mj_step2(m, d)
            for mechanism in mechanisms:
                mechanism.update(d)
            mujoco.mj_step1(m, d)
            self._steps += 1

    # -- frames -------------------------------------------------------------------------
    def frame_pose(self, name: str) -> Pose:
        """``T_world_frame`` of any named frame (see :mod:`costeer.robot.interface`)."""
        if name == WORLD:
            return Pose.identity()
        info = self.scene.frame(name)
        d = self.data
        if info.site is not None:
            i = self.model.site(info.site).id
            return Pose(d.site_xmat[i].reshape(3, 3), d.site_xpos[i])
        i = self.model.body(info.body).id
        T_world_body = Pose(d.xmat[i].reshape(3, 3), d.xpos[i])
        return T_world_body @ info.offset

    def body_pose(self, body: str) -> Pose:
        i = self.model.body(body).id
        return Pose(self.data.xmat[i].reshape(3, 3), self.data.xpos[i])

    def object_models(self) -> Mapping[str, ObjectModel]:
        """The resolved template of every object in the scene, by instance."""
        return {name: built.object for name, built in self.scene.objects.items()}

    def object_states(self) -> dict[str, ObjectState]:
        """Every object as measured now: pose, joint positions and velocities, latches."""
        d = self.data
        out = {}
        for name in self.scene.objects:
            joints = self._joints[name]
            out[name] = ObjectState(
                self.body_pose(name),
                {j: float(d.qpos[jt.qposadr[0]]) for j, jt in joints.items()},
                {j: float(d.qvel[jt.dofadr[0]]) for j, jt in joints.items()},
                {la: latch.engaged(d) for (inst, la), latch in self.latches.items()
                 if inst == name})
        return out

    def qpos(self) -> np.ndarray:
        return self.data.qpos.copy()

    @property
    def truth(self) -> Any:
        from costeer.sim.truth import GroundTruth

        return GroundTruth(self)
