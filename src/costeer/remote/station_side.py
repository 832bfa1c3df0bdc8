"""A minimal operator side without a UI: plan, send for execution, watch, press Stop.

It plans the goal with Fast Downward here (task planning is the operator's) and its motions
for review (the motion check, from the world model), sends the SCT and those motions as an
approved plan (``approve``: the operator's approval, given up front), answers a motion the
robot must replan as ``replans`` says (:class:`~costeer.remote.station_approval
.ReplanAnswers`: hold, ask at the terminal, approve, reject, or allow local replanning),
keeps the heartbeat going at 4 Hz, and follows the robot's state and SCT status. With
``stop_at_s`` it presses Stop that long after the robot started, repeats it every 0.2 s
until acknowledged, and says ``resume`` ``resume_after_s`` later. With ``level="shared"`` a
simulated person at the station steers (:mod:`costeer.remote.station_user`). The viser
station over LCM is :class:`~costeer.ui.remote_session.RemoteSession` (``costeer station
--ui``).

A station started while the robot executes (the operator's machine restarted mid-task)
attaches to the running SCT instead of planning: it shows where the robot is, and the robot
keeps holding (its heartbeat rule) until an operator says resume (``resume_held``: this
station says it). When the robot is silent for ``robot_timeout_s`` the report says
``robot disconnected``; a robot side that comes back without the plan (restarted) ends the
run as ``lost`` -- the station does not start the task again by itself.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import Bus, now_us
from costeer.remote.plan_msg import approved_plan
from costeer.remote.station_approval import ReplanAnswers
from costeer.remote.station_planning import plan_and_review, while_listening
from costeer.remote.station_user import StationUser

__all__ = ["StationReport", "StationRun", "run_station"]


@dataclass(frozen=True)
class StationRun:
    """What the station does in one run."""

    lcm_url: str
    stop_at_s: float | None = None
    resume_after_s: float = 2.0
    timeout_s: float = 300.0
    connect_timeout_s: float = 60.0
    attach_wait_s: float = 2.5
    """Listen this long for a running SCT to attach to before planning (the robot side
    publishes its status once a second)."""
    robot_timeout_s: float = 2.0
    """No robot state or heartbeat for this long: the robot is disconnected."""
    resume_held: bool = False
    """Say resume when the robot holds after a station or link loss (approval up front)."""
    watch: bool = False
    """Only watch: wait for an executing SCT and follow it; send nothing (no plan, heartbeat,
    Stop or resume) -- for a second operator's screen, or a replay (``costeer replay``)."""
    level: str = "supervised"
    """``supervised`` (the Automaton steers) or ``shared`` (a simulated person at this
    station steers through the link: :class:`~costeer.remote.station_user.StationUser`)."""
    user_seed: int = 0
    input_hz: float = 50.0
    """How often the person's input is read and sent in shared control."""
    replans: str = "hold"
    """A motion the robot must plan anew (:mod:`costeer.remote.approval`): ``hold`` (say
    so, answer nothing: the robot holds), ``ask`` at the terminal, ``approve`` or ``reject``
    each, or ``local`` (allow local replanning: the robot does not ask)."""
    review_motions: bool = True
    """Plan the SCT's motions here for review and send them with the plan (the robot side
    executes them as approved; without them every motion waits for approval)."""


