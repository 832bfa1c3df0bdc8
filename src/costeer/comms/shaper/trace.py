"""A per-message trace of a shaper endpoint: where each message's time went (JSON lines).

Outgoing, one line per message when its last fragment left: ``offer`` (the endpoint read it
from its LCM network), ``first`` and ``last`` (its first and last datagram sent); incoming,
one line per message rebuilt: ``first`` (its first datagram received) and ``done`` (published
on this side's network). All are the wall clock (``time.time()``, seconds), as the messages'
own ``utime``, which is copied in where the channel's type has one, so that a message is
followed from its publisher to the far side's network (``costeer bench link --trace``).
"""

from __future__ import annotations

import json
import time
from typing import Any, TextIO

__all__ = ["MessageTrace", "wall_of"]


def wall_of(t_monotonic_s: float) -> float:
    """The wall-clock time of a ``time.monotonic()`` reading taken a moment ago."""
    return time.time() - (time.monotonic() - t_monotonic_s)


class MessageTrace:
    """Writes one JSON line per message sent or received by an endpoint."""

    def __init__(self, stream: TextIO):
        self._stream = stream

    def _utime_s(self, channel: str, data: bytes) -> float | None:
        from costeer.comms.channels import CHANNELS

        ch = CHANNELS.get(channel)
        try:
            utime = getattr(ch.type.decode(data), "utime", None) if ch is not None else None
        except ValueError:
            return None
        return None if utime is None else utime / 1e6

    def sent(self, channel: str, msg_no: int, data: bytes, t_offer_s: float,
             t_first_s: float, t_last_s: float, fragments: int) -> None:
        """A message's last datagram left (times from ``time.monotonic()``)."""
        self._write({"dir": "out", "ch": channel, "no": msg_no,
                     "utime": self._utime_s(channel, data), "offer": wall_of(t_offer_s),
                     "first": wall_of(t_first_s), "last": wall_of(t_last_s), "n": fragments})

    def received(self, channel: str, msg_no: int, data: bytes, t_first_s: float,
                 t_done_s: float) -> None:
        """A message was rebuilt and published (times from ``time.monotonic()``)."""
        self._write({"dir": "in", "ch": channel, "no": msg_no,
                     "utime": self._utime_s(channel, data), "first": wall_of(t_first_s),
                     "done": wall_of(t_done_s)})

    def _write(self, record: dict[str, Any]) -> None:
        self._stream.write(json.dumps(record) + "\n")
        self._stream.flush()
