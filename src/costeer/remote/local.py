"""Both sides on one machine (tests, benchmarks, a demo): free UDP ports and ending the
processes started for them.

One place for what every such rig needs: a UDP port nobody uses for a shaper's or the link's
socket, and stopping child processes the way supervisord does (SIGTERM, then SIGKILL when one
has not exited in time), so that none is left running.
"""

from __future__ import annotations

import itertools
import os
import socket
import subprocess

__all__ = ["end_processes", "free_udp_port"]


def free_udp_port(host: str = "127.0.0.1") -> int:
    """A UDP port free on ``host`` now, below the kernel's ephemeral range (bind it soon).

    A port the kernel hands out for ``bind(0)`` lies in its ephemeral range, where any socket
    that sends before binding (LCM's, a browser's, Ray's) may take it before our endpoint binds
    it: a CI run lost a shaper test that way. Ports just below the range are only ever taken
    by an explicit bind, so probing them is safe from that race (the 2,000 ports under it stay
    clear of LCM's default 7667 and of the low ports other services are configured on).
    """
    high = _ephemeral_start()
    low = high - _PROBE_SPAN
    start = low + (os.getpid() * 7919 + next(_probe)) % (high - low)
    for i in range(high - low):
        port = low + (start - low + i) % (high - low)
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            s.bind((host, port))
            return port
        except OSError:
            continue
        finally:
            s.close()
    raise OSError(f"no free UDP port on {host} in {low}-{high - 1}")


_PROBE_SPAN = 2000
_probe = itertools.count(0, 97)


def _ephemeral_start() -> int:
    """The first port of the kernel's ephemeral range (Linux's default when it cannot be read)."""
    try:
        with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
            return max(2 * _PROBE_SPAN, int(f.read().split()[0]))
    except (OSError, ValueError, IndexError):
        return 32768


def end_processes(*procs: subprocess.Popen, timeout_s: float = 10.0) -> None:
    """SIGTERM every process still running, then SIGKILL each that has not exited within
    ``timeout_s``; reaps them all."""
    for p in procs:
        if p.poll() is None:
            p.terminate()
    for p in procs:
        try:
            p.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
