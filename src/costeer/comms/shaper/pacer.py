"""When the shaper's next datagram may leave: a slot per datagram, and a budget per window.

Slots alone (the next datagram ``(B + 28) x 8 / rate`` after one of B bytes) keep the mean at
the rate, but a window of ``window_s`` can still hold one datagram more than the rate's bytes
(on the slow band one 1,050-byte datagram is 8 % of a second at 100 kbps). The window budget
closes that: a datagram goes only if the wire bytes sent in the last ``window_s``, plus its
own, stay within ``rate x window_s``. Its own size, not the largest: while a camera image
keeps the window full, a small robot state or Stop fits into the room the next expiring
bytes leave instead of waiting for a whole fragment's room (``tests/comms/
test_shaper_priority_room.py``). Every datagram counts (data,
parity, keepalive, request). A send is recorded at the time it returned, which is no earlier
than the datagram reached the link, so a sender preempted between deciding and sending cannot
put more than the budget into any window at the link either.
"""

from __future__ import annotations

from collections import deque

__all__ = ["Pacer"]


class Pacer:
    """Slot pacing and a sliding-window byte budget, both in wire bytes."""

    def __init__(self, max_datagram_bytes: int, window_s: float = 1.0):
        self.max_datagram_bytes = max_datagram_bytes
        self.window_s = window_s
        self._sent: deque[tuple[float, int]] = deque()  # (time returned, wire bytes)
        self._in_window = 0
        self._next_slot_s = 0.0

    def window_bytes(self, now_s: float) -> int:
        """Wire bytes sent in the window ending now."""
        # (t + window <= now, the same sum as the wait below: no rounding between the two)
        while self._sent and self._sent[0][0] + self.window_s <= now_s:
            self._in_window -= self._sent.popleft()[1]
        return self._in_window

    def earliest_s(self, now_s: float, rate_bps: float, wire_bytes: int | None = None) -> float:
        """The earliest time the next datagram may go: one of ``wire_bytes`` (default: of
        the largest size)."""
        budget = rate_bps * self.window_s / 8.0
        size = self.max_datagram_bytes if wire_bytes is None else wire_bytes
        excess = self.window_bytes(now_s) + size - budget
        t = self._next_slot_s
        if excess > 0:
            freed = 0
            for t_sent, wire in self._sent:  # wait until enough of the window has passed
                freed += wire
                if freed >= excess:
                    t = max(t, t_sent + self.window_s)
                    break
        return t

    def sent(self, wire_bytes: int, t_decided_s: float, t_returned_s: float,
             rate_bps: float) -> None:
        """A datagram of ``wire_bytes`` went out (decided at one time, returned at another)."""
        self._sent.append((t_returned_s, wire_bytes))
        self._in_window += wire_bytes
        # A late wake-up loses its time rather than saving it up: never above the rate.
        self._next_slot_s = max(self._next_slot_s, t_decided_s) + wire_bytes * 8.0 / rate_bps
