"""The robot side and the station as real processes: killing the station holds the robot,
which moves again only when an operator says resume."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote import Bus, now_us


def _costeer(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "costeer", *args],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


@pytest.mark.slow
def test_the_robot_holds_when_the_station_dies_and_resumes_only_when_told(networks) -> None:
    url = networks[0]  # one network: this test is about the processes, not the shaper
    bus = Bus(url)
    seen: dict = {"status": None, "state": None}
    bus.on("SCT_STATUS", lambda m: seen.__setitem__("status", m))
    bus.on("ROBOT_STATE", lambda m: seen.__setitem__("state", m))
    robot = _costeer("robot", "--lcm", url, "--once", "--wait", "90")
    station = _costeer("station", "--lcm", url, "--timeout", "90", "--quiet")
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            bus.poll(0.05)
            s = seen["status"]
            if s is not None and s.phase == "running" and s.state_index >= 1:
                break
        assert seen["status"] is not None and seen["status"].state_index >= 1, "never started"
        station.kill()  # the operator's machine dies mid-task
        deadline = time.monotonic() + 60  # bounds a hang; how soon is the guard tests' part
        while time.monotonic() < deadline:
            bus.poll(0.05)
            if seen["state"].holding:
                break
        assert seen["state"].holding and seen["state"].hold_reason == "heartbeat_lost"
        t_hold = time.monotonic()
        hb = t.heartbeat_t()
        while time.monotonic() - t_hold < 2.0:  # the station is back, but says nothing else
            hb.utime, hb.sender = now_us(), "station"
            bus.publish("STATION_HEARTBEAT", hb)
            bus.poll(0.1)
        assert seen["state"].holding
        cmd = t.operator_command_t()
        cmd.utime, cmd.kind = now_us(), "resume"
        bus.publish("OPERATOR_COMMAND", cmd)
        deadline = time.monotonic() + 60  # bounds a hang only
        while time.monotonic() < deadline and seen["state"].holding:
            hb.utime = now_us()
            bus.publish("STATION_HEARTBEAT", hb)
            bus.poll(0.1)
        assert not seen["state"].holding
        assert seen["status"].phase == "running"
    finally:
        for p in (station, robot):
            if p.poll() is None:
                p.terminate()
            p.wait(timeout=10)
