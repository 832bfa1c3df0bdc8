"""A userspace UDP relay that behaves like a restricted link (this kernel has no netem).

Side A sends to the relay's ``a`` socket, side B to its ``b`` socket; what arrives on one goes
out of the other to that side's peer address (given, or learned from the last sender, like a
NAT). Each direction has its own :class:`LinkParams`; settings change while it runs, from
Python, a schedule or JSON datagrams on a control socket. All randomness comes from one seed.
"""

from __future__ import annotations

import json
import random
import select
import socket
import threading
import time
from dataclasses import dataclass

from costeer.comms.link.direction import Direction, DirectionCounters
from costeer.comms.link.params import LinkParams
from costeer.comms.link.schedule import Schedule
from costeer.comms.link.stamps import ANCILLARY_BYTES, enable_kernel_stamps, kernel_stamp_s
from costeer.errors import InputError

__all__ = ["DIRECTIONS", "Address", "LinkEmulator", "parse_address"]

Address = tuple[str, int]
DIRECTIONS = ("a_to_b", "b_to_a")
# A packet reaches the router when it arrives (the kernel's time stamp), not when the relay's
# thread, late on a loaded machine, reads it; read late and stamped "now", packets that came
# paced would leave the bottleneck back to back.


def parse_address(text: str, what: str = "address") -> Address:
    """``HOST:PORT`` (or ``PORT`` for 127.0.0.1) as a socket address."""
    host, _, port = text.rpartition(":")
    try:
        return (host or "127.0.0.1", int(port))
    except ValueError:
        raise InputError(f"{what}: expected HOST:PORT, got {text!r}") from None


@dataclass(frozen=True)
class _Side:
    sock: socket.socket
    peer: Address | None


