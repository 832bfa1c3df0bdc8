"""The station's side of a replanned motion: the robot's ``MOTION_REQUEST`` and the answer.

The robot side repeats a pending request every 2 s until it hears the decision
(``OPERATOR_COMMAND`` ``approve_motion`` / ``reject_motion`` with the request id), and sends
it once more with its final status; a station answers a request it has decided again
whenever it is repeated (the first answer may have been lost). :class:`ReplanAnswers` is the
headless station's policy; the viser station shows the request and lets the control holder
answer (:class:`~costeer.ui.remote_session.RemoteSession`).
"""

from __future__ import annotations

import queue
import sys
import threading
import time
from collections.abc import Callable
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import Bus, now_us
from costeer.remote.motion_msg import motion_line

__all__ = ["REPLANS", "ReplanAnswers", "send_decision", "send_local_replan"]

REPLANS = ("hold", "ask", "approve", "reject", "local")
"""The headless station's answer to a replanned motion: none (the robot keeps holding),
ask at the terminal, approve or reject each, or allow local replanning (no requests)."""


def _command(bus: Bus, kind: str, argument: str) -> None:
    msg = t.operator_command_t()
    msg.utime, msg.kind, msg.argument = now_us(), kind, argument
    bus.publish("OPERATOR_COMMAND", msg)


def send_decision(bus: Bus, request_id: str, approve: bool) -> None:
    """The operator's answer to one request."""
    _command(bus, "approve_motion" if approve else "reject_motion", request_id)


def send_local_replan(bus: Bus, allowed: bool) -> None:
    """Allow (or forbid) the robot side to replan motions without asking."""
    _command(bus, "local_replan", "on" if allowed else "off")


class ReplanAnswers:
    """Answers the robot's requests by ``policy`` (one of :data:`REPLANS`)."""

    def __init__(self, bus: Bus, policy: str, say: Callable[[str], None],
                 lines: Any = None):
        if policy not in REPLANS:
            raise ValueError(f"unknown replans policy {policy!r}; valid: {', '.join(REPLANS)}")
        self.bus, self.policy, self.say = bus, policy, say
        self.requests: dict[str, t.motion_request_t] = {}
        self.decided: dict[str, bool] = {}
        self.final: dict[str, str] = {}
        self._sent: dict[str, float] = {}
        self._answers: queue.Queue[str] = queue.Queue()
        self._asked: str | None = None
        self._lines = lines if lines is not None else sys.stdin
        self._reader: threading.Thread | None = None
        bus.on("MOTION_REQUEST", self._on_request)

    def _on_request(self, msg: t.motion_request_t) -> None:
        new = msg.request_id not in self.requests
        self.requests[msg.request_id] = msg
        if msg.status != "pending":
            self.final[msg.request_id] = msg.status
            return
        if new:
            self.say(f"robot holds for approval: {motion_line(msg)}")
        if msg.request_id in self.decided:
            self._sent.pop(msg.request_id, None)  # repeated: our answer was lost, send again

    def tick(self) -> None:
        """Decide what is pending by the policy; (re)send decisions."""
        for rid in self.requests:
            if rid in self.final or rid in self.decided:
                continue
            if self.policy in ("approve", "local"):
                self._decide(rid, True)
            elif self.policy == "reject":
                self._decide(rid, False)
            elif self.policy == "ask":
                self._ask(rid)
        wall = time.monotonic()
        for rid, approve in self.decided.items():
            if rid not in self.final and wall - self._sent.get(rid, -1e9) >= 1.0:
                send_decision(self.bus, rid, approve)
                self._sent[rid] = wall

    def _decide(self, rid: str, approve: bool) -> None:
        self.decided[rid] = approve
        self.say(f"station: {'approved' if approve else 'rejected'} {rid}")

    def _ask(self, rid: str) -> None:
        if self._reader is None:
            self._reader = threading.Thread(target=self._read, daemon=True)
            self._reader.start()
        if self._asked != rid:
            self._asked = rid
            self.say(f"approve the replanned motion {rid}? [y/n]")
        try:
            answer = self._answers.get_nowait().strip().lower()
        except queue.Empty:
            return
        if answer in ("y", "yes"):
            self._decide(rid, True)
        elif answer in ("n", "no"):
            self._decide(rid, False)
        else:
            self._asked = None  # ask again

    def _read(self) -> None:
        for line in self._lines:
            self._answers.put(line)

    def to_list(self) -> list[dict[str, Any]]:
        """Each request: its id, state, why, and what became of it."""
        return [{"request_id": rid, "state": m.state_index, "reason": m.reason,
                 "decision": ("approved" if self.decided[rid] else "rejected")
                 if rid in self.decided else None, "robot": self.final.get(rid, "pending")}
                for rid, m in self.requests.items()]
