"""Two LCM networks per test (their own multicast group and port, ttl=0) and free UDP ports."""

from __future__ import annotations

import itertools
import os
import threading
import time
from collections.abc import Iterator

import pytest

from costeer.comms.lcmtypes.costeer_lcm import robot_state_t
from costeer.remote.local import free_udp_port

__all__ = ["BANDS_CONFIG", "Listener", "free_udp_port", "state_bytes"]

_WORKER = int(os.environ.get("PYTEST_XDIST_WORKER", "gw0").removeprefix("gw") or 0)
_PORTS = itertools.count(21000 + (_WORKER % 2) * 2400 + (os.getpid() % 250) * 8, 2)
"""LCM ports for this test process: apart for the two pytest-xdist workers (2,400 each)."""

BANDS_CONFIG = """
target_bps: 95000
bands:
  - {name: fast, latency_s: 0.05, rate_bps: 950000}
  - {name: slow, latency_s: 0.5, rate_bps: 95000}
"""
"""The head of the shaper configurations of these tests: the fallback rate and two bands."""


def state_bytes(seq: int) -> bytes:
    """An encoded robot state of a 7-joint arm, stamped now, numbered ``seq``."""
    m = robot_state_t()
    m.utime, m.seq = int(time.time() * 1e6), seq
    m.num_joints = 7
    m.joint_names = [f"panda_joint{i}" for i in range(1, 8)]
    m.q_rad, m.qd_rad_s = [0.1 * i for i in range(7)], [0.0] * 7
    return m.encode()




@pytest.fixture
def networks() -> tuple[str, str]:
    """(robot URL, station URL): different groups and ports, never off the host."""
    port = next(_PORTS)
    return (f"udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=4194304",
            f"udpm://239.255.76.68:{port + 1}?ttl=0&recv_buf_size=4194304")


class Listener:
    """Collect (receive time, channel, bytes) of the channels matching a regex, in a thread."""

    def __init__(self, url: str, pattern: str = ".*"):
        import lcm

        self.lc = lcm.LCM(url)
        self.got: list[tuple[float, str, bytes]] = []
        self.lc.subscribe(pattern, lambda ch, data: self.got.append((time.time(), ch, data)))
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while not self._stop.is_set():
            self.lc.handle_timeout(20)

    def on(self, channel: str) -> list[tuple[float, bytes]]:
        return [(t, d) for t, ch, d in self.got if ch == channel]

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)


@pytest.fixture
def listen() -> Iterator:
    made: list[Listener] = []

    def make(url: str, pattern: str = ".*") -> Listener:
        made.append(Listener(url, pattern))
        return made[-1]

    yield make
    for listener in made:
        listener.close()
