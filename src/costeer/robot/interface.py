"""The robot interface: what execution needs from a robot, simulated or real.

Execution talks to a robot only through :class:`Robot`. The MuJoCo simulation
(:class:`costeer.sim.SimRobot`) is one implementation; a driver for a real arm is another.

Frame names (one scheme for every implementation):

- ``"<instance>"`` -- an instance's own frame (``"lab_microwave"``, ``"edan_arm"``: for a
  robot instance the base, i.e. the wheelchair).
- ``"<instance>/<frame>"`` -- a frame of the world file (``"lab_microwave/button_contact"``,
  ``"edan_arm/hand"``). Frames of objects move with their objects.
- ``"<instance>/<set>/<robot>/<entry>"`` -- a frame entry of an object-robot set
  (``"lab_microwave/open/edan_arm/fingertip"``, ``"red_mug/grasp/edan_arm/pre_grasp"``).
- ``"<robot_instance>/<link>"`` -- a link of the robot model (``"edan_arm/panda_hand"``).
- ``"world"`` -- the world frame.

A world-file frame and a link with the same name under one robot instance is an error when
the scene is built. Frames fixed to robot links (``link:`` in the world file, and links
themselves) can be commanded; the others are read-only.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Protocol, runtime_checkable

import numpy as np

from costeer.geometry import Pose

__all__ = ["WORLD_FRAME", "Robot", "RobotInfo", "RobotState", "Wrench", "wrench_in"]

WORLD_FRAME = "world"


def _frozen(values: Sequence[float] | np.ndarray, n: int | None = None) -> np.ndarray:
    array = np.array(values, dtype=float)
    if n is not None and array.shape != (n,):
        raise ValueError(f"expected {n} values, got shape {array.shape}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class Wrench:
    """A force and torque: what the environment applies to the robot at the wrist sensor.

    Expressed in the axes of ``frame`` with the torque taken about that frame's origin.
    """

    force_n: np.ndarray
    """Force [N], shape (3,)."""
    torque_nm: np.ndarray
    """Torque [N m] about the origin of ``frame``, shape (3,)."""
    frame: str = WORLD_FRAME
    """Name of the frame whose axes (and origin, for the torque) express this wrench."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "force_n", _frozen(self.force_n, 3))
        object.__setattr__(self, "torque_nm", _frozen(self.torque_nm, 3))

    @classmethod
    def zero(cls, frame: str = WORLD_FRAME) -> Wrench:
        return cls(np.zeros(3), np.zeros(3), frame)

    def expressed_in(self, T_current_new: Pose, name: str) -> Wrench:
        """The same wrench in frame ``name``, given ``T_current_new`` (that frame in this one).

        The force is rotated; the torque is rotated and moved to the new origin
        (``tau_new = R^T (tau - p x f)``, ``p`` the new origin in the current frame).
        """
        R = T_current_new.rotation
        p = T_current_new.translation_m
        tau = self.torque_nm - np.cross(p, self.force_n)
        return Wrench(R.T @ self.force_n, R.T @ tau, name)

    def along(self, axis: str) -> float:
        """The force component along ``x``, ``y``, ``z`` or ``-x``... of ``frame`` [N]."""
        sign = -1.0 if axis.startswith("-") else 1.0
        index = "xyz".index(axis.lstrip("+-"))
        return sign * float(self.force_n[index])


def wrench_in(native: Wrench, frame: str, frame_pose: Callable[[str], Pose]) -> Wrench:
    """``native`` (as the sensor measured it) expressed in ``frame``, frames resolved by
    ``frame_pose`` (name -> world pose): the one step every robot's ``wrench(frame)`` takes."""
    if frame == native.frame:
        return native
    return native.expressed_in(frame_pose(native.frame).inverse() @ frame_pose(frame), frame)


