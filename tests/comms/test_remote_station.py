"""The operator station over LCM against a real robot-side process (and real shapers).

:class:`~costeer.ui.remote_session.RemoteSession` is what ``costeer station --ui`` serves:
it plans here, plans the motions for review, sends the approved plan, shows the robot's
progress, pauses and resumes it; it offers the autonomy level the shapers' measured latency
supports; shared control by the station's simulated person runs demo 1 through the link.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from costeer.errors import InputError
from costeer.remote.local import end_processes as _end
from costeer.remote.local import free_udp_port


def _costeer(*args: str, **kw) -> subprocess.Popen:
    kw.setdefault("stdout", subprocess.DEVNULL)
    kw.setdefault("stderr", subprocess.DEVNULL)
    return subprocess.Popen([sys.executable, "-m", "costeer", *args], **kw)


def _until(cond: Callable[[], bool], what: str, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if cond():
            return
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout_s:.0f} s waiting for: {what}")


@pytest.fixture(scope="module")
def inputs(kitchen: Path, cats_dir: Path):
    from costeer.pipeline import load_inputs

    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    return world, library


def _session(inputs, url: str, **kw):
    from costeer.ui.remote_session import RemoteSession

    return RemoteSession(*inputs, url, **kw)


def test_without_a_robot_side_the_station_says_disconnected_and_refuses(inputs, networks):
    session = _session(inputs, networks[1], check_motions=False)
    try:
        assert not session.connected
        assert session.remote_view().robot == "robot disconnected"
        session.plan(session.goal_text)  # planning is the operator side's own
        assert session.task is not None and session.task.found
        with pytest.raises(InputError, match="robot disconnected"):
            session.execute()
        with pytest.raises(InputError, match="not reset from the station"):
            session.reset()
    finally:
        session.close()


@pytest.mark.slow
def test_plan_review_approve_pause_resume_and_done_with_a_robot_process(inputs, networks,
                                                                           tmp_path):
    url = networks[0]
    log = tmp_path / "robot.jsonl"
    robot = _costeer("robot", "--lcm", url, "--once", "--wait", "400", "--log", str(log))
    session = _session(inputs, url)
    try:
        _until(lambda: session.connected, "the robot side's state")
        session.plan(session.goal_text)
        _until(lambda: bool(session.remote_view().review), "the motions planned for review")
        review = session.remote_view().review
        assert any("reach_full_pose" in line and ": ok" in line for line in review)
        assert session.mode == "auto"  # no link measured: supervised autonomy is offered
        session.execute()  # the operator approves
        _until(lambda: (session.current_index() or -1) >= 3, "the robot runs the SCT")
        assert session.view().plan and session.view().rows  # the SCT and its progress
        session.command("pause")
        _until(lambda: session.stopped, "the robot holds, paused")
        index = session.current_index()
        time.sleep(1.5)
        assert session.current_index() == index and session.stopped  # holds while paused
        session.command("resume")
        _until(lambda: not session.stopped, "the robot moves again")
        _until(lambda: session.task is None and not session.running, "the run ends", 150)
        assert "(on red_mug lab_microwave)" in session.view().facts
        assert any("done, the goal reached" in m for m in session.messages)
        robot.wait(timeout=30)
        records = [json.loads(line) for line in log.read_text().splitlines()]
        assert records[-1]["event"] == "finished" and records[-1]["success"]
    finally:
        session.close()
        _end(robot)


@pytest.mark.slow
@pytest.mark.parametrize(("band", "offered"), [("1mbps-50ms", "shared"),
                                               ("100kbps-500ms", "auto")])
def test_the_station_offers_the_level_the_measured_link_supports(inputs, networks, band,
                                                                 offered):
    from costeer.comms.link import DRC_BANDS, LinkEmulator, LinkParams

    b = DRC_BANDS[band]
    params = LinkParams(rate_bps=b["rate_bps"], delay_s=b["delay_s"])
    pr, ps = free_udp_port(), free_udp_port()
    with LinkEmulator(("127.0.0.1", 0), ("127.0.0.1", 0), a_peer=("127.0.0.1", pr),
                      b_peer=("127.0.0.1", ps), a_to_b=params, b_to_a=params) as emu:
        a, bb = emu.addresses["a"], emu.addresses["b"]
        shapers = [
            _costeer("shaper", "--side", "robot", "--lcm", networks[0], "--listen",
                     f"127.0.0.1:{pr}", "--peer", f"{a[0]}:{a[1]}", "--quiet"),
            _costeer("shaper", "--side", "station", "--lcm", networks[1], "--listen",
                     f"127.0.0.1:{ps}", "--peer", f"{bb[0]}:{bb[1]}", "--quiet")]
        session = _session(inputs, networks[1], check_motions=False)
        try:
            _until(lambda: "band **" + band in session.remote_view().link,
                   f"the shaper detects {band}", 40)
            _until(lambda: session.mode == offered, f"the station offers {offered}", 10)
            assert session.remote_view().channels  # per-channel statistics, both sides
            assert "the link supports" in session.remote_view().offered
            other = "shared" if offered == "auto" else "auto"
            session.set_mode(other)  # the operator overrides; the link no longer decides
            time.sleep(2.5)
            assert session.mode == other
            assert "chosen by the operator" in session.remote_view().offered
        finally:
            session.close()
            _end(*shapers)


@pytest.mark.slow
def test_shared_control_by_the_station_person_runs_demo1_through_two_processes(networks,
                                                                                tmp_path):
    url = networks[0]  # one network: the processes and the person, not the shaper
    log = tmp_path / "robot.jsonl"
    robot = _costeer("robot", "--lcm", url, "--once", "--wait", "400", "--log", str(log))
    station = _costeer("station", "--lcm", url, "--level", "shared", "--seed", "1",
                       "--timeout", "400", "--quiet", stdout=subprocess.PIPE, text=True)
    try:
        out, _ = station.communicate(timeout=450)
        report = json.loads(out.strip().splitlines()[-1])
        assert report["success"], report
        robot.wait(timeout=30)
        records = [json.loads(line) for line in log.read_text().splitlines()]
        left = [r for r in records if r["event"] == "state_left"]
        assert left and all(r["source"] == "user" for r in left)  # the person steered
        causes = {r["cause"] for r in left}
        assert {"position_reached", "force"} <= causes  # reached by steering, pressed
        assert records[-1]["event"] == "finished" and records[-1]["success"]
    finally:
        _end(station, robot)


def test_the_operators_input_goes_out_on_shared_input_with_the_state_shown(inputs, networks):
    """The browser's (or device's) input of the control holder, as the station sends it in
    shared control: axes, time-stamped now, for the SCT state the robot's guidance shows."""
    import numpy as np

    from costeer.comms.lcmtypes import costeer_lcm as t
    from costeer.remote import Bus, now_us
    from costeer.remote.shared_input import pose_to_msg

    url = networks[1]
    robot = Bus(url)  # the robot side, played by the test over real LCM
    got: dict[str, list] = {"PLAN": [], "SHARED_INPUT": []}
    for channel, box in got.items():
        robot.on(channel, box.append)
    session = _session(inputs, url, check_motions=False)
    try:
        beat = t.heartbeat_t()
        beat.sender = "robot"

        def robot_side(status=None, guidance=None) -> None:
            beat.utime = now_us()
            robot.publish("ROBOT_HEARTBEAT", beat)
            for channel, msg in (("SCT_STATUS", status), ("SCT_GUIDANCE", guidance)):
                if msg is not None:
                    msg.utime = now_us()
                    robot.publish(channel, msg)
            robot.poll(0.05)

        _until(lambda: (robot_side(), session.connected)[1], "the robot's heartbeat", 20)
        session.plan(session.goal_text)
        session.set_mode("shared")
        session.execute()
        _until(lambda: (robot_side(), bool(got["PLAN"]))[1], "the approved plan", 20)
        plan = got["PLAN"][-1]
        assert plan.approved and plan.level == "shared"
        sct = session.task.sct
        index = next(s.index for s in sct.states if s.mapping.kind == "translation_3d")
        status = t.sct_status_t()
        status.sct_id, status.phase, status.level = plan.plan_id, "running", "shared"
        status.state_index, status.num_states = index, len(sct.states)
        g = t.sct_guidance_t()
        g.sct_id, g.state_index, g.steering = plan.plan_id, index, "user"
        for name in ("T_world_actuated", "T_world_measured", "T_world_target", "T_world_entry",
                     "T_world_entry_measured"):
            setattr(g, name, pose_to_msg(inputs[0].instance("red_mug").pose))

        def pushed() -> bool:
            session.source.update(np.array([0.3, 0.0, -0.2]), frozenset())
            robot_side(status, g)
            return any(abs(m.axes[0] - 0.3) < 1e-9 for m in got["SHARED_INPUT"])

        _until(pushed, "the operator's input on SHARED_INPUT", 20)
        sent = [m for m in got["SHARED_INPUT"] if abs(m.axes[0] - 0.3) < 1e-9]
        np.testing.assert_allclose(sent[-1].axes, [0.3, 0.0, -0.2])
        assert {m.state_index for m in sent} == {index}  # the state the operator was shown
        sent = sent[-1]
        assert abs(now_us() - sent.utime) < 5e6  # stamped at reading, on this clock
        # the guide line, from the robot's guidance (its own message: it may come later)
        _until(lambda: (robot_side(status, g), bool(session.view().guide))[1], "the guide", 20)
        n = len(got["SHARED_INPUT"])
        _until(lambda: (robot_side(status, g), len(got["SHARED_INPUT"]) > n + 20)[1],
               "more input", 20)  # the hands come off: the station's own 0.3 s rule
        assert np.allclose(got["SHARED_INPUT"][-1].axes, 0.0)
    finally:
        session.close()
