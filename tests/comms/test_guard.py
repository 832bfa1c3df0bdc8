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


class _Arm:
    """Just enough of the robot Protocol: a clock, a snapshot, commands, hold."""

    info = SimpleNamespace(hand_frame="hand")

    def __init__(self) -> None:
        self.time_s = 0.0
        self.holding = False
        self.commands = 0

    def state(self, frames=()):
        return SimpleNamespace(joint_names=("j1",), q=np.zeros(1), qd=np.zeros(1),
                               fingers=np.zeros(2), frames={"hand": Pose.identity()})

    def command_pose(self, frame, T, *, track_orientation=True) -> None:
        self.holding = False
        self.commands += 1

    def hold(self) -> None:
        self.holding = True

    def step(self, duration_s: float) -> None:
        self.time_s += duration_s


def _station(url: str, stop_after_s: float, resume_after_s: float, beat_until_s: float,
             acks: list, presses: list) -> None:
    """Heartbeats at 20 Hz; Stop (one press, repeated until acked); then resume."""
    bus = Bus(url)
    bus.on("STOP_ACK", acks.append)
    t0 = time.monotonic()
    resumed = False
    while time.monotonic() - t0 < beat_until_s:
        hb = t.heartbeat_t()
        hb.utime, hb.sender = now_us(), "station"
        bus.publish("STATION_HEARTBEAT", hb)
        el = time.monotonic() - t0
        if el > stop_after_s and not acks:
            if not presses:
                presses.append(now_us())
            s = t.stop_t()
            s.utime, s.stop_id = presses[0], 7
            bus.publish("STOP", s)
        if acks and el > resume_after_s and not resumed:
            c = t.operator_command_t()
            c.utime, c.kind = now_us(), "resume"
            bus.publish("OPERATOR_COMMAND", c)
            resumed = True
        bus.poll(0.05)


def test_stop_holds_until_resume_and_is_acknowledged_with_the_hold_time(networks) -> None:
    url = networks[0]
    arm = _Arm()
    guard = GuardedRobot(arm, url, realtime=False).start()
    acks: list = []
    presses: list = []
    station = threading.Thread(target=_station, args=(url, 0.3, 0.8, 1.5, acks, presses))
    guard.last_heartbeat_s = time.monotonic()
    station.start()
    t0 = time.monotonic()
    held_s = 0.0
    while time.monotonic() - t0 < 1.4:
        guard.command_pose("hand", Pose.identity())
        before = time.monotonic()
        guard.step(0.01)
        held_s = max(held_s, time.monotonic() - before)  # step() blocks while holding
        time.sleep(0.005)
    station.join()
    guard.close()
    assert 0.3 < held_s < 1.0 and acks
    ack = acks[0]
    assert ack.stop_id == 7 and 0 < ack.utime_holding - presses[0] < 50_000  # held at once
    assert guard.time_s < arm.time_s - 0.2  # the SCT clock stood still while holding


def test_heartbeat_loss_holds_and_only_resume_releases(networks) -> None:
    station = Bus(networks[0])
    arm = _Arm()
    guard = GuardedRobot(arm, networks[0], heartbeat_timeout_s=0.2, realtime=False).start()
    guard.armed = True  # executing
    guard.last_heartbeat_s = time.monotonic() - 1.0  # the station went silent a second ago
    deadline = time.monotonic() + 2.0  # the link thread latches it on its next round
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
    for _ in range(5):
        station.publish("STATION_HEARTBEAT", hb)
        cmd = t.operator_command_t()
        cmd.utime, cmd.kind = now_us(), "resume"
        station.publish("OPERATOR_COMMAND", cmd)
        if released.wait(0.05):
            break
    thread.join(timeout=2.0)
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
