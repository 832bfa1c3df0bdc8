"""Supervised autonomy over the link: the robot side executes the motions the operator
approved, and holds for approval when it must plan a new one.

The approved plan (``PLAN``) carries the point-to-point motions the station planned for its
review (:func:`costeer.remote.motion_msg.reviewed_motions`). :class:`ApprovingPlanner` is the
executor's motion planner on the robot side; at a motion state's entry it

1. executes the approved motion of that state as approved (its knots, the first moved to the
   measured arm, sampled and timed as the robot side's planner times its own), when the
   measured state is the one it was planned from: the arm within ``Tolerance.start_rad``
   of its start, the goal (the target as measured now) within ``Tolerance.goal_m`` /
   ``goal_rad`` of where it ends;
2. otherwise -- the arm or the target is elsewhere, the state has no reviewed motion, or a
   recovery replanned the SCT -- plans a new motion from the measured state and, unless the
   operator allowed local replanning, holds the arm, sends the motion on ``MOTION_REQUEST``
   (repeated every ``repeat_s`` until decided) and waits for ``OPERATOR_COMMAND``
   ``approve_motion`` or ``reject_motion`` naming the request. Approved, the new motion runs;
   rejected, the state fails (``motion_not_planned``: the run stops, the arm holds).

``local_replan on|off`` (an ``OPERATOR_COMMAND``, or the plan's ``local_replan``) lets the
robot side replan without asking; the gate is off in shared control (the person steering is
in the loop at every state). Each step is an event-log record: ``motion_as_approved``,
``held_for_approval``, ``motion_approved``, ``motion_rejected``, ``motion_replanned_locally``,
``local_replan_set``.

While it waits, the executor's thread is inside the planner, as while planning: the
simulation is not stepped (the arm holds; the state's clock does not run); the guard's link
thread goes on publishing the state (``holding``, ``awaiting_approval``) and heartbeat, and
obeys Stop.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.motion.checked_motions import Tolerance, differs_from
from costeer.motion.online import MotionPlan, MotionRequest
from costeer.remote.bus import Bus, now_us
from costeer.remote.guard import Shutdown
from costeer.remote.motion_msg import ApprovedMotion, sampled_path_msg

__all__ = ["ApprovalGate", "ApprovingPlanner", "Tolerance"]

AWAITING = "awaiting_approval"
"""The hold reason the robot state shows while a replanned motion waits for the operator."""


class ApprovalGate:
    """The robot side's approvals for one plan: what was approved, the switch, the waits."""

    def __init__(self, lcm_url: str, robot: Any, log: Any, plan: t.plan_t, *,
                 tolerance: Tolerance = Tolerance(), repeat_s: float = 2.0):
        self.robot, self.log, self.tolerance, self.repeat_s = robot, log, tolerance, repeat_s
        self.sct_id = plan.plan_id
        self.level = plan.level or "supervised"
        self.local_replan = bool(plan.local_replan)
        self.approved = {m.state_index: ApprovedMotion.from_msg(m) for m in plan.motions}
        self.replanned = False
        """A recovery replaced the SCT: its states have no approved motions."""
        self._decisions: dict[str, str] = {}
        self._count = 0
        self._bus = Bus(lcm_url)
        self._bus.on("OPERATOR_COMMAND", self._on_command)

    @property
    def asks(self) -> bool:
        """Whether a new motion needs the operator's approval now."""
        return self.level == "supervised" and not self.local_replan

    def observe(self, event: str, record: dict[str, Any]) -> None:
        """An event-log record: a recovery's new SCT has no approved motions."""
        if event == "replanned":
            self.replanned = True

    def poll(self) -> None:
        self._bus.poll(0.0)

    def _on_command(self, msg: t.operator_command_t) -> None:
        if msg.kind in ("approve_motion", "reject_motion"):
            self._decisions.setdefault(msg.argument, msg.kind)
        elif msg.kind == "local_replan":
            on = msg.argument.strip().lower() in ("on", "true", "1", "yes")
            if on != self.local_replan:
                self.local_replan = on
                self.log.write("local_replan_set", self.robot.time_s, allowed=on)
        elif msg.kind == "set_level" and msg.argument in ("supervised", "shared"):
            self.level = msg.argument

    def approved_for(self, state_index: int) -> tuple[ApprovedMotion | None, str]:
        """(the approved motion of a state, or None and why there is none)."""
        if self.replanned:
            return None, "a recovery replanned the SCT"
        motion = self.approved.get(state_index)
        return motion, "" if motion is not None else "the plan has no reviewed motion for it"

    def ask(self, request: MotionRequest, plan: MotionPlan, why: str, state_name: str) -> bool:
        """Hold, send the new motion, wait for the operator; True when approved."""
        assert plan.path is not None
        self._count += 1
        msg = t.motion_request_t()
        msg.request_id = f"{self.sct_id}/{request.state_index}/{self._count}"
        msg.sct_id, msg.state_index, msg.state_name = self.sct_id, request.state_index, state_name
        msg.reason, msg.method = why, plan.path.method
        msg.duration_s = plan.path.duration_s
        d = plan.path.min_distance_m
        msg.min_distance_m = -1.0 if d is None else float(d)
        msg.status = "pending"
        msg.path = sampled_path_msg(request.state_index, request.robot, request.link, plan.path)
        self.robot.hold()
        self.robot.awaiting = AWAITING
        self.log.write("held_for_approval", self.robot.time_s, state=request.state_index,
                       request_id=msg.request_id, reason=why, method=msg.method,
                       duration_s=round(msg.duration_s, 3), samples=msg.path.num_knots)
        t0 = time.monotonic()
        t_sent = -np.inf
        try:
            while True:
                wall = time.monotonic()
                if wall - t_sent >= self.repeat_s:
                    msg.utime = now_us()
                    self._bus.publish("MOTION_REQUEST", msg)
                    t_sent = wall
                self._bus.poll(0.05)
                decision = self._decisions.get(msg.request_id)
                if decision is None and not self.asks:
                    decision = "local"  # the operator allowed local replanning meanwhile
                if decision is not None:
                    break
                if getattr(self.robot, "shutdown", False):
                    raise Shutdown()
        finally:
            self.robot.awaiting = ""
        approved = decision != "reject_motion"
        msg.status, msg.utime = ("approved" if approved else "rejected"), now_us()
        self._bus.publish("MOTION_REQUEST", msg)  # the station closes its prompt
        kind = {"approve_motion": "motion_approved", "reject_motion": "motion_rejected",
                "local": "motion_replanned_locally"}[decision]
        self.log.write(kind, self.robot.time_s, state=request.state_index,
                       request_id=msg.request_id, waited_s=round(time.monotonic() - t0, 2))
        return approved

    def close(self) -> None:
        self._bus = None  # type: ignore[assignment]


