"""The station's stop relay: a robot wrapper that the Stop button opens.

The executor drives the robot through this wrapper (it implements the robot Protocol by
delegation). Stop works whoever is steering -- the person, the Automaton, a script -- because
it sits between the executor and the robot, like an emergency-stop relay: once opened, every
motion command is dropped, the robot holds, and the next ``step`` raises
:class:`StoppedByOperator` so that the executor ends the run through its fault path (it holds
the robot and logs the fault). Closing the relay re-arms it for the next run.

Every call takes the simulation lock, so that the viewer thread reads consistent snapshots
while the executor thread steps physics.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence

import numpy as np

from costeer.errors import RobotError
from costeer.geometry import Pose
from costeer.robot.interface import WORLD_FRAME, Robot, RobotInfo, RobotState, Wrench

__all__ = ["StopRelay", "StoppedByOperator"]


class StoppedByOperator(RobotError):
    """The operator pressed Stop; the robot holds still."""


class StopRelay:
    """A :class:`~costeer.robot.Robot` that forwards to ``robot`` until Stop opens it."""

    def __init__(self, robot: Robot, lock: threading.RLock | None = None):
        self._robot = robot
        self.lock = lock or threading.RLock()
        self._open = threading.Event()

    # -- the relay ------------------------------------------------------------------------
    def open(self) -> None:
        """Stop: drop motion commands from now on and hold the robot."""
        self._open.set()
        with self.lock:
            self._robot.hold()

    def close(self) -> None:
        """Re-arm for the next run."""
        self._open.clear()

    @property
    def is_open(self) -> bool:
        return self._open.is_set()

    # -- the robot Protocol ---------------------------------------------------------------
    @property
    def info(self) -> RobotInfo:
        return self._robot.info

    @property
    def time_s(self) -> float:
        return self._robot.time_s

    def state(self, frames: Sequence[str] = ()) -> RobotState:
        with self.lock:
            return self._robot.state(frames)

    def frame_pose(self, name: str) -> Pose:
        with self.lock:
            return self._robot.frame_pose(name)

    def frame_names(self) -> tuple[str, ...]:
        return self._robot.frame_names()

    def wrench(self, frame: str = WORLD_FRAME) -> Wrench:
        with self.lock:
            return self._robot.wrench(frame)

    def command_pose(self, frame: str, T_world_target: Pose, *,
                     track_orientation: bool = True,
                     posture: Sequence[float] | np.ndarray | None = None) -> None:
        if self.is_open:
            return
        with self.lock:
            self._robot.command_pose(frame, T_world_target, track_orientation=track_orientation,
                                     posture=posture)

    def command_joints(self, q: Sequence[float] | np.ndarray) -> None:
        if self.is_open:
            return
        with self.lock:
            self._robot.command_joints(q)

    def command_fingers(self, targets: Sequence[float] | np.ndarray) -> None:
        if self.is_open:
            return
        with self.lock:
            self._robot.command_fingers(targets)

    def hold(self) -> None:
        with self.lock:
            self._robot.hold()

    def step(self, duration_s: float) -> None:
        with self.lock:
            self._robot.step(duration_s)
        if self.is_open:
            raise StoppedByOperator("stopped by the operator; the robot holds still")
