"""The kernel's receive time of each datagram (Linux ``SO_TIMESTAMPNS``).

Python's socket module does not name the option. A datagram arrives when the kernel stamps
it, not when a thread -- late on a loaded machine -- reads it: the link emulator lets packets
into its bottleneck at that time, and the shaper's trace tells the link's part of a message's
latency from its own reading late.
"""

from __future__ import annotations

import socket
import struct
import sys
from typing import Any

__all__ = ["ANCILLARY_BYTES", "enable_kernel_stamps", "kernel_stamp_s"]

_SO_TIMESTAMPNS = 35 if sys.platform.startswith("linux") else None
_TIMESPEC = struct.Struct("@qq")
ANCILLARY_BYTES = 64
"""Room for the time stamp in ``recvmsg``."""


def enable_kernel_stamps(sock: socket.socket) -> bool:
    """Ask the kernel to stamp every datagram ``sock`` receives; False where it cannot."""
    if _SO_TIMESTAMPNS is None:
        return False
    try:
        sock.setsockopt(socket.SOL_SOCKET, _SO_TIMESTAMPNS, 1)
    except OSError:
        return False
    return True


def kernel_stamp_s(ancillary: list[tuple[int, int, Any]], wall_minus_mono_s: float,
                   default_s: float) -> float:
    """The kernel's receive time in ``time.monotonic()`` seconds (``default_s`` if none)."""
    for level, kind, value in ancillary:
        if level == socket.SOL_SOCKET and kind == _SO_TIMESTAMPNS and \
                len(value) >= _TIMESPEC.size:
            sec, nsec = _TIMESPEC.unpack_from(value)
            return sec + nsec * 1e-9 - wall_minus_mono_s
    return default_s
