"""The operator station's session when the robot is on the other side of the link (LCM).

:class:`RemoteSession` has the interface of :class:`~costeer.ui.session.Session`, so the
same viser station (:class:`~costeer.ui.app.OperatorStation`, its panels) serves it; what
differs is where things happen. Here, on the operator side: the world model, task planning
(Fast Downward), the motion check of the plan for review (:func:`costeer.motion.feasibility
.check_sct`: every planned motion from the world model, no simulator) and the operator's
input. On the robot side (``costeer robot``): execution, the safety rules, and the motions
actually executed -- the reviewed ones as approved, or new ones planned at a state's entry
from the measured state.

The approved plan carries the motions planned for review; a motion the robot side must plan
anew (the measured state differs) comes back on ``MOTION_REQUEST`` for the control holder to
approve or reject, unless local replanning is allowed (:mod:`costeer.ui.remote_replan`).

The session's live thread talks to this side's LCM network: it follows ``ROBOT_STATE``
(mirrored into a kinematic copy of the scene for the 3-D view:
:class:`~costeer.ui.remote_link.RobotMirror`), ``SCT_STATUS``, ``SCT_EVENT``,
``SCT_GUIDANCE`` (the guide line) and both shapers' statistics; it sends the heartbeat
(4 Hz), the approved plan (again every 3 s until the robot runs it), Stop
(:mod:`costeer.ui.remote_stop`), the operator's commands and, in shared control, the input
of whoever holds control on ``SHARED_INPUT`` at 50 Hz, time-stamped when read.

A station started while the robot side executes an SCT (the operator's machine restarted
mid-task) *attaches* to it (:mod:`costeer.ui.remote_attach`) and follows it as if it had sent
it. It never sends a plan again once the robot has run it: a robot side that comes back
without it (restarted) is reported, not given the task again.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import numpy as np

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.errors import InputError
from costeer.pipeline import PlannedTask, clip
from costeer.remote.background import in_thread
from costeer.remote.bus import Bus, now_us
from costeer.remote.plan_msg import approved_plan
from costeer.remote.shared_input import input_msg
from costeer.remote.station_user import observation_from_guidance
from costeer.ui.remote_attach import EXECUTING, Attach
from costeer.ui.remote_link import (
    Carried,
    RobotMirror,
    channel_rows,
    event_line,
    link_text,
    offered_level,
    robot_line,
)
from costeer.ui.remote_plan import FollowedPlan
from costeer.ui.remote_replan import ReplanReview
from costeer.ui.remote_review import MotionReview
from costeer.ui.remote_stop import StopSender
from costeer.ui.session import Session
from costeer.ui.view import RemoteView
from costeer.world import WorldState

__all__ = ["RemoteSession"]

CONNECTED_S = 3.0
"""The robot counts as connected while its state or heartbeat arrived this recently [s]."""
INPUT_HZ = 50.0


class RemoteSession(Session):
    """A station session over LCM (see the module docstring)."""

    is_remote = True

    def __init__(self, world: Any, library: Any, lcm_url: str, *, follow_link: bool = True,
                 check_motions: bool = True):
        self._bus = Bus(lcm_url)
        self._pub = Bus(lcm_url)
        self._link_lock = threading.RLock()
        self._robot_state: t.robot_state_t | None = None
        self._status: t.sct_status_t | None = None
        self._guidance: t.sct_guidance_t | None = None
        self._stats: dict[str, Any] = {"robot": None, "station": None}
        self._t_robot = -np.inf
        self.followed = FollowedPlan()
        self.review = MotionReview(self.note, enabled=check_motions)
        self.replan = ReplanReview(self._pub, lambda text: self.note(text))
        self.attach = Attach(self._pub, lambda text: self.note(text))
        self.stops = StopSender(self._pub, lambda text: self.note(text))
        self._mirror_of: RobotMirror | None = None
        self._carried = Carried()
        self.follow_link = follow_link
        """The mode follows the level the link supports until the operator picks one."""
        for channel, fn in (("ROBOT_STATE", self._on_state), ("ROBOT_HEARTBEAT", self._on_beat),
                            ("SCT_STATUS", self._on_status), ("SCT_EVENT", self._on_event),
                            ("SCT_GUIDANCE", self._on_guidance), ("STOP_ACK", self.stops.on_ack),
                            ("SCT_PLAN", self._on_plan),
                            ("SHAPER_STATS_ROBOT", self._on_stats),
                            ("MOTION_REQUEST", self._on_motion_request),
                            ("SHAPER_STATS_STATION", self._on_stats)):
            self._bus.on(channel, fn)
        super().__init__(world, library, realtime=True)
        self.message = "Waiting for the robot side; pick or type a goal, then Plan."
        self.mode = "auto"  # until the link is measured
        self._mirror_of = RobotMirror(self.sim, self.relay.info.instance,
                                      self.relay.info.hand_frame)

    # -- what arrives -----------------------------------------------------------------------
    def _on_state(self, msg: t.robot_state_t) -> None:
        with self._link_lock:
            self._robot_state, self._t_robot = msg, time.monotonic()

    def _on_beat(self, _msg: t.heartbeat_t) -> None:
        self._t_robot = time.monotonic()

    def _on_status(self, msg: t.sct_status_t) -> None:
        with self._link_lock:
            old, self._status = self._status, msg
        self.replan.on_status(msg)
        followed = self.followed
        self.attach.on_status(msg, followed.free, followed.plan)
        news = followed.on_status(msg)
        if news == "lost":  # never sent again: the world may have changed
            with self._lock:
                self.task = None
            self.note(f"robot side restarted: the plan is no longer executing (it reports "
                      f"{msg.phase!r}); plan and approve again")
        elif news:
            self._finished(news == "done")
        elif followed.is_of(msg.sct_id) and (old is None or old.state_index != msg.state_index):
            self.version += 1

    def _on_event(self, msg: t.sct_event_t) -> None:
        line = event_line(msg)
        if line is not None:
            self.note(line, headline=msg.kind in ("fault", "stopped", "replanned"))

    def _on_plan(self, msg: t.plan_t) -> None:
        """The robot's executing plan, asked for (attach): follow it as if sent from here."""
        sct = self.attach.accept(msg, self.followed.free)
        if sct is None:
            return
        with self._lock:
            self.source.clear()
            self.source.observation = None
            self.followed.follow(msg, sct, attached=True)
            self.goal_text = msg.goal
            self.task = None
            status = self._status
            where = (f" at state {status.state_index + 1}/{status.num_states}, {status.phase}"
                     if status is not None and status.sct_id == msg.plan_id else "")
            self.note(f"attached to the robot's executing plan for {clip(msg.goal)} "
                      f"({msg.level}){where}; Resume to let it go on if it holds")

    def _on_guidance(self, msg: t.sct_guidance_t) -> None:
        with self._link_lock:
            self._guidance = msg
        sct = self.followed.sct
        if sct is not None and self.followed.is_of(msg.sct_id):
            obs = observation_from_guidance(sct, msg)
            if obs is not None:
                if self.source.observation is None or \
                        self.source.observation.state.index != obs.state.index:
                    self.source.state_entered(obs)
                self.source.observation = obs

    def _on_motion_request(self, msg: t.motion_request_t) -> None:
        plan = self.followed.plan
        self.replan.on_request(msg, plan.plan_id if plan is not None else None)

    def _on_stats(self, msg: t.shaper_stats_t) -> None:
        with self._link_lock:
            self._stats[msg.side] = msg
        if msg.side == "station" and self.follow_link and not self.running:
            level, _why = offered_level(msg)
            if level != self.mode:
                self.mode = level
                self.version += 1

    def _finished(self, success: bool) -> None:
        with self._lock:
            sct = self.followed.sct
            if success and sct is not None:  # the robot side reached the SCT's end
                state = self.state
                for s in sct.states:
                    state = state.apply(s.block_effect)
                self.state = WorldState(state.facts, self.state.poses)
            self.task = None
            self.note("robot: done, the goal reached" if success else "robot: the run failed")
        # planned, so off the live thread (the heartbeat must go on)
        in_thread(self.refresh_goals, "station-goals", on_error=lambda exc: self.note(
            f"the reachable goals could not be listed: {type(exc).__name__}: {exc}"))

    # -- the live loop (the embedded session steps physics here) -----------------------------
    def _idle_loop(self) -> None:
        t_beat = t_input = 0.0
        hb = t.heartbeat_t()
        hb.sender = "station"
        while self._alive:
            self._bus.poll(0.005)
            wall = time.monotonic()
            if wall - t_beat >= 0.25:
                hb.utime, hb.seq = now_us(), hb.seq + 1
                self._pub.publish("STATION_HEARTBEAT", hb)
                t_beat = wall
            self.attach.resend(wall, self.followed.free, self.followed.plan)
            self.followed.resend(wall, self._status, self._pub)
            self.stops.resend(wall)
            if self.running and wall - t_input >= 1.0 / INPUT_HZ and \
                    "shared" in (self.mode, self.active_mode()):
                self._send_input()
                t_input = wall
            self.replan.resend()
            self._mirror()

    def _send_input(self) -> None:
        axes, buttons = self.source.take()
        obs, index = self.source.observation, self.current_index()  # the state shown
        shown = obs.state.index if obs is not None else (index if index is not None else -1)
        self._pub.publish("SHARED_INPUT", input_msg(axes, buttons, shown))

    def _mirror(self) -> None:
        msg, mirror = self._robot_state, self._mirror_of
        if msg is not None and mirror is not None:
            held, grasping = self._carried.now(self.followed.sct, self.followed.plan,
                                               self._status)
            with self.sim_lock:
                mirror.show(msg, held, grasping)

    # -- the Session interface ----------------------------------------------------------------
    @property
    def connected(self) -> bool:
        return time.monotonic() - self._t_robot < CONNECTED_S

    @property
    def running(self) -> bool:
        status = self._status
        return status is not None and self.followed.is_of(status.sct_id) \
            and status.phase not in ("done", "failed", "idle")

    @property
    def stopped(self) -> bool:
        msg = self._robot_state
        return msg is not None and msg.holding and msg.hold_reason in ("stop", "paused")

    def running_sct(self) -> Any:
        return self.followed.sct if self.running else None

    def current_index(self) -> int | None:
        status = self._status
        if not self.running or status is None or status.state_index < 0:
            return None
        return int(status.state_index)

    def active_mode(self) -> str:
        g, status = self._guidance, self._status
        if self.running and status is not None:
            if g is not None and g.sct_id == status.sct_id and now_us() - g.utime < 1e6:
                return "shared" if g.steering == "user" else "auto"
            return "shared" if status.level == "shared" else "auto"
        return self.mode

    def plan(self, goal_text: str) -> PlannedTask:
        task = super().plan(goal_text)
        self.review.start(task, self.world, lambda: self.task, self._lock)
        return task

    def execute(self) -> None:
        """Approve the reviewed plan: send it to the robot side to execute at the mode's level."""
        with self._lock:
            if not self.connected:
                raise InputError("robot disconnected: nothing arrives from the robot side")
            if self.running:
                raise InputError("already executing; press Stop first")
            status = self._status
            if status is not None and status.sct_id and status.phase in EXECUTING and \
                    not self.followed.is_of(status.sct_id):
                raise InputError("the robot side executes another plan: this station "
                                 "attaches to it (wait for it to end)")
            if self.task is None or self.task.sct is None:
                raise InputError("nothing to approve: plan a goal first")
            if self.review.busy:
                raise InputError("the motions are still being planned for review: approve "
                                 "when they are shown")
            plan = approved_plan(self.task, "shared" if self.mode == "shared" else "supervised",
                                 self.review.motions, local_replan=self.replan.local_replan)
            self.replan.clear()
            self.source.clear()
            self.source.observation = None
            self.followed.follow(plan, self.task.sct)
            self.note(f"approved {clip(self.goal_text)}: sent to the robot ({plan.level})")

    def decide_motion(self, approve: bool) -> None:
        """Approve or reject the replanned motion the robot holds for."""
        self.replan.decide(approve)

    def set_local_replan(self, allowed: bool) -> None:
        """Allow the robot side to replan motions without asking (default off)."""
        self.replan.set_local_replan(allowed, self.running)

    def command(self, kind: str, argument: str = "") -> None:
        """An operator command to the robot side: pause, resume, take_over, set_level."""
        msg = t.operator_command_t()
        msg.utime, msg.kind, msg.argument = now_us(), kind, argument
        for _ in range(2):  # OPERATOR_COMMAND has FEC; a second copy costs little
            self._pub.publish("OPERATOR_COMMAND", msg)
        self.note(f"{kind} {argument}".strip() + " sent to the robot")

    def set_mode(self, mode: str) -> None:
        super_modes = ("shared", "auto")
        if mode not in super_modes:
            raise InputError(f"unknown mode {mode!r}; valid modes: shared, auto")
        self.follow_link = False  # the operator overrides what the link offers
        with self._lock:
            self.mode = mode
            self.version += 1
        if self.running:
            self.command("set_level", "shared" if mode == "shared" else "supervised")
        else:
            self.note(f"mode: {mode} (chosen by the operator)")

    def stop(self) -> None:
        self.stops.press()
        self.source.clear()
        self.note("STOP pressed: sent to the robot")

    def reset(self) -> None:
        raise InputError("the robot side is not reset from the station: restart costeer robot")

    def request_view(self, request: Any) -> Any:
        raise InputError("sensor views through the link are not built yet")

    def fit(self, name: str, origin_m: Any, direction: Any) -> Any:
        raise InputError("fitting through the link is not built yet")

    def remote_view(self) -> RemoteView:
        with self._link_lock:
            status, state = self._status, self._robot_state
            robot, station = self._stats["robot"], self._stats["station"]
        line = robot_line(self.connected, status, state)
        level, why = offered_level(station)
        name = "shared control" if level == "shared" else "supervised autonomy"
        offered = f"the link supports: **{name}** ({why})" + (
            "" if self.follow_link else " · mode chosen by the operator")
        return RemoteView(self.connected, line, link_text(robot, station),
                          channel_rows(robot, station), offered, self.review.lines,
                          self.running, self.replan.lines(),
                          self.replan.path_m(), self.replan.local_replan)

    def close(self) -> None:
        self._alive = False
        self._idle.join(timeout=2.0)
