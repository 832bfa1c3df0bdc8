"""Two LCM networks per test (their own multicast group and port, ttl=0) and free UDP ports."""

from __future__ import annotations

import itertools
import os
import socket
import threading
import time
from collections.abc import Iterator

import pytest

_PORTS = itertools.count(21000 + (os.getpid() % 500) * 8, 2)


def free_udp_port() -> int:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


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
