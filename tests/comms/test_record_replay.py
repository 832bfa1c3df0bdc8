"""costeer record (the wheel's lcm-logger) and costeer replay: what was recorded comes back,
in order and byte for byte; a station's own commands are not replayed unless asked."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import lcm
import pytest

from costeer.cli import main
from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.replay import read_log, replay

from .conftest import _PORTS


def _record(url: str, out) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "costeer", "record", "--lcm", url,
                             "--out", str(out)])


def _publish_run(url: str, n: int = 20) -> list[bytes]:
    lc = lcm.LCM(url)
    sent = []
    for i in range(n):
        m = t.robot_state_t()
        m.utime, m.seq = int(time.time() * 1e6), i
        lc.publish("ROBOT_STATE", m.encode())
        sent.append(m.encode())
        if i % 5 == 0:
            s = t.stop_t()
            s.utime, s.stop_id = m.utime, i
            lc.publish("STOP", s.encode())
        time.sleep(0.02)
    return sent


HANG_S = 60.0
"""The waits below are for events (a probe recorded, every message written or received); this
only bounds a hang: a loaded machine starts the recorder and delivers messages late [s]."""


def _until(condition, what: str) -> None:
    deadline = time.monotonic() + HANG_S
    while not condition():
        assert time.monotonic() < deadline, f"never: {what}"
        time.sleep(0.05)


def _recorded(url: str, out) -> tuple[list[bytes], list]:
    before = set(out.parent.glob(out.name + "*"))
    rec = _record(url, out)
    lc = lcm.LCM(url)

    def new_events() -> list[str]:
        new = set(out.parent.glob(out.name + "*")) - before
        return [ch for f in sorted(new) for _u, ch, _d in read_log(f)]

    def listening() -> bool:  # a probe is in the new recording: the logger has subscribed
        lc.publish("RECORDER_PROBE", b"")
        return "RECORDER_PROBE" in new_events()

    try:
        _until(listening, "the recorder to subscribe")
        sent = _publish_run(url)
        _until(lambda: listening() and new_events().count("ROBOT_STATE") >= len(sent),
               "the run on disk")  # the logger flushes when an event comes: probes come
    finally:
        rec.terminate()
        rec.wait(timeout=HANG_S)
    return sent, sorted(out.parent.glob(out.name + "*"))


@pytest.mark.slow
def test_a_recording_replays_in_order_and_a_restart_never_overwrites(tmp_path, listen) -> None:
    port = next(_PORTS)
    url = f"udpm://239.255.76.67:{port}?ttl=0"
    out = tmp_path / "robot.lcmlog"
    sent, files = _recorded(url, out)
    assert len(files) == 1
    events = list(read_log(files[0]))
    assert [d for _u, ch, d in events if ch == "ROBOT_STATE"] == sent
    assert [u for u, _c, _d in events] == sorted(u for u, _c, _d in events)
    _sent2, files2 = _recorded(url, out)  # the recorder restarted: a second file
    assert len(files2) == 2 and files2[0] == files[0]
    assert list(read_log(files[0])) == events  # the first recording untouched

    target = f"udpm://239.255.76.68:{port + 1}?ttl=0"
    got = listen(target)
    report = replay([files[0]], target, speed=4.0)
    _until(lambda: len(got.on("ROBOT_STATE")) >= len(sent), "the replay to arrive")
    assert [d for _t, d in got.on("ROBOT_STATE")] == sent
    assert got.on("STOP") == []  # the station's commands stay out of a replay by default
    assert report.events == len(sent) and report.skipped == len(events) - len(sent)
    span = (events[-1][0] - events[0][0]) / 1e6
    assert 0 < report.log_span_s <= span

    got2 = listen(target)
    assert main(["replay", str(files[0]), "--lcm", target, "--speed", "0",
                 "--all-channels", "--quiet"]) == 0
    _until(lambda: len(got2.on("ROBOT_STATE")) >= len(sent), "the second replay to arrive")
    assert len(got2.on("STOP")) == 4 and len(got2.on("ROBOT_STATE")) == len(sent)


def test_replay_of_a_missing_or_foreign_file_is_bad_input(tmp_path, capsys) -> None:
    assert main(["replay", str(tmp_path / "nope.lcmlog")]) == 2
    foreign = tmp_path / "events.jsonl"
    foreign.write_text(json.dumps({"event": "started"}) + "\n")
    assert main(["replay", str(foreign)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "nope.lcmlog" in err[0] and "events.jsonl" in err[1], err
    assert main(["replay", str(foreign), "--speed", "-1"]) == 2
