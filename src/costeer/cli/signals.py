"""SIGINT and SIGTERM stop a command the same way: as Ctrl-C, with exit code 128 + signal.

Python turns SIGINT into ``KeyboardInterrupt`` but leaves SIGTERM deadly: the process would
die without holding the robot, closing the event log or killing the planner's search. While
a command runs, both raise :class:`~costeer.errors.Interrupted` (a ``KeyboardInterrupt``) in
the main thread; a second signal during that cleanup is ignored so the cleanup can finish
(SIGKILL still ends everything; the search process then dies with its parent).
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType

from costeer.errors import Interrupted

__all__ = ["STOP_SIGNALS", "stop_on_signals"]

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def stop_on_signals() -> Iterator[None]:
    """Raise :class:`Interrupted` on the first SIGINT/SIGTERM inside the block."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    fired: list[int] = []

    def handler(signum: int, _frame: FrameType | None) -> None:
        if fired:
            return
        fired.append(signum)
        raise Interrupted(signum)

    previous = {s: signal.signal(s, handler) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
