"""One endpoint of the network shaper: its side's LCM network on one hand, UDP on the other.

Outgoing: every configured channel that this side publishes is queued by its policy, coded,
fragmented and sent one datagram per slot, highest priority first, paced so that the wire
bytes stay at the band's rate. Incoming: datagrams are reassembled (FEC where configured),
decoded and published on this side's LCM network under the same channel name. Every datagram
carries timing from which the endpoint estimates the peer's clock offset and the one-way
latency, hence the band; it publishes its statistics on ``SHAPER_STATS_<SIDE>`` every second.
"""

from __future__ import annotations

import re
import select
import socket
import struct
import sys
import threading
import time
from collections import deque
from collections.abc import Callable
from typing import Any

from costeer.comms.link.params import IP_UDP_OVERHEAD_BYTES
from costeer.comms.link.stamps import ANCILLARY_BYTES, enable_kernel_stamps, kernel_stamp_s
from costeer.comms.shaper.band import BandDetector, ClockEstimator
from costeer.comms.shaper.coding import Assembly, decompress
from costeer.comms.shaper.config import ShaperConfig
from costeer.comms.shaper.header import (
    HEADER_BYTES,
    KIND_DATA,
    KIND_KEEPALIVE,
    KIND_REQUEST,
    NO_HOLD,
    Header,
)
from costeer.comms.shaper.outgoing import ChannelCounters, Outgoing
from costeer.comms.shaper.pacer import Pacer
from costeer.comms.shaper.trace import MessageTrace
from costeer.errors import InputError

__all__ = ["REQUEST_CHANNEL", "ShaperEndpoint"]

REQUEST_CHANNEL = "SHAPER_REQUEST"
"""Operators publish ``shaper_request_t`` here to pull an on-request channel of the far side."""
_ASSEMBLY_TIMEOUT_S = 10.0
_REQUEST = struct.Struct("!BH")
_KEEPALIVE_WIRE_BYTES = HEADER_BYTES + IP_UDP_OVERHEAD_BYTES


