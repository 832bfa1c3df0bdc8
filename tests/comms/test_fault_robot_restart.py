"""Fault: the robot side killed mid-task and restarted by its supervisord, with real
processes. The station shows "robot disconnected" and ends the run as lost (it does not start
the task again by itself); the event log keeps the first run's records, every line whole, and
the side's LCM recording reads back and replays onto a station network."""

from __future__ import annotations

import json
import os
import signal

import pytest

from costeer.remote.replay import read_log, replay

from .conftest import _PORTS
from .rig import Watch, launched


@pytest.mark.slow
def test_a_restarted_robot_side_shows_disconnected_and_loses_no_log(tmp_path, listen) -> None:
    with launched(tmp_path, next(_PORTS)) as rig:
        watch = Watch(rig.station_url)
        station, err = rig.station("--timeout", "150")
        try:
            assert watch.until(lambda: watch.running_at(2) and watch.pid("robot", "robot"),
                               90), "the task never started"
            pid = watch.pid("robot", "robot")  # from the robot host's agent, across the link
            lines_before = (rig.logs / "robot.jsonl").read_text().count("\n")
            os.kill(pid, signal.SIGKILL)  # the robot computer's process dies
            out, _ = station.communicate(timeout=60)
            # supervisord restarted it: the agent reports a new process running
            assert watch.until(lambda: watch.pid("robot", "robot") not in (0, pid), 30)
        finally:
            if station.poll() is None:
                station.kill()
        report = json.loads(out.strip().splitlines()[-1])
        assert not report["success"] and report["phase"] == "lost", report
        assert "robot restarted" in report["reason"]
        # the station shows the loss: a silent gap as "disconnected" (when supervisord takes
        # longer than the 2 s heartbeat timeout to restart it), the restart itself always
        shown = err.read_text()
        assert "robot lost: robot restarted" in shown, shown
    text = (rig.logs / "robot.jsonl").read_text()
    assert text.endswith("\n")
    events = [json.loads(line) for line in text.splitlines()]  # every line whole
    assert len(events) >= lines_before
    assert events[0]["event"] == "started"
    assert sum(e["event"] == "state_entered" for e in events) >= 3
    recorded = list(read_log(next(rig.logs.glob("robot.lcmlog*"))))
    channels = {ch for _t, ch, _d in recorded}
    assert {"ROBOT_STATE", "SCT_STATUS", "SCT_EVENT", "PROCESS_STATUS"} <= channels
    assert [u for u, _c, _d in recorded] == sorted(u for u, _c, _d in recorded)
    # replayed onto a station network, the robot's SCT status arrives as it was recorded
    url = rig.station_url.replace(rig.station_url.split(":")[2].split("?")[0],
                                  str(int(rig.station_url.split(":")[2].split("?")[0]) + 40))
    got = listen(url, "^SCT_STATUS$")
    result = replay([next(rig.logs.glob("robot.lcmlog*"))], url, speed=20.0,
                    channels="^SCT_STATUS$")
    want = [d for _t, ch, d in recorded if ch == "SCT_STATUS"]
    assert result.events == len(want) > 0
    import time
    time.sleep(0.5)
    assert [d for _t, d in got.on("SCT_STATUS")] == want
