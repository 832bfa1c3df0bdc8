"""Fault: the link down for 10 s mid-task, with real processes. The robot holds (the station's
heartbeat is lost), the station says the robot is disconnected, and when the link is back the
robot stays held until the operator says resume; then the task finishes."""

from __future__ import annotations

import json
import time

import pytest

from .conftest import _PORTS
from .rig import Watch, launched


@pytest.mark.slow
def test_the_link_down_for_10_s_holds_the_robot_until_the_operator_resumes(tmp_path) -> None:
    with launched(tmp_path, next(_PORTS)) as rig:
        watch = Watch(rig.station_url)
        station, err = rig.station("--timeout", "150")
        try:
            assert watch.until(lambda: watch.running_at(1), 90), "the task never started"
            rig.link(loss=1.0)  # both directions: nothing crosses
            t_down = time.monotonic()
            watch.until(lambda: False, 10.0)
            assert time.monotonic() - watch.state_at > 8.0  # nothing came through
            rig.link(loss=0.0)
            assert watch.until(lambda: watch.state is not None and
                               time.monotonic() - watch.state_at < 0.5, 60), "link not back"
            assert watch.holding("heartbeat_lost"), watch.state.hold_reason
            assert time.monotonic() - t_down >= 10.0
            index = watch.status.state_index
            watch.until(lambda: not watch.state.holding, 3.0)  # back, but no one said resume
            assert watch.holding("heartbeat_lost") and watch.status.state_index == index
            assert watch.status.phase == "holding"
            assert watch.until(lambda: not watch.state.holding, 60,
                               every=lambda: watch.say("resume")), "resume did not release it"
            out, _ = station.communicate(timeout=120)
        finally:
            if station.poll() is None:
                station.kill()
        report = json.loads(out.strip().splitlines()[-1])
        assert report["success"], report
        assert report["disconnects"] >= 1 and "heartbeat_lost" in report["holds"]
        assert "robot disconnected: no state or heartbeat" in err.read_text()
