"""One direction of the emulated link: FIFO -> token bucket -> loss -> delay line."""

from __future__ import annotations

import random
from collections import deque
from dataclasses import dataclass

from costeer.comms.link.params import LinkParams

__all__ = ["WINDOW_S", "Direction", "DirectionCounters"]

WINDOW_S = 1.0
"""The window of :attr:`DirectionCounters.max_window_bytes` [s]."""


@dataclass
class DirectionCounters:
    """Packets and bytes (payload) that entered, were dropped at the queue, lost, delivered.

    ``max_window_bytes`` is the most wire bytes (payload and headers) that left the bottleneck
    within any window of ``WINDOW_S``, by the exact leave times: the link's own use, not
    when the relay's thread got round to handing the packets on.
    """

    received: int = 0
    received_bytes: int = 0
    queue_drops: int = 0
    lost: int = 0
    delivered: int = 0
    delivered_bytes: int = 0
    max_queue_bytes: int = 0
    max_window_bytes: int = 0


class Direction:
    """Holds packets as a router would and says which are due for delivery at a time."""

    def __init__(self, params: LinkParams, rng: random.Random, now_s: float):
        self.params = params
        self.counters = DirectionCounters()
        self._rng = rng
        self._queue: deque[bytes] = deque()
        self._queued_bytes = 0
        self._tokens = float(params.burst_bytes)
        self._t_tokens = now_s
        self._line: deque[tuple[float, bytes]] = deque()
        self._last_due_s = 0.0
        self._window: deque[tuple[float, int]] = deque()  # (leave time, wire bytes)
        self._window_bytes = 0

    def set_params(self, params: LinkParams, now_s: float) -> None:
        """Change the link while it runs: queued packets stay, the new rate applies from now."""
        self._drain(now_s)
        self._refill(now_s)
        self.params = params
        self._tokens = min(self._tokens, float(params.burst_bytes))

    def offer(self, data: bytes, now_s: float) -> None:
        """A packet arrives at the router: queued, or dropped when the queue is full."""
        c = self.counters
        c.received += 1
        c.received_bytes += len(data)
        # A late loop offers into a queue whose head may have left already: let it go first,
        # so the full-queue test and the idle-bucket refill see the router's state at now_s.
        self._drain(now_s)
        wire = len(data) + self.params.overhead_bytes
        if self._queued_bytes + wire > self.params.queue_limit_bytes:
            c.queue_drops += 1
            return
        if not self._queue:
            self._refill(now_s)  # the bucket filled while the queue was empty
        self._queue.append(data)
        self._queued_bytes += wire
        c.max_queue_bytes = max(c.max_queue_bytes, self._queued_bytes)
        self._drain(now_s)

    def due(self, now_s: float) -> list[bytes]:
        """Packets whose delivery time has come, in order."""
        self._drain(now_s)
        out = []
        while self._line and self._line[0][0] <= now_s:
            data = self._line.popleft()[1]
            out.append(data)
            self.counters.delivered += 1
            self.counters.delivered_bytes += len(data)
        return out

    def next_event_s(self, now_s: float) -> float:
        """When something next happens here (a packet leaves the queue or is delivered)."""
        t = float("inf")
        if self._line:
            t = self._line[0][0]
        if self._queue and self.params.rate_bps is not None:
            need = min(len(self._queue[0]) + self.params.overhead_bytes, self.params.burst_bytes)
            t = min(t, self._t_tokens
                    + max(0.0, need - self._tokens) * 8.0 / self.params.rate_bps)
        return t

    def _refill(self, now_s: float) -> None:
        p = self.params
        if p.rate_bps is not None and now_s > self._t_tokens:
            self._tokens = min(float(p.burst_bytes),
                               self._tokens + (now_s - self._t_tokens) * p.rate_bps / 8.0)
        self._t_tokens = max(self._t_tokens, now_s)

    def _drain(self, now_s: float) -> None:
        """Move every packet the bucket lets out by ``now_s``, each at its exact leave time.

        The loop may look late; the leave times are computed, not observed, so a late look
        neither loses tokens nor bunches packets beyond what the bucket allows.
        """
        p = self.params
        while self._queue:
            wire = len(self._queue[0]) + p.overhead_bytes
            t_leave = now_s
            if p.rate_bps is not None:
                need = min(wire, p.burst_bytes)
                t_leave = self._t_tokens + max(0.0, need - self._tokens) * 8.0 / p.rate_bps
                if t_leave > now_s:
                    break
                self._tokens = max(self._tokens, float(need)) - wire  # < 0 past the bucket
                self._t_tokens = t_leave
            data = self._queue.popleft()
            self._queued_bytes -= wire
            self._count_leave(t_leave, wire)
            if p.loss > 0.0 and self._rng.random() < p.loss:
                self.counters.lost += 1
                continue
            delay = p.delay_s
            if p.jitter_s > 0.0:
                delay = max(0.0, self._rng.gauss(p.delay_s, p.jitter_s))
            due = max(t_leave + delay, self._last_due_s)  # jitter never reorders
            self._last_due_s = due
            self._line.append((due, data))

    def _count_leave(self, t_leave: float, wire: int) -> None:
        """Add a packet that crossed the bottleneck to the sliding window of link use."""
        self._window.append((t_leave, wire))
        self._window_bytes += wire
        while self._window[0][0] <= t_leave - WINDOW_S:
            self._window_bytes -= self._window.popleft()[1]
        c = self.counters
        c.max_window_bytes = max(c.max_window_bytes, self._window_bytes)