class LinkEmulator:
    """Relay UDP between two sides through two emulated directions, in one thread."""

    def __init__(self, a_listen: Address, b_listen: Address, *,
                 a_peer: Address | None = None, b_peer: Address | None = None,
                 a_to_b: LinkParams | None = None, b_to_a: LinkParams | None = None,
                 seed: int = 0, schedule: Schedule | None = None,
                 control: Address | None = None):
        now = time.monotonic()
        rng = random.Random(seed)
        self.directions = {
            "a_to_b": Direction(a_to_b or LinkParams(), random.Random(rng.getrandbits(64)), now),
            "b_to_a": Direction(b_to_a or LinkParams(), random.Random(rng.getrandbits(64)), now),
        }
        self._peers: dict[str, Address | None] = {"a": a_peer, "b": b_peer}
        self._fixed = {side: peer is not None for side, peer in self._peers.items()}
        self._socks = {"a": _bind(a_listen), "b": _bind(b_listen)}
        self._t_arrived = {"a": now, "b": now}
        for sock in self._socks.values():
            enable_kernel_stamps(sock)  # where it cannot: packets arrive when read
        self._control = _bind(control) if control else None
        self._schedule = schedule
        self._step: object = None
        self._t0 = now
        self._lock = threading.Lock()
        self._pending: list[tuple[str | None, dict]] = []
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.band = "custom"

    # -- public ------------------------------------------------------------------------------

    @property
    def addresses(self) -> dict[str, Address]:
        """The bound addresses: ``a``, ``b`` and ``control`` when there is one."""
        out = {k: s.getsockname()[:2] for k, s in self._socks.items()}
        if self._control:
            out["control"] = self._control.getsockname()[:2]
        return out

    def set(self, direction: str | None = None, **settings: float | int | None) -> None:
        """Change settings of one direction (``a_to_b``/``b_to_a``) or both, while running."""
        if direction is not None and direction not in DIRECTIONS:
            raise InputError(f"direction: expected one of {', '.join(DIRECTIONS)}, got "
                             f"{direction!r}")
        LinkParams().with_changes(settings)  # validate now, in the caller's thread
        with self._lock:
            self._pending.append((direction, dict(settings)))

    def counters(self) -> dict[str, DirectionCounters]:
        """A copy of each direction's counters."""
        with self._lock:
            return {k: DirectionCounters(**vars(d.counters)) for k, d in self.directions.items()}

    def start(self) -> LinkEmulator:
        self._thread = threading.Thread(target=self.run, name="costeer-link", daemon=True)
        self._thread.start()
        return self

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        for s in [*self._socks.values(), self._control]:
            if s is not None:
                s.close()

    def __enter__(self) -> LinkEmulator:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- the loop ----------------------------------------------------------------------------

    def run(self) -> None:
        """Relay until :meth:`close` (or forever when run in the foreground)."""
        readers = [*self._socks.values()] + ([self._control] if self._control else [])
        by_sock = {s: k for k, s in self._socks.items()}
        while not self._stop.is_set():
            now = time.monotonic()
            self._apply_settings(now)
            wake = min(d.next_event_s(now) for d in self.directions.values())
            timeout = min(0.05, max(0.0, wake - now))
            ready, _, _ = select.select(readers, [], [], timeout)
            now = time.monotonic()
            for sock in ready:
                if sock is self._control:
                    self._read_control()
                else:
                    self._read(by_sock[sock], now)
            self._deliver(time.monotonic())

    def _read(self, side: str, now: float) -> None:
        sock = self._socks[side]
        direction = self.directions["a_to_b" if side == "a" else "b_to_a"]
        wall_minus_mono = time.time() - now
        t_last = self._t_arrived[side]
        while True:
            try:
                data, anc, _flags, addr = sock.recvmsg(65535, ANCILLARY_BYTES)
            except (BlockingIOError, ConnectionRefusedError):
                return
            t_arrived = kernel_stamp_s(anc, wall_minus_mono, now)
            t_last = t_arrived = min(now, max(t_last, t_arrived))  # in order, not ahead
            if not self._fixed[side]:
                self._peers[side] = addr[:2]  # learned, like a NAT
            with self._lock:
                direction.offer(data, t_arrived)
            self._t_arrived[side] = t_last

    def _deliver(self, now: float) -> None:
        for name, direction in self.directions.items():
            side = "b" if name == "a_to_b" else "a"
            with self._lock:
                packets = direction.due(now)
            peer = self._peers[side]
            for data in packets:
                if peer is None:
                    continue  # nobody has spoken from that side yet: nowhere to deliver
                try:
                    self._socks[side].sendto(data, peer)
                except OSError:
                    pass  # the peer is not listening (yet): a lost datagram, as on a wire

    def _read_control(self) -> None:
        assert self._control is not None
        try:
            data, addr = self._control.recvfrom(65535)
        except BlockingIOError:
            return
        try:
            msg = json.loads(data)
            direction = msg.pop("direction", None)
            self.set(direction, **msg)
            reply: dict[str, object] = {"ok": True}
        except (ValueError, TypeError, InputError) as exc:
            reply = {"ok": False, "error": str(exc)}
        self._control.sendto(json.dumps(reply).encode(), addr)

    def _apply_settings(self, now: float) -> None:
        if self._schedule is not None:
            step = self._schedule.at(now - self._t0)
            if step is not None and step is not self._step:
                self._step = step
                self.band = step.band
                with self._lock:
                    self._pending.append((None, dict(step.settings)))
        with self._lock:
            pending, self._pending = self._pending, []
            for direction, settings in pending:
                names = DIRECTIONS if direction is None else (direction,)
                for name in names:
                    d = self.directions[name]
                    d.set_params(d.params.with_changes(settings), now)


def _bind(address: Address) -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 * 1024 * 1024)
    try:
        sock.bind(address)
    except OSError as exc:
        sock.close()
        raise InputError(f"cannot bind {address[0]}:{address[1]}: {exc.strerror}") from None
    sock.setblocking(False)
    return sock