class ShaperEndpoint:
    """Bridge one LCM network to the far endpoint over UDP, in one thread."""

    def __init__(self, config: ShaperConfig, side: str, lcm_url: str,
                 listen: tuple[str, int], peer: tuple[str, int], *,
                 clock_offset_s: float = 0.0, rate_bps: float | None = None,
                 trace: MessageTrace | None = None):
        import lcm

        if side not in ("robot", "station"):
            raise InputError(f"side: expected robot or station, got {side!r}")
        self.config, self.side = config, side
        self.clock_offset_s = clock_offset_s
        self._lc = lcm.LCM(lcm_url)
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 * 1024 * 1024)
        try:
            self._sock.bind(listen)
        except OSError as exc:
            raise InputError(f"cannot bind {listen[0]}:{listen[1]}: {exc.strerror}") from None
        self._sock.setblocking(False)
        enable_kernel_stamps(self._sock)  # the trace tells the link from reading late
        self._peer = peer
        self._out: dict[int, Outgoing] = {}
        self._incoming: dict[int, Any] = {}
        for cid, ch in enumerate(config.channels):
            if ch.source == side:
                self._out[cid] = Outgoing(cid, ch, config)
                self._lc.subscribe("^" + re.escape(ch.name) + "$", self._on_lcm(cid))
            else:
                self._incoming[cid] = ch
        self._lc.subscribe("^" + REQUEST_CHANNEL + "$", self._on_request_message)
        self.clock = ClockEstimator()
        self.detector = BandDetector(config.bands, config.target_bps, config.disallow_change_s,
                                     config.fallback_s)
        self._fixed_rate = rate_bps
        self._assemblies: dict[tuple[int, int], Assembly] = {}
        self._done: dict[int, deque[int]] = {cid: deque(maxlen=64) for cid in self._incoming}
        self._newest: dict[int, int] = {}
        self._in_counters = {cid: ChannelCounters() for cid in self._incoming}
        self._requests: deque[bytes] = deque()
        self._last_peer: tuple[int, float] | None = None  # (peer send_us, our receive time)
        self._pacer = Pacer(HEADER_BYTES + config.fragment_bytes + IP_UDP_OVERHEAD_BYTES)
        self._last_sent_s = -1e9
        self._sent_bytes = 0
        self._received_bytes = 0
        self._mismatch_warned = False
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.last_stats: Any = None
        self._trace = trace
        self._clock = time.monotonic
        """When a send returned (a test may drive the endpoint on a clock of its own)."""

    # -- running -----------------------------------------------------------------------------

    @property
    def rate_bps(self) -> float:
        """The rate the endpoint paces to now."""
        return self._fixed_rate if self._fixed_rate is not None else self.detector.rate_bps

    @property
    def address(self) -> tuple[str, int]:
        """Where this endpoint receives."""
        return self._sock.getsockname()[:2]

    @property
    def peer(self) -> tuple[str, int]:
        """Where this endpoint sends."""
        return self._peer

    def start(self) -> ShaperEndpoint:
        self._thread = threading.Thread(target=self.run, name=f"shaper-{self.side}",
                                        daemon=True)
        self._thread.start()
        return self

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self._sock.close()

    def __enter__(self) -> ShaperEndpoint:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def run(self) -> None:
        lc_fd = self._lc.fileno()
        t_stats = time.monotonic() + 1.0
        while not self._stop.is_set():
            now = time.monotonic()
            wake = min(t_stats, self._next_wake(now))
            readers: list[Any] = [lc_fd, self._sock]
            ready, _, _ = select.select(readers, [], [], min(0.05, max(0.0, wake - now)))
            if lc_fd in ready:
                for _ in range(256):
                    if not select.select([lc_fd], [], [], 0)[0]:
                        break
                    self._lc.handle_timeout(0)
            if self._sock in ready:
                self._receive()
            now = time.monotonic()
            self._send_due(now)
            if now >= t_stats:
                t_stats += 1.0
                if t_stats < now:
                    t_stats = now + 1.0
                if self._fixed_rate is None:
                    self.detector.update(now)
                self._publish_stats()

    # -- sending -----------------------------------------------------------------------------

    def _now_us(self) -> int:
        return int((time.time() + self.clock_offset_s) * 1e6)

    def _next_wake(self, now: float) -> float:
        size = self._next_wire_bytes()
        if size is not None:
            return self._pacer.earliest_s(now, self.rate_bps, size)
        t_next = self._pacer.earliest_s(now, self.rate_bps, _KEEPALIVE_WIRE_BYTES)
        return max(t_next, self._last_sent_s + self.config.keepalive_s)

    def _pick(self) -> Outgoing | None:
        best = None
        for o in self._out.values():
            if o.has_data() and (best is None or (o.channel.priority, -o.head_time_s())
                                 > (best.channel.priority, -best.head_time_s())):
                best = o
        return best

    def _next_wire_bytes(self) -> int | None:
        """The wire size of the datagram to send next (None: only a keepalive is due)."""
        if self._requests:
            return HEADER_BYTES + len(self._requests[0]) + IP_UDP_OVERHEAD_BYTES
        out = self._pick()
        if out is None:
            return None
        return HEADER_BYTES + out.next_payload_bytes() + IP_UDP_OVERHEAD_BYTES

    def _send_due(self, now: float) -> None:
        while True:
            wire = self._next_wire_bytes()  # each datagram is counted at its own size
            if now < self._pacer.earliest_s(now, self.rate_bps,
                                            wire if wire is not None else _KEEPALIVE_WIRE_BYTES):
                return
            if self._requests:
                self._send(Header(KIND_REQUEST, self.config.checksum), self._requests.popleft(),
                           now, None)
                continue
            out = self._pick()
            if out is not None:
                no, i, k, n, size, block = out.next_fragment(now)
                self._send(Header(KIND_DATA, self.config.checksum, out.cid, no, i, k, n, size),
                           block, now, out)
                if self._trace is not None and out.message_done:
                    self._trace.sent(out.channel.name, no, out.head_data, out.t_head_s,
                                     out.t_first_sent_s, self._clock(), n)
            elif now - self._last_sent_s >= self.config.keepalive_s:
                self._send(Header(KIND_KEEPALIVE, self.config.checksum), b"", now, None)
            else:
                return

    def _send(self, header: Header, payload: bytes, now: float, out: Outgoing | None) -> None:
        echo_us, hold = 0, NO_HOLD
        if self._last_peer is not None:
            echo_us = self._last_peer[0]
            hold = int((now - self._last_peer[1]) * 1e4)
        stamped = Header(header.kind, header.checksum, header.channel, header.msg_no,
                         header.fragment, header.k, header.n, header.size, self._now_us(),
                         echo_us, hold if hold < NO_HOLD else NO_HOLD)
        datagram = stamped.pack() + payload
        try:
            self._sock.sendto(datagram, self._peer)
        except OSError:
            pass  # the far side is not there (yet): as a datagram lost on the link
        wire = len(datagram) + IP_UDP_OVERHEAD_BYTES
        self._sent_bytes += wire
        if out is not None:
            out.counters.link_bytes += wire
        self._last_sent_s = now
        self._pacer.sent(wire, now, self._clock(), self.rate_bps)

    def _on_lcm(self, cid: int) -> Callable[[str, bytes], None]:
        def handler(channel: str, data: bytes) -> None:
            self._out[cid].offer(data, time.monotonic())
        return handler

    def _on_request_message(self, channel: str, data: bytes) -> None:
        from costeer.comms.lcmtypes.costeer_lcm import shaper_request_t

        try:
            msg = shaper_request_t.decode(data)
            cid = self.config.channel_id(msg.channel)
        except (ValueError, InputError) as exc:
            print(f"shaper {self.side}: ignored request: {exc}", file=sys.stderr)
            return
        if cid in self._incoming:
            self._requests.append(_REQUEST.pack(cid, max(1, min(msg.count, 65535))))

    # -- receiving ---------------------------------------------------------------------------

    def _receive(self) -> None:
        wall_minus_mono = time.time() - time.monotonic()
        for _ in range(1024):
            try:
                data, anc, _flags, _addr = self._sock.recvmsg(65535, ANCILLARY_BYTES)
            except (BlockingIOError, ConnectionRefusedError):
                return
            now = time.monotonic()
            t_arrived = min(now, kernel_stamp_s(anc, wall_minus_mono, now))
            try:
                h = Header.unpack(data)
            except ValueError:
                continue
            if h.checksum != self.config.checksum:
                if not self._mismatch_warned:
                    print(f"shaper {self.side}: datagrams from a peer with another channel list "
                          "(configuration checksum differs): ignored", file=sys.stderr)
                    self._mismatch_warned = True
                continue
            recv_us = self._now_us()
            self._received_bytes += len(data) + IP_UDP_OVERHEAD_BYTES
            self.clock.observe(h, recv_us, now)
            if self.clock.known:  # before one round trip the peer's clock is unknown
                self.detector.observe(self.clock.latency_s(h, recv_us))
            self._last_peer = (h.send_us, now)
            payload = data[HEADER_BYTES:]
            if h.kind == KIND_DATA:
                self._on_fragment(h, payload, len(data) + IP_UDP_OVERHEAD_BYTES, t_arrived)
            elif h.kind == KIND_REQUEST and len(payload) >= _REQUEST.size:
                cid, count = _REQUEST.unpack_from(payload)
                if cid in self._out:
                    self._out[cid].request(count)

    def _on_fragment(self, h: Header, payload: bytes, wire: int, now: float) -> None:
        ch = self._incoming.get(h.channel)
        if ch is None or h.k == 0:
            return
        counters = self._in_counters[h.channel]
        counters.link_bytes += wire
        key = (h.channel, h.msg_no)
        if h.msg_no in self._done[h.channel]:
            return  # a parity fragment of a message already rebuilt
        asm = self._assemblies.get(key)
        if asm is None:
            asm = self._assemblies[key] = Assembly(h.k, h.n, h.size, now)
            self._collect(now)
        data = asm.add(h.fragment, payload)
        if data is None:
            return
        del self._assemblies[key]
        self._done[h.channel].append(h.msg_no)
        newest = self._newest.get(h.channel)
        if ch.mode != "always" and newest is not None and (h.msg_no - newest) % 65536 > 32768:
            return  # older than one already published: the newest is what counts
        self._newest[h.channel] = h.msg_no
        try:
            message = decompress(data, ch.coding)
        except Exception as exc:  # a corrupt datagram must not stop the bridge
            print(f"shaper {self.side}: {ch.name}: cannot decode a message: {exc}",
                  file=sys.stderr)
            return
        counters.messages += 1
        counters.lcm_bytes += len(message)
        self._lc.publish(ch.name, message)
        if self._trace is not None:
            self._trace.received(ch.name, h.msg_no, message, asm.t_first_s, time.monotonic())

    def _collect(self, now: float) -> None:
        for key in [k for k, a in self._assemblies.items()
                    if now - a.t_first_s > _ASSEMBLY_TIMEOUT_S]:
            del self._assemblies[key]

    # -- statistics --------------------------------------------------------------------------

    def _publish_stats(self) -> None:
        from costeer.comms.lcmtypes.costeer_lcm import channel_stats_t, shaper_stats_t

        msg = shaper_stats_t()
        msg.utime = self._now_us()
        msg.side = self.side
        msg.band = "fixed" if self._fixed_rate is not None else self.detector.band
        msg.target_bps = float(self.rate_bps)
        msg.sent_bps = self._sent_bytes * 8.0
        msg.received_bps = self._received_bytes * 8.0
        self._sent_bytes = self._received_bytes = 0
        msg.latency_s = float(self.detector.latency_s or 0.0)
        msg.clock_offset_s = self.clock.offset_us / 1e6
        t_change = self.detector.t_last_change_s
        msg.utime_last_rate_change = 0 if t_change is None else int(
            msg.utime - (time.monotonic() - t_change) * 1e6)
        rows = []
        for o in self._out.values():
            rows.append(_row(channel_stats_t(), o.channel.name, "sent", o.counters, o.queued))
            o.counters = ChannelCounters()
        for cid, ch in self._incoming.items():
            rows.append(_row(channel_stats_t(), ch.name, "received", self._in_counters[cid], 0))
            self._in_counters[cid] = ChannelCounters()
        msg.channels, msg.num_channels = rows, len(rows)
        self.last_stats = msg
        self._lc.publish(f"SHAPER_STATS_{self.side.upper()}", msg.encode())


def _row(row: Any, name: str, direction: str, c: ChannelCounters, queued: int) -> Any:
    row.channel, row.direction = name, direction
    row.messages, row.lcm_bytes, row.link_bytes, row.dropped = (
        c.messages, c.lcm_bytes, c.link_bytes, c.dropped)
    row.queued = queued
    return row
