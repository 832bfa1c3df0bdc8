"""The robot side's guard: Stop holds the arm and is acknowledged, heartbeat loss holds,
only the operator's resume lets it move again (LCM on loopback, a stand-in robot)."""

from __future__ import annotations

import threading
import time
from types import SimpleNamespace

import numpy as np

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.geometry import Pose
from costeer.remote import Bus, GuardedRobot, now_us
from costeer.robot import RobotState, Wrench


class _Arm:
    """Just enough of the robot Protocol: a clock, a snapshot, commands, hold."""

    info = SimpleNamespace(hand_frame="hand")

    def __init__(self) -> None:
        self.time_s = 0.0
        self.holding = False
        self.commands = 0

    def state(self, frames=()):
        return RobotState(self.time_s, ("j1",), np.zeros(1), np.zeros(1), np.zeros(2),
                          Wrench(np.zeros(3), np.zeros(3)), {"hand": Pose.identity()})

    def command_pose(self, frame, T, *, track_orientation=True, posture=None) -> None:
        self.holding = False
        self.commands += 1

    def hold(self) -> None:
        self.holding = True

    def step(self, duration_s: float) -> None:
        self.time_s += duration_s


HANG_S = 30.0
"""Every wait here is for an event; this only bounds a hang (it is not a speed expected)."""


def _until(condition, what: str) -> None:
    deadline = time.monotonic() + HANG_S
    while not condition():
        assert time.monotonic() < deadline, f"never: {what}"
        time.sleep(0.01)


def _heartbeats(url: str, stop: threading.Event) -> None:
    """The station is alive: heartbeats at 20 Hz until told to stop."""
    bus = Bus(url)
    while not stop.is_set():
        hb = t.heartbeat_t()
        hb.utime, hb.sender = now_us(), "station"
        bus.publish("STATION_HEARTBEAT", hb)
        stop.wait(0.05)


def test_stop_holds_until_resume_and_is_acknowledged_with_the_hold_time(networks) -> None:
    url = networks[0]
    arm = _Arm()
    guard = GuardedRobot(arm, url, realtime=False).start()
    station = Bus(url)
    acks: list = []
    station.on("STOP_ACK", acks.append)
    done = threading.Event()
    beats = threading.Thread(target=_heartbeats, args=(url, done))
    guard.last_heartbeat_s = time.monotonic()
    beats.start()
    steps: list[float] = []

    def executor() -> None:
        while not done.is_set():
            guard.command_pose("hand", Pose.identity())
            guard.step(0.01)  # blocks while holding
            steps.append(guard.time_s)
            time.sleep(0.005)

    thread = threading.Thread(target=executor)
    try:
        guard.command_pose("hand", Pose.identity())
        guard.step(0.01)
        assert arm.commands == 1 and not arm.holding  # it moves

        # Stop while no executor step runs: the link thread itself holds the arm, at once
        press = t.stop_t()
        press.utime, press.stop_id = now_us(), 7

        def acked() -> bool:
            station.publish("STOP", press)  # repeated until acknowledged, as the station does
            station.poll(0.05)
            return bool(acks)

        _until(acked, "STOP_ACK")
        ack = acks[0]
        assert ack.stop_id == 7 and press.utime <= ack.utime_holding <= now_us()
        assert arm.holding and guard.must_hold() == "stop"

        # the executor's next step blocks; the physics runs on, the SCT's clock does not
        arm_time_at_hold = arm.time_s
        thread.start()
        _until(lambda: arm.time_s >= arm_time_at_hold + 0.3, "the held arm's physics runs")
        assert not steps and arm.commands == 1 and arm.holding  # no step, no command got out

        resume = t.operator_command_t()
        resume.kind = "resume"

        def resumed() -> bool:
            resume.utime = now_us()
            station.publish("OPERATOR_COMMAND", resume)
            station.poll(0.05)
            return len(steps) >= 3

        _until(resumed, "moving again after resume")
        assert arm.commands > 1 and not arm.holding
        assert guard.time_s <= arm.time_s - 0.3 + 1e-9  # the time held does not count
        # nor on the snapshot's clock, which the executor's state timeouts count by
        assert guard.state().time_s <= arm.time_s - 0.3 + 1e-9
    finally:
        done.set()
        beats.join()
        if thread.ident is not None:
            thread.join(timeout=HANG_S)
        guard.close()


def test_heartbeat_loss_holds_and_only_resume_releases(networks) -> None:
    station = Bus(networks[0])
    arm = _Arm()
    guard = GuardedRobot(arm, networks[0], heartbeat_timeout_s=0.2, realtime=False).start()
    guard.armed = True  # executing
    guard.last_heartbeat_s = time.monotonic() - 1.0  # the station went silent a second ago
    deadline = time.monotonic() + HANG_S  # the link thread latches it on its next round
    while guard.must_hold() != "heartbeat_lost" and time.monotonic() < deadline:
        time.sleep(0.01)
    assert guard.must_hold() == "heartbeat_lost"
    released = threading.Event()

    def robot() -> None:
        guard.step(0.01)
        released.set()

    thread = threading.Thread(target=robot)
    thread.start()
    time.sleep(0.3)
    assert not released.is_set() and arm.holding
    hb = t.heartbeat_t()
    hb.utime = now_us()
    station.publish("STATION_HEARTBEAT", hb)  # the station is back: still holding
    time.sleep(0.1)
    assert not released.is_set()
    deadline = time.monotonic() + HANG_S
    while time.monotonic() < deadline:  # heartbeat and resume until it moves again
        hb.utime = now_us()
        station.publish("STATION_HEARTBEAT", hb)
        cmd = t.operator_command_t()
        cmd.utime, cmd.kind = now_us(), "resume"
        station.publish("OPERATOR_COMMAND", cmd)
        if released.wait(0.05):
            break
    thread.join(timeout=HANG_S)
    guard.close()
    assert released.is_set()


def test_only_the_link_thread_judges_a_heartbeat_loss_while_executing(networks) -> None:
    """After the executor held the GIL for a while (a motion planned in a C extension) the
    heartbeats that came meanwhile are still unread: the executor's thread must not call that
    a loss (it would demand a resume for nothing); the link thread reads them first."""
    arm = _Arm()
    guard = GuardedRobot(arm, networks[0], heartbeat_timeout_s=0.2, realtime=False)
    guard.armed = True  # executing, and the link thread has not run (not started here)
    guard.last_heartbeat_s = time.monotonic() - 1.0
    assert guard.must_hold() == ""
    guard.step(0.01)  # moves on without waiting for a resume
    assert not arm.holding
    guard.armed = False  # idle: silence means no plan may start
    assert guard.must_hold() == "heartbeat_lost"
    guard.close()
