"""A side's LCM network as the remote processes use it: typed publish, typed callbacks, poll."""

from __future__ import annotations

import re
import select
import time
from collections.abc import Callable
from typing import Any

from costeer.comms.channels import message_type

__all__ = ["Bus", "now_us"]


def now_us() -> int:
    """The wall clock in microseconds since the epoch (LCM ``utime``)."""
    return int(time.time() * 1e6)


class Bus:
    """One LCM instance; callbacks run inside :meth:`poll`, in the caller's thread."""

    def __init__(self, url: str):
        import lcm

        self._lc = lcm.LCM(url)
        self._fd = self._lc.fileno()

    def on(self, channel: str, callback: Callable[[Any], None]) -> None:
        kind = message_type(channel)

        def handler(_channel: str, data: bytes) -> None:
            try:
                msg = kind.decode(data)
            except ValueError:
                return  # another type on this channel: not ours to read
            callback(msg)

        self._lc.subscribe("^" + re.escape(channel) + "$", handler)

    def publish(self, channel: str, msg: Any) -> None:
        self._lc.publish(channel, msg.encode())

    def poll(self, timeout_s: float = 0.0, limit: int = 256) -> int:
        """Handle what has arrived (waiting up to ``timeout_s`` for the first); return count."""
        n = 0
        wait = timeout_s
        while n < limit and select.select([self._fd], [], [], wait)[0]:
            self._lc.handle_timeout(0)
            n += 1
            wait = 0.0
        return n
