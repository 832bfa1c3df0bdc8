"""The viser station's review of a motion the robot side replanned (supervised autonomy).

The robot holds and sends the new motion on ``MOTION_REQUEST`` (:mod:`costeer.remote
.approval`); :class:`ReplanReview` keeps the one pending for the plan this station sent, the
review line (as the plan review's lines) and the link's path for the 3-D view, and sends the
control holder's answer -- again while the robot repeats the request, since an answer may be
lost on the link. It also keeps the "allow local replanning" switch: sent with the plan, and
as an ``OPERATOR_COMMAND`` when changed mid-run.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.errors import InputError
from costeer.remote.bus import Bus
from costeer.remote.motion_msg import motion_line
from costeer.remote.station_approval import send_decision, send_local_replan

__all__ = ["ReplanReview"]


class ReplanReview:
    """The pending replanned motion of this station's plan, and the operator's answers."""

    def __init__(self, pub: Bus, note: Callable[..., None]):
        self._pub, self._note = pub, note
        self._lock = threading.Lock()
        self.pending: t.motion_request_t | None = None
        self.local_replan = False
        """Allow the robot side to replan without asking (default off)."""
        self._decided: dict[str, bool] = {}
        self._sent: dict[str, float] = {}
        self.version = 0

    def on_request(self, msg: t.motion_request_t, plan_id: str | None) -> None:
        if plan_id is None or msg.sct_id != plan_id:
            return
        text = ""
        with self._lock:  # the note takes the session's lock: outside this one
            rid = msg.request_id
            if msg.status == "pending":
                if self.pending is None or self.pending.request_id != rid:
                    self.pending = msg
                    self.version += 1
                    if rid not in self._decided:
                        text = f"robot holds for approval: {motion_line(msg)}"
                self._sent.pop(rid, None)  # repeated: an answer may have been lost
            elif self.pending is not None and self.pending.request_id == rid:
                self.pending = None
                self.version += 1
                text = f"robot: replanned motion {msg.status} (#{msg.state_index})"
        if text:
            self._note(text)

    def on_status(self, msg: t.sct_status_t) -> None:
        """The robot went on (entered the request's state) or ended: nothing is pending any
        more, even when the request's last copy was lost on the link."""
        req = self.pending
        if req is not None and msg.sct_id == req.sct_id and (
                msg.state_index >= req.state_index or msg.phase in ("done", "failed")):
            self.clear()

    def decide(self, approve: bool) -> None:
        """The control holder's answer to the pending motion."""
        with self._lock:
            req = self.pending
            if req is None:
                raise InputError("no replanned motion waits for approval")
            self._decided[req.request_id] = approve
            self._sent[req.request_id] = time.monotonic()
        send_decision(self._pub, req.request_id, approve)
        self._note(f"{'approved' if approve else 'rejected'} the replanned motion "
                   f"#{req.state_index}: sent to the robot")

    def set_local_replan(self, allowed: bool, running: bool) -> None:
        with self._lock:
            self.local_replan = bool(allowed)
            self.version += 1
        if running:
            for _ in range(2):  # OPERATOR_COMMAND has FEC; a second copy costs little
                send_local_replan(self._pub, allowed)
        self._note("local replanning " + ("allowed" if allowed else "needs approval")
                   + (": sent to the robot" if running else " (sent with the next plan)"))

    def resend(self) -> None:
        """Answer again while the robot still shows the request pending (every second)."""
        with self._lock:
            req = self.pending
            if req is None or req.request_id not in self._decided:
                return
            wall = time.monotonic()
            if wall - self._sent.get(req.request_id, -1e9) < 1.0:
                return
            self._sent[req.request_id] = wall
            approve = self._decided[req.request_id]
        send_decision(self._pub, req.request_id, approve)

    def clear(self) -> None:
        with self._lock:
            self.pending = None
            self.version += 1

    def lines(self) -> tuple[str, ...]:
        req = self.pending
        if req is None:
            return ()
        answered = self._decided.get(req.request_id)
        wait = ("waiting for the control holder's approval" if answered is None
                else f"{'approved' if answered else 'rejected'}: waiting for the robot")
        return (motion_line(req), wait)

    def path_m(self) -> tuple[tuple[float, float, float], ...]:
        """The replanned motion's link positions, for the 3-D view (empty: none pending)."""
        req = self.pending
        if req is None:
            return ()
        return tuple((float(p.position_m[0]), float(p.position_m[1]), float(p.position_m[2]))
                     for p in req.path.T_world_link)
