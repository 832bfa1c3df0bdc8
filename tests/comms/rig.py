"""The split deployment launched for real (supervisord, link, two shapers, robot, recorders)
on ports of its own, for the fault tests; and helpers to follow it from the station side."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote import Bus, now_us

from .conftest import free_udp_port

GOAL = "(and (not (enclosed lab_microwave)) (grasped red_mug edan_arm))"
"""Open the microwave, grasp the mug: 12 states, about 15 s of robot time (demo 1's first
half: long enough to break in the middle, short enough for a test)."""


class Rig:
    """Ports, URLs and files of one launched deployment."""

    def __init__(self, tmp: Path, lcm_port: int, band: str = "1mbps-50ms",
                 robot_args: str = ""):
        self.tmp = tmp
        self.lcm_port = lcm_port
        self.robot_url = f"udpm://239.255.76.67:{lcm_port}?ttl=0&recv_buf_size=4194304"
        self.station_url = f"udpm://239.255.76.68:{lcm_port + 1}?ttl=0&recv_buf_size=4194304"
        a, b, ctl, sr, ss = (free_udp_port() for _ in range(5))
        self.control = ("127.0.0.1", ctl)
        self.run_dir = tmp / "run"
        self.logs = self.run_dir / "logs"
        self.deployment = tmp / "deployment.yaml"
        self.deployment.write_text(f"""
name: fault-test
run_dir: {self.run_dir}
sides:
  robot:
    lcm: "{self.robot_url}"
    processes:
      link: {{command: "costeer link --band {band} --a 127.0.0.1:{a} --b 127.0.0.1:{b}
              --a-peer 127.0.0.1:{sr} --b-peer 127.0.0.1:{ss} --control 127.0.0.1:{ctl}
              --quiet", host: r, group: comms, restart: always}}
      shaper: {{command: "costeer shaper --side robot --lcm {{lcm}} --listen 127.0.0.1:{sr}
                --peer 127.0.0.1:{a} --quiet", host: r, group: comms, restart: always}}
      robot: {{command: "costeer robot --lcm {{lcm}} --log {{log_dir}}/robot.jsonl {robot_args}",
               host: r,
               restart: on-failure}}
      recorder: {{command: "costeer record --lcm {{lcm}} --out {{log_dir}}/robot.lcmlog",
                  host: r, group: logging, restart: always}}
  station:
    lcm: "{self.station_url}"
    processes:
      shaper: {{command: "costeer shaper --side station --lcm {{lcm}} --listen 127.0.0.1:{ss}
                --peer 127.0.0.1:{b} --quiet", host: s, group: comms, restart: always}}
""", encoding="utf-8")

    def link(self, **settings: Any) -> None:
        """Change the emulated link while it runs (its control socket)."""
        import socket

        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.settimeout(2.0)
        s.sendto(json.dumps(settings).encode(), self.control)
        reply = json.loads(s.recvfrom(4096)[0])
        s.close()
        assert reply["ok"], reply

    def station(self, *args: str, name: str = "station",
                stdin: Any = None) -> tuple[subprocess.Popen, Path]:
        """``costeer station`` on the station network; its stderr (the live lines) to a file."""
        err = self.tmp / f"{name}.err"
        proc = subprocess.Popen([sys.executable, "-m", "costeer", "station", "--lcm",
                                 self.station_url, "--goal", GOAL, *args], stdin=stdin,
                                stdout=subprocess.PIPE, stderr=open(err, "w"), text=True)
        return proc, err


@contextmanager
def launched(tmp: Path, lcm_port: int, **kw: Any) -> Iterator[Rig]:
    rig = Rig(tmp, lcm_port, **kw)
    proc = subprocess.Popen([sys.executable, "-m", "costeer", "launch", str(rig.deployment),
                             "--quiet"], stderr=open(tmp / "launch.err", "w"))
    try:
        yield rig
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=40)
        except subprocess.TimeoutExpired:
            proc.kill()


class Watch:
    """What the station's network shows: robot state, SCT status, every host's processes."""

    def __init__(self, url: str):
        self.bus = Bus(url)
        self.state: t.robot_state_t | None = None
        self.status: t.sct_status_t | None = None
        self.processes: dict[tuple[str, str], t.process_list_t] = {}
        self.state_at = 0.0
        self.bus.on("ROBOT_STATE", self._on_state)
        self.bus.on("SCT_STATUS", lambda m: setattr(self, "status", m))
        self.bus.on("PROCESS_STATUS",
                    lambda m: self.processes.__setitem__((m.side, m.host), m))

    def _on_state(self, msg: t.robot_state_t) -> None:
        self.state, self.state_at = msg, time.monotonic()

    def until(self, predicate: Callable[[], bool], timeout_s: float,
              every: Callable[[], None] | None = None) -> bool:
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout_s:
            self.bus.poll(0.05)
            if every is not None:
                every()
            if predicate():
                return True
        return False

    def running_at(self, index: int) -> bool:
        s = self.status
        return s is not None and s.phase == "running" and s.state_index >= index

    def holding(self, reason: str) -> bool:
        return self.state is not None and self.state.holding and self.state.hold_reason == reason

    def pid(self, side: str, name: str) -> int:
        for lst in self.processes.values():
            if lst.side == side:
                for p in lst.processes:
                    if p.name == name and p.state == "RUNNING":
                        return p.pid
        return 0

    def say(self, kind: str) -> None:
        cmd = t.operator_command_t()
        cmd.utime, cmd.kind = now_us(), kind
        self.bus.publish("OPERATOR_COMMAND", cmd)
