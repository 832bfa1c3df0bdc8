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
(mirrored into a kinematic copy of the scene for the 3-D view: the robot's joints are the
robot's, the objects are the world model's), ``SCT_STATUS``, ``SCT_EVENT``,
``SCT_GUIDANCE`` (the guide line) and both shapers' statistics; it sends the heartbeat
(4 Hz), the approved plan (again every 3 s until the robot runs it), Stop (every 0.2 s until
acknowledged), the operator's commands and, in shared control, the input of whoever holds
control on ``SHARED_INPUT`` at 50 Hz, time-stamped when read.

A station started while the robot side executes an SCT (the operator's machine restarted
mid-task) *attaches* to it: it asks for the executing plan (``OPERATOR_COMMAND``
``send_plan``, again every 2 s until ``SCT_PLAN`` brings it), then shows that SCT, the robot's
state in it and why it holds, as if it had sent the plan itself; the robot keeps holding
until the operator says Resume. It never sends a plan again once the robot has run it: a
robot side that comes back without it (restarted) is reported, not given the task again.
"""

from __future__ import annotations

import json
import threading
import time
from typing import Any

import numpy as np

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.errors import CosteerError, InputError
from costeer.pipeline import PlannedTask, clip
from costeer.remote.bus import Bus, now_us
from costeer.remote.plan_msg import approved_plan
from costeer.remote.station_user import observation_from_guidance
from costeer.ui.remote_link import (
    RobotMirror,
    channel_rows,
    grasped_by,
    held_objects,
    link_text,
    offered_level,
    review_lines,
)
from costeer.ui.remote_replan import ReplanReview
from costeer.ui.session import Session
from costeer.ui.view import RemoteView
from costeer.world import WorldState

__all__ = ["RemoteSession"]

CONNECTED_S = 3.0
"""The robot counts as connected while its state or heartbeat arrived this recently [s]."""
INPUT_HZ = 50.0
EXECUTING = ("running", "holding", "paused")
"""The robot side's SCT phases while an SCT is under way (a station attaches to it)."""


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
        self._plan: t.plan_t | None = None
        self._sent_sct: Any = None
        self._seen: set[str] = set()  # plans the robot reported executing
        self._attach_id = ""  # the robot's executing SCT this station asks for
        self._stop: t.stop_t | None = None
        self._acks: set[int] = set()
        self._reported: set[str] = set()
        self._check_motions = check_motions
        self._review: tuple[str, ...] = ()
        self._motions: list[t.motion_path_t] = []
        self._checking = False
        self.replan = ReplanReview(self._pub, lambda text: self.note(text))
        self._mirror_of: RobotMirror | None = None
        self._held_now: tuple[Any, tuple[frozenset[str], frozenset[str]]] = (
            None, (frozenset(), frozenset()))
        self.follow_link = follow_link
        """The mode follows the level the link supports until the operator picks one."""
        for channel, fn in (("ROBOT_STATE", self._on_state), ("ROBOT_HEARTBEAT", self._on_beat),
                            ("SCT_STATUS", self._on_status), ("SCT_EVENT", self._on_event),
                            ("SCT_GUIDANCE", self._on_guidance), ("STOP_ACK", self._on_ack),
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
        plan = self._plan
        if self._free(plan) and msg.sct_id and msg.phase in EXECUTING and \
                (plan is None or msg.sct_id != plan.plan_id):
            self._attach_id = msg.sct_id  # executing, and not from here: ask for it
        if plan is None:
            return
        if msg.sct_id != plan.plan_id:
            if plan.plan_id in self._seen and plan.plan_id not in self._reported:
                self._reported.add(plan.plan_id)  # never sent again: the world may have changed
                with self._lock:
                    self.task = None
                self.note(f"robot side restarted: the plan is no longer executing (it reports "
                          f"{msg.phase!r}); plan and approve again")
            return
        self._seen.add(plan.plan_id)
        if msg.phase in ("done", "failed") and plan.plan_id not in self._reported:
            self._reported.add(plan.plan_id)
            self._finished(msg.phase == "done")
        elif old is None or old.state_index != msg.state_index:
            self.version += 1

    def _free(self, plan: t.plan_t | None) -> bool:
        """Following no plan: none sent or attached yet, or the last one has ended."""
        return plan is None or plan.plan_id in self._reported

    def _on_event(self, msg: t.sct_event_t) -> None:
        if msg.kind in ("state_entered", "state_left", "block_effect", "stale_command",
                        "command_fresh", "constraint_active", "constraint_released"):
            return  # the SCT table shows these; the log keeps the rest
        detail = json.loads(msg.detail_json) if msg.detail_json else {}
        text = detail.get("message") or detail.get("reason") or ""
        self.note(f"robot: {msg.kind} {msg.state_name} {clip(str(text), 200)}".rstrip(),
                  headline=msg.kind in ("fault", "stopped", "replanned"))

    def _on_plan(self, msg: t.plan_t) -> None:
        """The robot's executing plan, asked for (attach): follow it as if sent from here."""
        from costeer.sct.export import from_dict

        if not self._free(self._plan) or not msg.plan_id or msg.plan_id != self._attach_id:
            return
        try:
            sct = from_dict(json.loads(msg.sct_json))
        except (ValueError, KeyError, CosteerError) as exc:
            self.note(f"robot: its executing plan could not be read: {clip(str(exc), 200)}")
            self._attach_id = ""
            return
        with self._lock:
            self.source.clear()
            self.source.observation = None
            self._sent_sct, self._plan = sct, msg
            self._seen.add(msg.plan_id)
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
        sct = self._sent_sct
        if sct is not None and self._plan is not None and msg.sct_id == self._plan.plan_id:
            obs = observation_from_guidance(sct, msg)
            if obs is not None:
                if self.source.observation is None or \
                        self.source.observation.state.index != obs.state.index:
                    self.source.state_entered(obs)
                self.source.observation = obs

    def _on_motion_request(self, msg: t.motion_request_t) -> None:
        plan = self._plan
        self.replan.on_request(msg, plan.plan_id if plan is not None else None)

    def _on_ack(self, msg: t.stop_ack_t) -> None:
        with self._link_lock:
            if msg.stop_id not in self._acks:
                self._acks.add(msg.stop_id)
                if self._stop is not None and msg.stop_id == self._stop.stop_id:
                    ms = (msg.utime_holding - self._stop.utime) / 1e3
                    self.note(f"robot holds ({ms:.0f} ms after the press)")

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
            sct = self._sent_sct
            if success and sct is not None:  # the robot side reached the SCT's end
                state = self.state
                for s in sct.states:
                    state = state.apply(s.block_effect)
                self.state = WorldState(state.facts, self.state.poses)
            self.task = None
            self.note("robot: done, the goal reached" if success else "robot: the run failed")
        # planned, so off the live thread (the heartbeat must go on)
        threading.Thread(target=self.refresh_goals, daemon=True).start()

    # -- the live loop (the embedded session steps physics here) -----------------------------
    def _idle_loop(self) -> None:
        t_beat = t_plan = t_stop = t_input = t_ask = 0.0
        hb = t.heartbeat_t()
        hb.sender = "station"
        while self._alive:
            self._bus.poll(0.005)
            wall = time.monotonic()
            if wall - t_beat >= 0.25:
                hb.utime, hb.seq = now_us(), hb.seq + 1
                self._pub.publish("STATION_HEARTBEAT", hb)
                t_beat = wall
            plan, status = self._plan, self._status
            if self._free(plan) and self._attach_id and wall - t_ask >= 2.0 and \
                    (plan is None or plan.plan_id != self._attach_id):
                ask = t.operator_command_t()  # again until SCT_PLAN brings it
                ask.utime, ask.kind, ask.argument = now_us(), "send_plan", self._attach_id
                self._pub.publish("OPERATOR_COMMAND", ask)
                t_ask = wall
            if plan is not None and plan.plan_id not in self._seen | self._reported and \
                    (status is None or status.sct_id != plan.plan_id) and wall - t_plan > 3.0:
                plan.utime = now_us()
                self._pub.publish("PLAN", plan)
                t_plan = wall
            stop = self._stop
            if stop is not None and stop.stop_id not in self._acks and wall - t_stop >= 0.2:
                self._pub.publish("STOP", stop)  # the same id and press time, until acked
                t_stop = wall
            if self.running and wall - t_input >= 1.0 / INPUT_HZ and \
                    "shared" in (self.mode, self.active_mode()):
                self._send_input()
                t_input = wall
            self.replan.resend()
            self._mirror()

    def _send_input(self) -> None:
        from costeer.remote.shared_input import buttons_to_bits

        axes, buttons = self.source.take()
        msg = t.shared_input_t()
        msg.utime, msg.num_axes = now_us(), 3
        msg.axes = [float(v) for v in axes]
        msg.buttons = buttons_to_bits(buttons)
        obs, index = self.source.observation, self.current_index()  # the state shown
        msg.state_index = obs.state.index if obs is not None else (
            index if index is not None else -1)
        self._pub.publish("SHARED_INPUT", msg)

    def _mirror(self) -> None:
        msg, mirror = self._robot_state, self._mirror_of
        if msg is not None and mirror is not None:
            held, grasping = self._held()
            with self.sim_lock:
                mirror.show(msg, held, grasping)

    def _held(self) -> tuple[frozenset[str], frozenset[str]]:
        """The objects the robot carries and those the running state grasps, from the
        executing SCT's progress (the effects of the states left); after the end, of all its
        states; else as last known."""
        sct, plan, status = self._sent_sct, self._plan, self._status
        if sct is None or plan is None or status is None or status.sct_id != plan.plan_id:
            return self._held_now[1]
        left = len(sct.states) if status.phase == "done" else (
            status.state_index if status.phase in EXECUTING else -1)
        key = (plan.plan_id, left)
        if left >= 0 and key != self._held_now[0]:
            self._held_now = (key, (held_objects(sct, left), grasped_by(sct, left)))
        return self._held_now[1]

    # -- the Session interface ----------------------------------------------------------------
    @property
    def connected(self) -> bool:
        return time.monotonic() - self._t_robot < CONNECTED_S

    @property
    def running(self) -> bool:
        plan, status = self._plan, self._status
        return plan is not None and status is not None and status.sct_id == plan.plan_id \
            and status.phase not in ("done", "failed", "idle")

    @property
    def stopped(self) -> bool:
        msg = self._robot_state
        return msg is not None and msg.holding and msg.hold_reason in ("stop", "paused")

    def running_sct(self) -> Any:
        return self._sent_sct if self.running else None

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
        self._review, self._motions = (), []
        if task.found and task.sct is not None and self._check_motions:
            self._checking = True
            threading.Thread(target=self._check, args=(task,), daemon=True).start()
        return task

    def _check(self, task: PlannedTask) -> None:
        """Plan every motion of the SCT here, from the world model, for the operator's review."""
        from costeer.motion.feasibility import check_sct
        from costeer.remote.motion_msg import reviewed_motions

        assert task.sct is not None
        self.note("planning the motions for review ...", headline=False)
        try:
            report = check_sct(task.sct, self.world)
            motions = reviewed_motions(report, task.sct, self.world)
        finally:
            if self.task is task:
                self._checking = False
        with self._lock:
            if self.task is task:
                self._review, self._motions = review_lines(report, task.sct), motions
                verdict = "all feasible" if report.ok else "NOT feasible"
                self.note(f"motions planned for review: {verdict} ({report.time_s:.1f} s)")

    def execute(self) -> None:
        """Approve the reviewed plan: send it to the robot side to execute at the mode's level."""
        with self._lock:
            if not self.connected:
                raise InputError("robot disconnected: nothing arrives from the robot side")
            if self.running:
                raise InputError("already executing; press Stop first")
            status = self._status
            if status is not None and status.sct_id and status.phase in EXECUTING and \
                    (self._plan is None or status.sct_id != self._plan.plan_id):
                raise InputError("the robot side executes another plan: this station "
                                 "attaches to it (wait for it to end)")
            if self.task is None or self.task.sct is None:
                raise InputError("nothing to approve: plan a goal first")
            if self._checking:
                raise InputError("the motions are still being planned for review: approve "
                                 "when they are shown")
            plan = approved_plan(self.task, "shared" if self.mode == "shared" else "supervised",
                                 self._motions, local_replan=self.replan.local_replan)
            self.replan.clear()
            self.source.clear()
            self.source.observation = None
            self._sent_sct, self._plan = self.task.sct, plan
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
        msg = t.stop_t()
        msg.utime = msg.stop_id = now_us()
        msg.reason = "operator"
        with self._link_lock:
            self._stop = msg
        self._pub.publish("STOP", msg)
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
        line = "robot disconnected" if not self.connected else "robot connected"
        if status is not None and self.connected:
            line += (f" · {status.phase} · state {status.state_index + 1}/{status.num_states}"
                     f" {status.state_name} · {status.level}")
        if state is not None and state.holding and self.connected:
            line += f" · HOLDING ({state.hold_reason})"
        level, why = offered_level(station)
        name = "shared control" if level == "shared" else "supervised autonomy"
        offered = f"the link supports: **{name}** ({why})" + (
            "" if self.follow_link else " · mode chosen by the operator")
        return RemoteView(self.connected, line, link_text(robot, station),
                          channel_rows(robot, station), offered, self._review,
                          self._plan is not None and self.running, self.replan.lines(),
                          self.replan.path_m(), self.replan.local_replan)

    def close(self) -> None:
        self._alive = False
        self._idle.join(timeout=2.0)
