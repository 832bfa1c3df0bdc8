"""Fault: the operator's station killed and restarted mid-task, with real processes (launched
under supervisord, over the emulated link and the two shapers). The robot holds; the new
station attaches to the running SCT, shows where it is, and the task finishes once it says
resume."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest

from costeer.cli import main

from .conftest import _PORTS
from .rig import Watch, launched


@pytest.mark.slow
def test_the_robot_holds_and_a_restarted_station_attaches_and_resumes(tmp_path) -> None:
    with launched(tmp_path, next(_PORTS)) as rig:
        watch = Watch(rig.station_url)
        first, _err = rig.station("--timeout", "120", "--quiet", name="first")
        try:
            assert watch.until(lambda: watch.running_at(1), 90), "the task never started"
            first.kill()  # the operator's machine dies mid-task
            assert watch.until(lambda: watch.holding("heartbeat_lost"), 5), \
                "the robot did not hold when the station went silent"
            held_at = watch.status.state_index
        finally:
            first.kill()
            first.wait()
        second, err = rig.station("--timeout", "120", "--resume-held", name="second")
        out, _ = second.communicate(timeout=120)
        report = json.loads(out.strip().splitlines()[-1])
        lines = err.read_text().splitlines()
        assert report["attached"] and report["success"], (report, lines[-5:])
        assert "heartbeat_lost" in report["holds"]
        # the restarted station showed the held SCT where it was, then the robot going on
        shown = [ln for ln in lines if ln.startswith("robot: ")]
        assert any("holding: heartbeat_lost" in ln and "(attached)" in ln and
                   f"state {held_at + 1}/12" in ln for ln in shown), shown
        assert any(ln.startswith("robot: running") for ln in shown), shown
    events = [json.loads(ln) for ln in (rig.logs / "robot.jsonl").read_text().splitlines()]
    assert events[-1]["event"] == "finished" and events[-1]["success"]

    # the robot side's recording, replayed onto a network of its own, is the run again for a
    # watching station: the SCT from where it held to its end
    url = rig.station_url.replace(f":{rig.lcm_port + 1}?", f":{rig.lcm_port + 40}?")
    viewer = subprocess.Popen([sys.executable, "-m", "costeer", "station", "--lcm", url,
                               "--watch", "--timeout", "60"], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
    assert viewer.stderr.readline().startswith("station: watching")
    time.sleep(1.0)  # it has opened the bus
    logs = sorted(rig.logs.glob("robot.lcmlog*"))
    assert main(["replay", *map(str, logs), "--lcm", url, "--speed", "8", "--quiet"]) == 0
    out, err = viewer.communicate(timeout=60)
    replayed = json.loads(out.strip().splitlines()[-1])
    assert replayed["success"] and replayed["attached"], (replayed, err[-300:])
    assert "heartbeat_lost" in replayed["holds"]
