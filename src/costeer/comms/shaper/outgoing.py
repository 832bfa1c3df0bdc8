"""Outgoing side of one channel: the policy (always, decimate, latest, on request), the
drop-oldest queue, and the fragments of the message now on the wire."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from costeer.comms.shaper.coding import compress, fragment
from costeer.comms.shaper.config import ChannelConfig, ShaperConfig

__all__ = ["ChannelCounters", "Outgoing"]


@dataclass
class ChannelCounters:
    """Counted since the last statistics message."""

    messages: int = 0
    lcm_bytes: int = 0
    link_bytes: int = 0
    dropped: int = 0


class Outgoing:
    """What one channel has to send, in order, fragment by fragment."""

    def __init__(self, cid: int, channel: ChannelConfig, config: ShaperConfig):
        self.cid = cid
        self.channel = channel
        self._config = config
        size = 1 if channel.mode == "latest" else channel.queue
        self._queue: deque[tuple[float, bytes]] = deque()
        self._size = size
        self._next_due_s = -float("inf")
        self._released = 0
        self._msg_no = 0
        self._fragments: deque[tuple[int, int, int, int, bytes]] = deque()  # (no, i, k, n, b)
        self._coded_size = 0
        self.t_head_s = float("inf")
        self.head_data = b""
        """The message now going out (LCM-encoded, before coding)."""
        self.t_first_sent_s = 0.0
        """When its first datagram was taken (``time.monotonic()``)."""
        self.counters = ChannelCounters()

    @property
    def queued(self) -> int:
        return len(self._queue)

    def offer(self, data: bytes, now_s: float) -> None:
        """A message published on this side's LCM network."""
        c = self.channel
        self.counters.messages += 1
        self.counters.lcm_bytes += len(data)
        if c.mode == "decimate" and c.hz:
            if now_s < self._next_due_s:
                self.counters.dropped += 1
                return
            # Keep the phase, so that jittery arrivals still pass hz on average; after a gap
            # start afresh rather than let a burst through.
            period = 1.0 / c.hz
            self._next_due_s = max(self._next_due_s + period, now_s + 0.5 * period)
        if len(self._queue) >= self._size:
            self._queue.popleft()
            self.counters.dropped += 1
        self._queue.append((now_s, data))

    def request(self, count: int) -> None:
        """The other side asked for the newest ``count`` messages of an on-request channel."""
        self._released += max(0, count)

    def has_data(self) -> bool:
        if self._fragments:
            return True
        if not self._queue:
            return False
        return self.channel.mode != "on_request" or self._released > 0

    def head_time_s(self) -> float:
        """When the message now going out (or next to go) was published."""
        return self.t_head_s if self._fragments else (
            self._queue[0][0] if self._queue else float("inf"))

    @property
    def message_done(self) -> bool:
        """The message last started has no fragment left to send."""
        return not self._fragments

    def next_payload_bytes(self) -> int:
        """The size of the next datagram's payload (starting the next message if needed)."""
        if not self._fragments:
            self._start_message()
        return len(self._fragments[0][4])

    def next_fragment(self, now_s: float = 0.0) -> tuple[int, int, int, int, int, bytes]:
        """(message number, index, k, n, coded size, block) of the next datagram to send."""
        if not self._fragments:
            self._start_message()
        no, i, k, n, block = self._fragments.popleft()
        if i == 0:
            self.t_first_sent_s = now_s
        return no, i, k, n, self._coded_size, block

    def _start_message(self) -> None:
        c, cfg = self.channel, self._config
        if c.mode == "on_request":
            t, data = self._queue.pop()  # the newest first
            self._released -= 1
        else:
            t, data = self._queue.popleft()
        coded = compress(data, c.coding, c.level)
        k, blocks = fragment(coded, cfg.fragment_bytes, fec=c.fec,
                             expected_loss=cfg.expected_loss, min_fragments=cfg.min_fragments)
        self._msg_no = (self._msg_no + 1) % 65536
        self._coded_size = len(coded)
        self.t_head_s, self.head_data = t, data
        self._fragments.extend((self._msg_no, i, k, len(blocks), b)
                               for i, b in enumerate(blocks))
