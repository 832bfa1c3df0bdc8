"""The plan a station over the link follows: the one it approved, or the robot's it attached to.

The approved plan goes to the robot side on ``PLAN`` again every :data:`RESEND_S` until the
robot's ``SCT_STATUS`` reports it (the link may lose it), and never once the robot has run
it: a robot side that comes back without it (restarted) is reported, not given the task
again, since the world may have changed. Its end (done or failed) is reported once.
"""

from __future__ import annotations

from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import Bus, now_us

__all__ = ["RESEND_S", "FollowedPlan"]

RESEND_S = 3.0
"""The approved plan is sent again this often until the robot reports it [s]."""


class FollowedPlan:
    """The followed plan, its SCT, and what the robot reported of it."""

    def __init__(self) -> None:
        self.plan: t.plan_t | None = None
        self.sct: Any = None
        self._seen: set[str] = set()  # plans the robot reported executing
        self._reported: set[str] = set()  # plans whose end (or loss) was reported
        self._t_sent = -float("inf")

    def follow(self, plan: t.plan_t, sct: Any, *, attached: bool = False) -> None:
        """Follow ``plan`` (approved here, or the robot's executing one when ``attached``:
        never sent)."""
        self.sct, self.plan = sct, plan
        if attached:
            self._seen.add(plan.plan_id)

    @property
    def free(self) -> bool:
        """Following no plan: none sent or attached yet, or the last one has ended."""
        return self.plan is None or self.plan.plan_id in self._reported

    def is_of(self, sct_id: str) -> bool:
        """``sct_id`` (a status's or guidance's) is the followed plan's."""
        return self.plan is not None and sct_id == self.plan.plan_id

    def on_status(self, msg: t.sct_status_t) -> str:
        """What the robot's status says of the followed plan, once each: ``lost`` (it ran
        here and the robot reports another), ``done`` or ``failed``; else ''."""
        plan = self.plan
        if plan is None:
            return ""
        if msg.sct_id != plan.plan_id:
            if plan.plan_id in self._seen and plan.plan_id not in self._reported:
                self._reported.add(plan.plan_id)
                return "lost"
            return ""
        self._seen.add(plan.plan_id)
        if msg.phase in ("done", "failed") and plan.plan_id not in self._reported:
            self._reported.add(plan.plan_id)
            return msg.phase
        return ""

    def resend(self, wall_s: float, status: t.sct_status_t | None, pub: Bus) -> None:
        """From the live loop: send the approved plan until the robot reports it."""
        plan = self.plan
        if plan is not None and plan.plan_id not in self._seen | self._reported and \
                (status is None or status.sct_id != plan.plan_id) and \
                wall_s - self._t_sent > RESEND_S:
            plan.utime = now_us()
            pub.publish("PLAN", plan)
            self._t_sent = wall_s
