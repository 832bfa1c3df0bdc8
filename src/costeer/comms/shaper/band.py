"""Clock offset, one-way latency and band detection with the DRC's hysteresis."""

from __future__ import annotations

import statistics
from collections import deque
from dataclasses import dataclass

from costeer.comms.shaper.config import Band
from costeer.comms.shaper.header import NO_HOLD, Header, wrap_us

__all__ = ["BandDetector", "ClockEstimator"]


class ClockEstimator:
    """Peer clock minus own clock, from the minimum-round-trip exchange of the last minutes.

    Each datagram echoes the peer's last send time and how long it held it; the exchange with
    the smallest round trip has the least queueing, so its midpoint offset is the best (NTP's
    clock filter). Until one exchange completed the offset is taken as 0.
    """

    def __init__(self, window_s: float = 120.0):
        self.window_s = window_s
        self._samples: deque[tuple[float, int, int]] = deque()  # (t_s, rtt_us, offset_us)
        self.offset_us = 0
        self.rtt_us: int | None = None
        self.known = False

    def observe(self, header: Header, recv_us: int, now_s: float) -> None:
        if header.hold_100us == NO_HOLD or header.echo_us == 0:
            return
        hold_us = header.hold_100us * 100
        rtt = wrap_us(recv_us - header.echo_us) - hold_us
        if rtt < 0:
            return
        offset = (wrap_us(header.send_us - hold_us - header.echo_us)
                  + wrap_us(header.send_us - recv_us)) // 2
        self._samples.append((now_s, rtt, offset))
        while self._samples and self._samples[0][0] < now_s - self.window_s:
            self._samples.popleft()
        _, self.rtt_us, self.offset_us = min(self._samples, key=lambda s: s[1])
        self.known = True

    def latency_s(self, header: Header, recv_us: int) -> float:
        """One-way latency of a datagram: receive time minus its send time on our clock."""
        return wrap_us(recv_us - header.send_us + self.offset_us) / 1e6


@dataclass
class BandDetector:
    """Map the measured latency to the nearest band; change at most every ``disallow_s``.

    As the DRC's shaper: the first detection applies at once, later ones only when the last
    change is more than ``disallow_s`` old, and ``fallback_s`` after the last change the rate
    falls back to ``fallback_bps`` (re-detected ``disallow_s`` later).
    """

    bands: tuple[Band, ...]
    fallback_bps: float
    disallow_s: float = 10.0
    fallback_s: float = 60.0

    def __post_init__(self) -> None:
        self.rate_bps = self.fallback_bps
        self.band = "fallback"
        self.t_last_change_s: float | None = None
        self._latencies: deque[float] = deque(maxlen=512)
        self.latency_s: float | None = None

    def observe(self, latency_s: float) -> None:
        self._latencies.append(latency_s)

    def update(self, now_s: float) -> bool:
        """Once a second: decide the rate from the latencies seen since; True on a change."""
        if self._latencies:
            self.latency_s = statistics.median(self._latencies)
            self._latencies.clear()
        since = None if self.t_last_change_s is None else now_s - self.t_last_change_s
        latency = self.latency_s
        if latency is not None and self.bands and (since is None or since > self.disallow_s):
            best = min(self.bands, key=lambda b: abs(b.latency_s - latency))
            if best.rate_bps != self.rate_bps:
                self.rate_bps, self.band, self.t_last_change_s = best.rate_bps, best.name, now_s
                return True
            self.band = best.name
        if (since is not None and since > self.fallback_s
                and self.rate_bps != self.fallback_bps):
            self.rate_bps, self.band, self.t_last_change_s = self.fallback_bps, "fallback", now_s
            return True
        return False
