"""Play recorded LCM logs back onto an LCM network, at real or a chosen speed.

Each side records every channel it sees with the ``lcm`` wheel's ``lcm-logger`` (``costeer
record``); :func:`replay` publishes a recording's events again with their recorded spacing
(divided by ``speed``), so that a station on that network -- the headless one, the viser one --
shows the run as it happened. By default only the channels the robot side publishes are played
(what a station displays): a station's own commands (``STOP``, ``PLAN``, ...) played onto a
network that reaches a robot would command it.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from costeer.errors import InputError, SourceLocation

__all__ = ["ReplayReport", "default_channels", "read_log", "replay"]

_SYNC = bytes.fromhex("EDA1DA01")
"""The first four bytes of every event of an LCM log file."""


@dataclass(frozen=True)
class ReplayReport:
    events: int
    """Events published."""
    skipped: int
    """Events of channels not selected."""
    log_span_s: float
    """From the first to the last published event, in the log's time."""
    wall_s: float


def default_channels() -> str:
    """A regex of every channel the robot side publishes (``costeer.comms.CHANNELS``)."""
    from costeer.comms.channels import CHANNELS

    names = sorted(c.name for c in CHANNELS.values() if c.source == "robot")
    return "^(" + "|".join(map(re.escape, names)) + ")$"


def read_log(path: str | Path) -> Iterator[tuple[int, str, bytes]]:
    """(utime, channel, data) of each event of an LCM log, in order; a log cut short by a
    killed logger ends at its last whole event."""
    import lcm

    path = Path(path)
    if not path.is_file():
        raise InputError("no such LCM log", SourceLocation.of(path))
    with open(path, "rb") as f:
        head = f.read(4)
    if head and head != _SYNC:
        raise InputError("not an LCM log (it does not start with an LCM event's sync word)",
                         SourceLocation.of(path))
    try:
        log = lcm.EventLog(str(path), "r")
    except (OSError, ValueError) as exc:
        raise InputError(f"not an LCM log: {exc}", SourceLocation.of(path)) from None
    try:
        while True:
            try:
                ev = log.read_next_event()
            except (OSError, ValueError):
                return  # a torn last event: what came before stands
            if ev is None:
                return
            yield ev.timestamp, ev.channel, ev.data
    finally:
        log.close()


def replay(paths: Sequence[str | Path], lcm_url: str, *, speed: float = 1.0,
           channels: str | None = None, start_s: float = 0.0,
           on_event: Callable[[int, str], None] | None = None) -> ReplayReport:
    """Publish the events of ``paths`` (in order, one recording's files) onto ``lcm_url``.

    ``speed`` 1 is real time, 2 twice as fast, 0 as fast as possible; ``start_s`` skips the
    first seconds of the recording; ``channels`` is a regex (default
    :func:`default_channels`)."""
    import lcm

    if speed < 0:
        raise InputError(f"speed: expected >= 0, got {speed:g}")
    try:
        pick = re.compile(channels if channels is not None else default_channels())
    except re.error as exc:
        raise InputError(f"channel pattern {channels!r}: {exc}") from None
    events = [e for p in paths for e in read_log(p)]  # read all first: errors before playing
    lc = lcm.LCM(lcm_url)
    t_first: int | None = None
    n = skipped = 0
    last = 0
    wall0 = time.monotonic()
    for utime, channel, data in events:
        if t_first is None:
            t_first = utime
        if (utime - t_first) / 1e6 < start_s or not pick.search(channel):
            skipped += 1
            continue
        if speed > 0:
            due = wall0 + ((utime - t_first) / 1e6 - start_s) / speed
            delay = due - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        lc.publish(channel, data)
        if on_event is not None:
            on_event(utime, channel)
        n += 1
        last = utime
    span = (last - t_first) / 1e6 - start_s if n and t_first is not None else 0.0
    return ReplayReport(n, skipped, max(0.0, span), time.monotonic() - wall0)
