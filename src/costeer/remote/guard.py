"""The robot side's safety rules for a remote operator, around any robot behind the Protocol.

:class:`GuardedRobot` is a :class:`costeer.robot.Robot` that wraps another. A link thread of
its own reads the robot side's LCM network and publishes the robot state (20 Hz) and the
heartbeat (4 Hz) whatever the executor is doing (planning a motion, say). On ``STOP`` (and
on an ``OPERATOR_COMMAND`` ``pause``) it holds the arm at once -- from that thread, between
two physics steps -- and acknowledges (a Stop) on ``STOP_ACK`` with the time the arm was
holding; it also holds when the station's heartbeat has been silent for
``heartbeat_timeout_s``. Only an operator's ``resume`` sent after the hold began (with the
heartbeat back) lets the executor move the arm again. While it holds, the SCT's clock
(``time_s``) stands still, so that state timeouts count only time the robot could move.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import Bus, now_us

__all__ = ["GuardedRobot", "Shutdown"]


class Shutdown(Exception):
    """The robot-side process was asked to stop."""


class GuardedRobot:
    """A robot that obeys Stop, heartbeat loss and resume from the operator over LCM."""

    def __init__(self, inner: Any, lcm_url: str, *, heartbeat_timeout_s: float = 1.0,
                 state_hz: float = 20.0, hold_step_s: float = 0.01, realtime: bool = True):
        self.inner = inner
        self.realtime = realtime
        self.heartbeat_timeout_s = heartbeat_timeout_s
        self.hold_step_s = hold_step_s
        self._state_period_s = 1.0 / state_hz
        self._lock = threading.RLock()  # the inner robot is used by two threads
        self._anchor: tuple[float, float] | None = None  # (wall, robot time) of pacing
        self._seq = 0
        self.last_heartbeat_s: float | None = None
        self.hold_reason = ""
        self._held_s = 0.0
        self._stops: dict[int, int] = {}  # stop_id -> utime_holding
        self._unreleased: set[int] = set()  # stops not yet followed by a resume
        self._resume_us = 0
        self._latched = ""  # heartbeat loss while armed: held until a resume
        self.armed = False
        """Executing: a heartbeat loss now latches (idle, the robot just waits for it)."""
        self.shutdown = False
        self.awaiting = ""
        """Why the executor holds the arm itself ('' when it does not): shown in the state
        and status like the guard's own holds (``awaiting_approval``: a replanned motion
        waits for the operator, :mod:`costeer.remote.approval`)."""
        self.status: Callable[[], t.sct_status_t] | None = None
        """The SCT status to republish once a second (a station that connects mid-task, or
        after the link was down, learns where the robot is; phase ``holding`` while held)."""
        self.executing_plan: Callable[[], t.plan_t | None] | None = None
        """The plan being executed, sent on ``SCT_PLAN`` when a station asks for it
        (``OPERATOR_COMMAND`` ``send_plan``): a station restarted mid-task shows its SCT."""
        self._bus = Bus(lcm_url)
        self._bus.on("STOP", self._on_stop)
        self._bus.on("STATION_HEARTBEAT", self._on_heartbeat)
        self._bus.on("OPERATOR_COMMAND", self._on_command)
        self._closed = threading.Event()
        self._thread = threading.Thread(target=self._link, name="robot-link", daemon=True)

    def start(self) -> GuardedRobot:
        self._thread.start()
        return self

    def close(self) -> None:
        self._closed.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)

    def __enter__(self) -> GuardedRobot:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- the Protocol, delegated under the lock ----------------------------------------------
    @property
    def info(self) -> Any:
        return self.inner.info

    @property
    def time_s(self) -> float:
        with self._lock:
            return self.inner.time_s - self._held_s

    def state(self, frames: Sequence[str] = ()) -> Any:
        """The inner robot's snapshot, on this robot's clock (:attr:`time_s`: the time held
        does not count), so that a state's timeout counts only time the robot could move."""
        with self._lock:
            snap, held_s = self.inner.state(frames), self._held_s
        return replace(snap, time_s=snap.time_s - held_s) if held_s else snap

    def frame_pose(self, name: str) -> Any:
        with self._lock:
            return self.inner.frame_pose(name)

    def frame_names(self) -> tuple[str, ...]:
        return self.inner.frame_names()

    def wrench(self, frame: str = "world") -> Any:
        with self._lock:
            return self.inner.wrench(frame)

    def command_pose(self, frame: str, T_world_target: Any, *,
                     track_orientation: bool = True,
                     posture: Sequence[float] | np.ndarray | None = None) -> None:
        with self._lock:
            if not self.must_hold():
                self.inner.command_pose(frame, T_world_target,
                                        track_orientation=track_orientation, posture=posture)

    def command_joints(self, q: Sequence[float] | np.ndarray) -> None:
        with self._lock:
            if not self.must_hold():
                self.inner.command_joints(q)

    def command_fingers(self, targets: Sequence[float] | np.ndarray) -> None:
        with self._lock:
            if not self.must_hold():
                self.inner.command_fingers(targets)

    def hold(self) -> None:
        with self._lock:
            self.inner.hold()

    def step(self, duration_s: float) -> None:
        if self.shutdown:
            raise Shutdown()
        if self.must_hold():
            self.hold_until_resumed()
            self._anchor = None  # pace from now on: no catching up the time spent holding
        with self._lock:
            self.inner.step(duration_s)
        if self.realtime:
            self._pace()

    def idle(self, duration_s: float) -> None:
        """Hold the arm and let ``duration_s`` of robot time pass (waiting for a plan)."""
        with self._lock:
            self.inner.hold()
            self.inner.step(duration_s)

    # -- the rules ---------------------------------------------------------------------------
    def must_hold(self) -> str:
        """Why the robot must hold now ('' when it may move).

        While executing, a heartbeat loss counts only once the link thread has latched it:
        that thread reads every queued heartbeat before it judges the silence. The executor's
        thread must not judge it from ``last_heartbeat_s`` itself -- after a motion was planned
        in a C extension that held the GIL for a second, the link thread had no chance to read
        the heartbeats that did arrive, and a resume would be demanded for a loss that never
        happened (found by tests/comms/test_fault_link_down.py under load)."""
        with self._lock:
            if self._unreleased:
                return "stop"
            if self._latched:
                return self._latched
            if self.armed:
                return ""
            if self.last_heartbeat_s is None or \
                    time.monotonic() - self.last_heartbeat_s > self.heartbeat_timeout_s:
                return "heartbeat_lost"
            return ""

    def hold_until_resumed(self) -> None:
        """Hold the arm (physics keeps running in real time) until the operator resumes."""
        t_hold_us = now_us()
        with self._lock:
            self.hold_reason = self.must_hold()
            self.inner.hold()
            t0 = self.inner.time_s
        try:
            while True:
                wall = time.monotonic()
                with self._lock:
                    self.inner.step(self.hold_step_s)
                    why = self.must_hold()
                    if why:
                        self.hold_reason = why
                    elif self._resume_us > t_hold_us:
                        break
                if self.shutdown:
                    raise Shutdown()
                time.sleep(max(0.0, self.hold_step_s - (time.monotonic() - wall)))
        finally:
            with self._lock:
                self._held_s += self.inner.time_s - t0
                self.hold_reason = ""

    def _pace(self) -> None:
        """Keep the robot's time with the wall clock (a simulation runs faster otherwise)."""
        wall, now = time.monotonic(), self.inner.time_s
        if self._anchor is None or wall - self._anchor[0] - (now - self._anchor[1]) > 0.2:
            self._anchor = (wall, now)  # fell behind by more than 0.2 s: do not rush
            return
        lag = self._anchor[0] + (now - self._anchor[1]) - wall
        if lag > 0:
            time.sleep(lag)

    # -- the link thread ---------------------------------------------------------------------
    def _link(self) -> None:
        t_state = t_beat = t_status = 0.0
        held_shown = state_shown = ""  # the hold the last status / state showed
        while not self._closed.is_set():
            self._bus.poll(0.005)
            wall = time.monotonic()
            if wall - t_beat >= 0.25:
                hb = t.heartbeat_t()
                hb.utime, hb.seq, hb.sender = now_us(), self._seq, "robot"
                self._bus.publish("ROBOT_HEARTBEAT", hb)
                t_beat = wall
            # Judge the silence only from what was read after the moment judged: this thread
            # may have been starved (another thread holding the GIL) with heartbeats waiting.
            t_judged = time.monotonic()
            self._bus.poll(0.0)
            with self._lock:
                silent = self.last_heartbeat_s is None or \
                    t_judged - self.last_heartbeat_s > self.heartbeat_timeout_s
                if self.armed and silent and not self._latched:
                    self.inner.hold()  # at once, even while the executor plans a motion
                    self._latched = "heartbeat_lost"
                why = self.must_hold() or self.hold_reason or self.awaiting
            # The status (once a second, and at once when a hold begins or ends) goes out
            # before the state that shows the same hold, so that no one sees them disagree.
            if self.status is not None and (wall - t_status >= 1.0 or why != held_shown):
                msg = self.status()
                if msg.phase == "running" and why:
                    msg.phase = "holding"
                self._bus.publish("SCT_STATUS", msg)
                t_status, held_shown = wall, why
            if wall - t_state >= self._state_period_s or why != state_shown:
                self._publish_state(why)
                t_state, state_shown = wall, why

    def _publish_state(self, holding: str) -> None:
        info = self.inner.info
        with self._lock:
            snap = self.inner.state([info.hand_frame])
            sim_time_s = self.inner.time_s - self._held_s
        msg = t.robot_state_t()
        msg.utime, msg.seq, msg.sim_time_s = now_us(), self._seq, float(sim_time_s)
        self._seq += 1
        msg.num_joints = len(snap.joint_names)
        msg.joint_names = list(snap.joint_names)
        msg.q_rad = [float(v) for v in snap.q]
        msg.qd_rad_s = [float(v) for v in snap.qd]
        T = snap.frames[info.hand_frame]
        msg.T_world_tool.position_m = [float(v) for v in T.translation_m]
        msg.T_world_tool.quat_wxyz = [float(v) for v in T.quat_wxyz]
        msg.gripper_m = float(sum(snap.fingers)) if len(snap.fingers) else 0.0
        msg.holding, msg.hold_reason = bool(holding), holding
        self._bus.publish("ROBOT_STATE", msg)

    def _send_ack(self, stop_id: int) -> None:
        ack = t.stop_ack_t()
        ack.utime, ack.stop_id, ack.utime_holding = now_us(), stop_id, self._stops[stop_id]
        self._bus.publish("STOP_ACK", ack)

    def _on_stop(self, msg: t.stop_t) -> None:
        if msg.stop_id not in self._stops:
            with self._lock:  # waits for at most one physics step
                self.inner.hold()
                self._stops[msg.stop_id] = now_us()
                self._unreleased.add(msg.stop_id)
        self._send_ack(msg.stop_id)  # every repeat too: an earlier ack may have been lost

    def _on_heartbeat(self, msg: t.heartbeat_t) -> None:
        with self._lock:
            self.last_heartbeat_s = time.monotonic()

    def _on_command(self, msg: t.operator_command_t) -> None:
        if msg.kind == "pause":  # the operator's Pause: hold until resume, like a Stop
            with self._lock:
                self.inner.hold()
                self._latched = "paused"
        elif msg.kind == "resume":
            with self._lock:
                self._resume_us = max(self._resume_us, now_us())
                self._unreleased.clear()
                self._latched = ""
        elif msg.kind == "send_plan" and self.executing_plan is not None:
            plan = self.executing_plan()  # answered from this thread, whatever the executor does
            if plan is not None and msg.argument in ("", plan.plan_id):
                self._bus.publish("SCT_PLAN", plan)
        elif msg.kind == "shutdown":
            self.shutdown = True
