"""Stop from a station over the link: sent at once, repeated until the robot side acks it.

Stop has the highest priority and may be lost on the link like any datagram: the station
sends the same message (its id and the press time) every :data:`REPEAT_S` until
``STOP_ACK`` with that id arrives, and says how long after the press the robot held
(``utime_holding``, the robot's clock).
"""

from __future__ import annotations

import threading
from collections.abc import Callable

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import Bus, now_us

__all__ = ["REPEAT_S", "StopSender"]

REPEAT_S = 0.2
"""An unacknowledged Stop is sent again this often [s]."""


class StopSender:
    """The last Stop pressed at this station and the acks seen."""

    def __init__(self, pub: Bus, note: Callable[[str], None]):
        self._pub, self._note = pub, note
        self._lock = threading.Lock()
        self._stop: t.stop_t | None = None
        self._acks: set[int] = set()
        self._t_sent = -float("inf")

    def press(self) -> None:
        """Stop pressed: send it now (and again from :meth:`resend` until acked)."""
        msg = t.stop_t()
        msg.utime = msg.stop_id = now_us()
        msg.reason = "operator"
        with self._lock:
            self._stop = msg
        self._pub.publish("STOP", msg)

    def on_ack(self, msg: t.stop_ack_t) -> None:
        with self._lock:
            if msg.stop_id in self._acks:
                return
            self._acks.add(msg.stop_id)
            stop = self._stop
        if stop is not None and msg.stop_id == stop.stop_id:
            self._note(f"robot holds ({(msg.utime_holding - stop.utime) / 1e3:.0f} ms after "
                       "the press)")

    def resend(self, wall_s: float) -> None:
        """From the live loop: the same id and press time again, until acked."""
        stop = self._stop
        if stop is not None and stop.stop_id not in self._acks and \
                wall_s - self._t_sent >= REPEAT_S:
            self._pub.publish("STOP", stop)
            self._t_sent = wall_s