@dataclass(frozen=True)
class RobotState:
    """One consistent snapshot of the robot, taken after the last physics step."""

    time_s: float
    """Robot clock [s] (simulated time for a simulation)."""
    joint_names: tuple[str, ...]
    """Arm joint names, the order of ``q`` and ``qd``."""
    q: np.ndarray
    """Arm joint positions [rad]."""
    qd: np.ndarray
    """Arm joint velocities [rad/s]."""
    fingers: np.ndarray
    """Finger joint positions [m or rad], in the order of :attr:`RobotInfo.finger_joints`."""
    wrench: Wrench
    """Wrist wrench (environment on robot) in the sensor's frame (:attr:`RobotInfo.wrist_frame`),
    with the static load of the hand (and fingers) compensated."""
    frames: Mapping[str, Pose] = field(default_factory=dict)
    """``T_world_frame`` of the frames asked for in :meth:`Robot.state`."""
    mode: str = "hold"
    """What the controller is doing: ``hold``, ``pose`` or ``joints``."""

    def __post_init__(self) -> None:
        n = len(self.joint_names)
        object.__setattr__(self, "q", _frozen(self.q, n))
        object.__setattr__(self, "qd", _frozen(self.qd, n))
        object.__setattr__(self, "fingers", _frozen(self.fingers))
        object.__setattr__(self, "frames", MappingProxyType(dict(self.frames)))


@dataclass(frozen=True)
class RobotInfo:
    """Static facts about a robot behind the interface."""

    instance: str
    """The robot instance's name in the world file (``edan_arm``)."""
    model: str
    """The robot model (``panda_wheelchair``)."""
    joint_names: tuple[str, ...]
    finger_joints: tuple[str, ...]
    hand_frame: str
    """The frame name of the hand link (``"edan_arm/panda_hand"``)."""
    wrist_frame: str
    """The frame the wrist F/T sensor measures in (origin of the hand link)."""
    q_lower: np.ndarray
    q_upper: np.ndarray
    qd_max: np.ndarray
    """Joint speed limits [rad/s]."""
    finger_lower: np.ndarray
    finger_upper: np.ndarray
    control_rate_hz: float
    """Rate at which the Cartesian controller updates joint targets."""

    def __post_init__(self) -> None:
        for name in ("q_lower", "q_upper", "qd_max", "finger_lower", "finger_upper"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))


@runtime_checkable
class Robot(Protocol):
    """A robot execution can drive: read a snapshot, command targets, advance time."""

    @property
    def info(self) -> RobotInfo:
        """Names, limits and rates of this robot."""
        ...

    @property
    def time_s(self) -> float:
        """The robot clock [s]."""
        ...

    def state(self, frames: Sequence[str] = ()) -> RobotState:
        """A snapshot; ``frames`` names frames whose world poses to include."""
        ...

    def frame_pose(self, name: str) -> Pose:
        """``T_world_frame`` of a named frame (see the module docstring for names)."""
        ...

    def frame_names(self) -> tuple[str, ...]:
        """Every frame name this robot can resolve."""
        ...

    def wrench(self, frame: str = WORLD_FRAME) -> Wrench:
        """The wrist wrench (environment on robot) expressed in a named frame."""
        ...

    def command_pose(self, frame: str, T_world_target: Pose, *,
                     track_orientation: bool = True,
                     posture: Sequence[float] | np.ndarray | None = None) -> None:
        """Track ``T_world_target`` with a frame fixed to the robot (a link or link frame).

        The controller moves there within joint position and speed limits; a target stays
        active until replaced. ``track_orientation=False`` tracks the position only.
        ``posture``: arm joint positions [rad] towards which the controller resolves what
        the target leaves free (a redundant arm's elbow), as given with each target; None:
        the robot's home posture. Execution passes the configurations a Cartesian path was
        checked with (:mod:`costeer.motion.path_posture`).
        """
        ...

    def command_joints(self, q: Sequence[float] | np.ndarray) -> None:
        """Track arm joint positions [rad] (e.g. a planned trajectory's samples)."""
        ...

    def command_fingers(self, targets: Sequence[float] | np.ndarray) -> None:
        """Move the fingers to ``targets`` (one per finger joint) with the grasp force limit."""
        ...

    def hold(self) -> None:
        """Stop: hold the current configuration (drops the Cartesian target)."""
        ...

    def step(self, duration_s: float) -> None:
        """Advance the robot (physics and controller) by ``duration_s`` [s]."""
        ...
