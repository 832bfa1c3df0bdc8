"""The Stop relay: once open, motion commands are dropped, the robot holds, the run ends."""

from __future__ import annotations

import pytest

from costeer.geometry import Pose
from costeer.ui.relay import StoppedByOperator, StopRelay


class FakeRobot:
    def __init__(self) -> None:
        self.calls: list[str] = []
        self.time_s = 0.0

    def command_pose(self, frame, T, *, track_orientation=True,  # type: ignore[no-untyped-def]
                     posture=None):
        self.calls.append("pose")

    def command_joints(self, q):  # type: ignore[no-untyped-def]
        self.calls.append("joints")

    def command_fingers(self, targets):  # type: ignore[no-untyped-def]
        self.calls.append("fingers")

    def hold(self) -> None:
        self.calls.append("hold")

    def step(self, duration_s: float) -> None:
        self.time_s += duration_s
        self.calls.append("step")


def test_closed_relay_forwards() -> None:
    robot = FakeRobot()
    relay = StopRelay(robot)  # type: ignore[arg-type]
    relay.command_pose("hand", Pose.identity())
    relay.command_fingers([0.0, 0.0])
    relay.step(0.01)
    assert robot.calls == ["pose", "fingers", "step"]


def test_open_relay_holds_and_ends_the_run() -> None:
    robot = FakeRobot()
    relay = StopRelay(robot)  # type: ignore[arg-type]
    relay.open()
    relay.command_pose("hand", Pose.identity())
    relay.command_joints([0.0] * 7)
    relay.command_fingers([0.04, 0.04])
    with pytest.raises(StoppedByOperator):
        relay.step(0.01)
    assert robot.calls == ["hold", "step"]  # physics goes on, with the robot holding
    relay.close()
    relay.command_pose("hand", Pose.identity())
    assert robot.calls[-1] == "pose"