@dataclass
class StationReport:
    """What the station saw."""

    plan: list[str]
    success: bool = False
    phase: str = "idle"
    task_time_s: float | None = None
    states_hz: float = 0.0
    state_latency_s: list[float] = field(default_factory=list)
    stop_latency_s: list[float] = field(default_factory=list)
    """From the press (station clock) to the arm holding (robot clock) [s]."""
    stop_ack_s: list[float] = field(default_factory=list)
    """From the press to the acknowledgement arriving here [s]."""
    events: int = 0
    shaper_stats: list[Any] = field(default_factory=list)
    reason: str = ""
    attached: bool = False
    """The robot was already executing an SCT: this station followed it, planned nothing."""
    connected: bool = False
    """The robot was heard from in the last ``robot_timeout_s`` (live)."""
    disconnects: int = 0
    hold_reason: str = ""
    """Why the robot holds now ('' when it moves), from its state."""
    holds: list[str] = field(default_factory=list)
    """Each hold seen, in order (stop, heartbeat_lost, ...)."""
    motion_requests: list[dict[str, Any]] = field(default_factory=list)
    """Each replanned motion the robot asked to approve, and the answer."""
    reviewed_motions: int = 0
    """Planned motions sent with the plan for the robot to execute as approved."""

    def to_dict(self) -> dict[str, Any]:
        lat = sorted(self.state_latency_s)
        return {"plan": self.plan, "success": self.success, "phase": self.phase,
                "task_time_s": self.task_time_s, "state_rate_hz": self.states_hz,
                "state_latency_p99_s": lat[int(0.99 * (len(lat) - 1))] if lat else None,
                "stop_latency_s": self.stop_latency_s, "stop_ack_s": self.stop_ack_s,
                "events": self.events, "reason": self.reason, "attached": self.attached,
                "disconnects": self.disconnects, "holds": self.holds,
                "reviewed_motions": self.reviewed_motions,
                "motion_requests": self.motion_requests}


