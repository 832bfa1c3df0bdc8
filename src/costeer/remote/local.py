"""Both sides on one machine (tests, benchmarks, a demo): free UDP ports and ending the
processes started for them.

One place for what every such rig needs: a UDP port nobody uses for a shaper's or the link's
socket, and stopping child processes the way supervisord does (SIGTERM, then SIGKILL when one
has not exited in time), so that none is left running.
"""

from __future__ import annotations

import socket
import subprocess

__all__ = ["end_processes", "free_udp_port"]


def free_udp_port(host: str = "127.0.0.1") -> int:
    """A UDP port free on ``host`` now (the kernel's choice; bind it soon)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.bind((host, 0))
        return int(s.getsockname()[1])
    finally:
        s.close()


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
