"""A station's attach to the SCT the robot side executes without it (restarted mid-task).

A station that follows no plan (none sent or attached yet, or the last one ended) and sees
the robot's ``SCT_STATUS`` report an SCT under way that is not its own asks for that plan
(``OPERATOR_COMMAND`` ``send_plan`` with the SCT id, again every :data:`ASK_EVERY_S` until
``SCT_PLAN`` brings it: the link may lose the ask or the answer) and follows it as if it had
sent it (:class:`~costeer.ui.remote_session.RemoteSession`). The robot keeps holding until
the operator says Resume.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.errors import CosteerError
from costeer.pipeline import clip
from costeer.remote.bus import Bus, now_us

__all__ = ["ASK_EVERY_S", "EXECUTING", "Attach"]

EXECUTING = ("running", "holding", "paused")
"""The robot side's SCT phases while an SCT is under way (a station attaches to it)."""
ASK_EVERY_S = 2.0
"""The ask for the executing plan is repeated this often until it arrives [s]."""


class Attach:
    """Which executing plan to ask for, the asks, and the answer's check."""

    def __init__(self, pub: Bus, note: Callable[[str], None]):
        self._pub, self._note = pub, note
        self.wanted = ""
        """The robot's executing SCT this station asks for ('' when none)."""
        self._t_ask = -float("inf")

    def on_status(self, msg: t.sct_status_t, free: bool, plan: t.plan_t | None) -> None:
        """The robot executes an SCT, not this station's, and this station follows none:
        ask for it."""
        if free and msg.sct_id and msg.phase in EXECUTING and \
                (plan is None or msg.sct_id != plan.plan_id):
            self.wanted = msg.sct_id

    def resend(self, wall_s: float, free: bool, plan: t.plan_t | None) -> None:
        """From the live loop: ask (again) while the wanted plan has not arrived."""
        if free and self.wanted and wall_s - self._t_ask >= ASK_EVERY_S and \
                (plan is None or plan.plan_id != self.wanted):
            ask = t.operator_command_t()
            ask.utime, ask.kind, ask.argument = now_us(), "send_plan", self.wanted
            self._pub.publish("OPERATOR_COMMAND", ask)
            self._t_ask = wall_s

    def accept(self, msg: t.plan_t, free: bool) -> Any:
        """The SCT of ``msg`` (an ``SCT_PLAN``) when it is the plan asked for, else None (not
        asked for, or unreadable: said, and not asked for again)."""
        from costeer.sct.export import from_dict

        if not free or not msg.plan_id or msg.plan_id != self.wanted:
            return None
        try:
            return from_dict(json.loads(msg.sct_json))
        except (ValueError, KeyError, CosteerError) as exc:
            self._note(f"robot: its executing plan could not be read: {clip(str(exc), 200)}")
            self.wanted = ""
            return None