def run_station(world: Any, library: Any, goal: Any, run: StationRun,
                on_tick: Any = None, say: Any = None) -> StationReport:
    """Plan (or attach), send, watch until the robot reports done or failed (or timeout);
    ``say`` prints a line for the operator (the replanning requests)."""
    bus = Bus(run.lcm_url)
    answers = None if run.watch else ReplanAnswers(bus, run.replans, say or (lambda _s: None))
    seen: dict[str, Any] = {"status": None, "robot_s": None, "acks": {}, "holding": False}
    states: list[float] = []
    report = StationReport([])

    def on_state(msg: t.robot_state_t) -> None:
        seen["robot_s"], seen["holding"] = time.monotonic(), msg.holding
        if msg.hold_reason != report.hold_reason and msg.hold_reason:
            report.holds.append(msg.hold_reason)
        report.hold_reason = msg.hold_reason if msg.holding else ""
        states.append(time.time())
        if not seen.get("busy"):  # a wait in this process's queue is the station's
            report.state_latency_s.append(time.time() - msg.utime / 1e6)

    bus.on("ROBOT_STATE", on_state)
    bus.on("ROBOT_HEARTBEAT", lambda msg: seen.__setitem__("robot_s", time.monotonic()))
    bus.on("SCT_STATUS", lambda msg: seen.__setitem__("status", msg))
    bus.on("SCT_EVENT", lambda msg: setattr(report, "events", report.events + 1))
    bus.on("STOP_ACK", lambda msg: seen["acks"].setdefault(msg.stop_id, (msg, time.time())))
    bus.on("SHAPER_STATS_ROBOT", report.shaper_stats.append)
    hb = t.heartbeat_t()
    hb.sender = "station"

    def beat() -> None:
        hb.utime, hb.seq = now_us(), hb.seq + 1
        bus.publish("STATION_HEARTBEAT", hb)

    def executing() -> bool:
        st = seen["status"]
        return st is not None and bool(st.sct_id) and st.phase in ("running", "holding")

    t0 = time.monotonic()
    wait_s = run.connect_timeout_s if run.watch else run.attach_wait_s
    while time.monotonic() - t0 < wait_s and \
            (seen["status"] is None or (run.watch and not executing())):
        bus.poll(0.05)
    status = seen["status"]
    plan = t.plan_t()
    user: StationUser | None = None
    if executing():
        plan.plan_id, report.attached = status.sct_id, True  # restarted mid-task: follow it
    elif run.watch:
        report.reason = f"no SCT executing within {wait_s:g} s"
        return report
    else:
        task, motions = while_listening(bus, beat, seen,
                                        lambda: plan_and_review(world, library, goal, run))
        report.plan = [str(s) for s in task.sct.plan] if task.sct else []
        if not task.found or task.sct is None:
            report.reason = f"no plan: {task.result.reason}"
            return report
        report.reviewed_motions = len(motions)
        plan = approved_plan(task, run.level, motions, local_replan=run.replans == "local")
        if run.level == "shared":
            user = StationUser(task.sct, plan.plan_id, run.user_seed)
            bus.on("SCT_GUIDANCE", user.on_guidance)
    t_input = 0.0
    t0 = time.monotonic()
    t_beat = t_plan = t_held = 0.0
    t_running: float | None = None
    stop: t.stop_t | None = None
    t_stop_sent = t_resume_sent = 0.0
    resumed = False
    while time.monotonic() - t0 < run.timeout_s:
        wall = time.monotonic()
        bus.poll(0.01)
        if wall - t_beat >= 0.25 and not run.watch:
            beat()
            t_beat = wall
        heard = seen["robot_s"]
        connected = heard is not None and wall - heard < run.robot_timeout_s
        if report.connected and not connected:
            report.disconnects += 1
        report.connected = connected
        status = seen["status"]
        running = status is not None and status.sct_id == plan.plan_id
        if t_running is not None and status is not None and not running:
            report.phase = "lost"
            report.reason = (f"robot restarted: plan {plan.plan_id} is no longer executing "
                             f"(the robot reports {status.phase!r})")
            break
        if not running and t_running is None and connected and not report.attached \
                and wall - t_plan > 3.0:
            plan.utime = now_us()
            bus.publish("PLAN", plan)  # again until the robot reports it running
            t_plan = wall
        if heard is None and wall - t0 > run.connect_timeout_s:
            report.reason = "robot disconnected: no state or heartbeat"
            return report
        if running and t_running is None:
            t_running = wall
        if running and status.phase in ("done", "failed"):
            report.phase = status.phase
            report.success = status.phase == "done"
            report.task_time_s = wall - (t_running or wall)
            break
        if running and run.resume_held and not run.watch and connected and \
                report.hold_reason == "heartbeat_lost" and wall - t_held >= 1.0:
            _say(bus, "resume")  # the operator's approval to go on, given up front
            t_held = wall
        if user is not None and running and wall - t_input >= 1.0 / run.input_hz:
            sample = user.sample()
            if sample is not None:
                bus.publish("SHARED_INPUT", sample)
            t_input = wall
        if t_running is not None and run.stop_at_s is not None and not run.watch:
            if stop is None and wall - t_running >= run.stop_at_s:
                stop = t.stop_t()
                stop.utime, stop.stop_id, stop.reason = now_us(), now_us(), "operator"
            if stop is not None and stop.stop_id not in seen["acks"] and \
                    wall - t_stop_sent >= 0.2:
                bus.publish("STOP", stop)  # repeated (same id and press time) until acked
                t_stop_sent = wall
            if stop is not None and stop.stop_id in seen["acks"] and not resumed:
                ack, t_ack = seen["acks"][stop.stop_id]
                if not report.stop_latency_s:
                    report.stop_latency_s.append((ack.utime_holding - stop.utime) / 1e6)
                    report.stop_ack_s.append(t_ack - stop.utime / 1e6)
                if t_resume_sent and not seen["holding"]:
                    resumed = True  # the robot moves again
                elif time.time() - stop.utime / 1e6 >= run.resume_after_s and \
                        wall - t_resume_sent >= 1.0:
                    _say(bus, "resume")  # again until the robot moves
                    t_resume_sent = wall
                    seen["holding"] = True
        if answers is not None:
            answers.tick()
            report.motion_requests = answers.to_list()
        if on_tick is not None:
            on_tick(report, seen["status"])
    else:
        report.reason = f"timed out after {run.timeout_s:g} s"
    if answers is not None:
        report.motion_requests = answers.to_list()
    if t_running is not None and len(states) > 1:
        window = [s for s in states if s >= states[0]]
        report.states_hz = (len(window) - 1) / max(1e-9, window[-1] - window[0])
    return report


def _say(bus: Bus, kind: str) -> None:
    cmd = t.operator_command_t()
    cmd.utime, cmd.kind = now_us(), kind
    bus.publish("OPERATOR_COMMAND", cmd)
