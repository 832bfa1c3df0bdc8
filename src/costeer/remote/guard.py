"""The robot side's safety rules for a remote operator, around any robot behind the Protocol.

:class:`GuardedRobot` is a :class:`costeer.robot.Robot` that wraps another. On every step it
reads the robot side's LCM network and publishes the robot state; it holds the arm when the
operator pressed Stop (acknowledging each Stop with the time the arm was holding) or when the
station's heartbeat has been silent for ``heartbeat_timeout_s``, and resumes only when the
operator says ``resume``. While it holds, the SCT's clock (``time_s``) stands still, so that
state timeouts count only time the robot was allowed to move.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import Bus, now_us

__all__ = ["GuardedRobot", "Shutdown"]


class Shutdown(Exception):
    """The robot-side process was asked to stop."""


class GuardedRobot:
    """A robot that obeys Stop, heartbeat loss and resume from the operator over LCM."""

    def __init__(self, inner: Any, bus: Bus, *, heartbeat_timeout_s: float = 1.0,
                 state_hz: float = 20.0, hold_step_s: float = 0.01, realtime: bool = True):
        self.inner = inner
        self.realtime = realtime
        self._anchor: tuple[float, float] | None = None  # (wall, robot time) of pacing
        self.bus = bus
        self.heartbeat_timeout_s = heartbeat_timeout_s
        self.hold_step_s = hold_step_s
        self._state_period_s = 1.0 / state_hz
        self._t_state = 0.0
        self._t_heartbeat_out = 0.0
        self._seq = 0
        self.last_heartbeat_s: float | None = None
        self.hold_reason = ""
        self._held_s = 0.0
        self._stops: dict[int, int] = {}  # stop_id -> utime_holding (0: not yet holding)
        self._resume_us = 0
        self.shutdown = False
        self.commands: list[t.operator_command_t] = []
        bus.on("STOP", self._on_stop)
        bus.on("STATION_HEARTBEAT", self._on_heartbeat)
        bus.on("OPERATOR_COMMAND", self._on_command)

    # -- the Protocol, delegated -------------------------------------------------------------
    @property
    def info(self) -> Any:
        return self.inner.info

    @property
    def time_s(self) -> float:
        return self.inner.time_s - self._held_s

    def state(self, frames: Sequence[str] = ()) -> Any:
        return self.inner.state(frames)

    def frame_pose(self, name: str) -> Any:
        return self.inner.frame_pose(name)

    def frame_names(self) -> tuple[str, ...]:
        return self.inner.frame_names()

    def wrench(self, frame: str = "world") -> Any:
        return self.inner.wrench(frame)

    def command_pose(self, frame: str, T_world_target: Any, *,
                     track_orientation: bool = True) -> None:
        if not self.hold_reason:
            self.inner.command_pose(frame, T_world_target, track_orientation=track_orientation)

    def command_joints(self, q: Sequence[float]) -> None:
        if not self.hold_reason:
            self.inner.command_joints(q)

    def command_fingers(self, targets: Sequence[float]) -> None:
        if not self.hold_reason:
            self.inner.command_fingers(targets)

    def hold(self) -> None:
        self.inner.hold()

    def step(self, duration_s: float) -> None:
        self.service()
        if self.must_hold():
            self.hold_until_resumed()
            self._anchor = None  # pace from now on: no catching up the time spent holding
        self.inner.step(duration_s)
        if self.realtime:
            self._pace()

    def _pace(self) -> None:
        """Keep the robot's time with the wall clock (a simulation runs faster otherwise)."""
        wall, now = time.monotonic(), self.inner.time_s
        if self._anchor is None or wall - self._anchor[0] - (now - self._anchor[1]) > 0.2:
            self._anchor = (wall, now)  # fell behind by more than 0.2 s: do not rush
            return
        lag = self._anchor[0] + (now - self._anchor[1]) - wall
        if lag > 0:
            time.sleep(lag)

    # -- the rules ---------------------------------------------------------------------------
    def must_hold(self) -> str:
        """Why the robot must hold now ('' when it may move)."""
        if any(v == 0 for v in self._stops.values()):
            return "stop"
        if self.last_heartbeat_s is None or \
                time.monotonic() - self.last_heartbeat_s > self.heartbeat_timeout_s:
            return "heartbeat_lost"
        return ""

    def hold_until_resumed(self) -> None:
        """Hold the arm (physics keeps running in real time) until the operator resumes."""
        self.hold_reason = self.must_hold()
        t_hold_us = now_us()
        self.inner.hold()
        t0 = self.inner.time_s
        try:
            while True:
                wall = time.monotonic()
                self.inner.step(self.hold_step_s)
                self._ack_stops()
                self.service()
                if self.shutdown:
                    raise Shutdown()
                why = self.must_hold()
                if why:
                    self.hold_reason = why
                elif self._resume_us > t_hold_us:
                    break
                time.sleep(max(0.0, self.hold_step_s - (time.monotonic() - wall)))
        finally:
            self._held_s += self.inner.time_s - t0
            self.hold_reason = ""
        self.publish_state(force=True)

    def service(self) -> None:
        """Read the network and publish the robot state and heartbeat when due."""
        self.bus.poll()
        self.publish_state()

    def publish_state(self, force: bool = False) -> None:
        wall = time.monotonic()
        if wall - self._t_heartbeat_out >= 0.25:
            hb = t.heartbeat_t()
            hb.utime, hb.seq, hb.sender = now_us(), self._seq, "robot"
            self.bus.publish("ROBOT_HEARTBEAT", hb)
            self._t_heartbeat_out = wall
        if not force and wall - self._t_state < self._state_period_s:
            return
        self._t_state = wall
        info = self.inner.info
        snap = self.inner.state([info.hand_frame])
        msg = t.robot_state_t()
        msg.utime, msg.seq, msg.sim_time_s = now_us(), self._seq, float(self.time_s)
        self._seq += 1
        msg.num_joints = len(snap.joint_names)
        msg.joint_names = list(snap.joint_names)
        msg.q_rad = [float(v) for v in snap.q]
        msg.qd_rad_s = [float(v) for v in snap.qd]
        T = snap.frames[info.hand_frame]
        msg.T_world_tool.position_m = [float(v) for v in T.translation_m]
        msg.T_world_tool.quat_wxyz = [float(v) for v in T.quat_wxyz]
        msg.gripper_m = float(sum(snap.fingers)) if len(snap.fingers) else 0.0
        msg.holding, msg.hold_reason = bool(self.hold_reason), self.hold_reason
        self.bus.publish("ROBOT_STATE", msg)

    def _ack_stops(self) -> None:
        for stop_id, held in list(self._stops.items()):
            if held == 0:
                self._stops[stop_id] = now_us()
            self._send_ack(stop_id)

    def _send_ack(self, stop_id: int) -> None:
        ack = t.stop_ack_t()
        ack.utime, ack.stop_id, ack.utime_holding = now_us(), stop_id, self._stops[stop_id]
        self.bus.publish("STOP_ACK", ack)

    # -- messages ----------------------------------------------------------------------------
    def _on_stop(self, msg: t.stop_t) -> None:
        if msg.stop_id in self._stops:
            if self._stops[msg.stop_id]:
                self._send_ack(msg.stop_id)  # a repeat: the ack was lost or is on its way
            return
        self._stops[msg.stop_id] = 0
        if not self.hold_reason:
            self.inner.hold()  # at once, before the executor's next tick

    def _on_heartbeat(self, msg: t.heartbeat_t) -> None:
        self.last_heartbeat_s = time.monotonic()

    def _on_command(self, msg: t.operator_command_t) -> None:
        if msg.kind == "resume":
            self._resume_us = max(self._resume_us, now_us())
        elif msg.kind == "shutdown":
            self.shutdown = True
        self.commands.append(msg)