class ApprovingPlanner:
    """The executor's motion planner under supervised autonomy (see the module docstring)."""

    def __init__(self, inner: Any, gate: ApprovalGate, state_names: dict[int, str]):
        self.inner, self.gate, self.state_names = inner, gate, state_names

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)  # check_cartesian, models ...

    def plan(self, request: MotionRequest) -> MotionPlan:
        gate, t0 = self.gate, time.perf_counter()
        gate.poll()
        motion, why = gate.approved_for(request.state_index)
        if motion is not None:
            differs = self._differs(motion, request)
            follow = getattr(self.inner, "path_from_knots", None)
            if not differs and follow is not None:
                path = follow(request, motion.names, motion.times_s, motion.starting_at(request))
                if path is not None:
                    gate.log.write("motion_as_approved", gate.robot.time_s,
                                   state=request.state_index,
                                   duration_s=round(path.duration_s, 3))
                    return MotionPlan(True, "as approved", path, time.perf_counter() - t0)
            why = differs or "the robot side's planner cannot follow an approved motion"
        plan = self.inner.plan(request)
        if not plan.ok or plan.path is None:
            return plan  # nothing to approve: the state fails as without approval
        name = self.state_names.get(request.state_index, "")
        if not gate.asks:
            gate.log.write("motion_replanned_locally", gate.robot.time_s,
                           state=request.state_index, reason=why)
            return plan
        if gate.ask(request, plan, why, name):
            return plan
        return MotionPlan(False, f"the operator rejected the replanned motion ({why})",
                          None, plan.plan_time_s)

    def _differs(self, motion: ApprovedMotion, request: MotionRequest) -> str:
        """Why the measured state is not the one ``motion`` was planned from ('' when it is)."""
        return differs_from(self.inner, self.gate.tolerance, motion.names, motion.knots_q,
                            request, "approved")
