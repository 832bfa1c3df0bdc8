"""Supervised autonomy over the link: the robot side runs the motions the operator reviewed,
and holds for approval when it must plan a new one because the measured state differs.

The station plans from the shipped demo 1 (the mug where the world file has it); the robot
side's simulation has the mug 4 cm nearer the robot (its own world file), so the motion to
the mug's pre-grasp, approved for the mug where the station believed it, no longer ends at
the goal as measured: the robot plans it anew, holds, and sends it on ``MOTION_REQUEST``.
Real processes (``costeer robot``, ``costeer station``), real LCM.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from costeer.comms.lcmtypes import costeer_lcm as t

from .conftest import _PORTS
from .rig import Watch, launched

GRASP = "(grasped red_mug edan_arm)"
"""The mug's grasp alone: its first motion is the one that differs (a short run)."""


def _moved_world(kitchen: Path, tmp: Path) -> Path:
    """Demo 1 with the mug 4 cm nearer the robot: the robot side's simulation of it."""
    text = (kitchen / "demo1.yaml").read_text(encoding="utf-8")
    old = "pose: {xyz: [0.72, -0.40, 0.72]"
    assert old in text
    path = tmp / "moved.yaml"
    path.write_text(text.replace(old, "pose: {xyz: [0.68, -0.40, 0.72]"), encoding="utf-8")
    return path


def _records(log: Path) -> list[dict]:
    return [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]


def _costeer(*args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "costeer", *args], **kw)


def _headless_run(tmp: Path, kitchen: Path, url: str, log: Path,
                  replans: str) -> tuple[dict, int | None]:
    """``costeer robot`` on the moved world (logging to ``log``) and a headless ``costeer
    station`` answering replanned motions as ``replans`` says, on ``url``: the station's JSON
    report and the robot side's exit code, both processes ended."""
    robot = _costeer("robot", "--world", str(_moved_world(kitchen, tmp)), "--lcm", url,
                     "--once", "--wait", "300", "--log", str(log))
    station = _costeer("station", "--lcm", url, "--goal", GRASP, "--replans", replans,
                       "--timeout", "240", "--quiet", stdout=subprocess.PIPE, text=True)
    try:
        out, _ = station.communicate(timeout=280)
        code = robot.wait(timeout=60)
    finally:
        for p in (station, robot):
            if p.poll() is None:
                p.kill()
    return json.loads(out.strip().splitlines()[-1]), code


@pytest.mark.slow
def test_a_replanned_motion_holds_until_the_operator_approves_it_through_the_link(
        tmp_path, kitchen) -> None:
    moved = _moved_world(kitchen, tmp_path)
    with launched(tmp_path, next(_PORTS), robot_args=f"--world {moved}") as rig:
        watch = Watch(rig.station_url)
        requests: list[t.motion_request_t] = []
        watch.bus.on("MOTION_REQUEST", requests.append)
        station, err = rig.station("--timeout", "240", "--approve", stdin=subprocess.PIPE)
        try:
            assert watch.until(lambda: watch.holding("awaiting_approval"), 180), \
                "the robot never held for approval"
            assert watch.until(lambda: bool(requests), 10), "no MOTION_REQUEST arrived"
            req = requests[-1]
            assert req.status == "pending" and req.path.num_knots >= 2
            assert "goal as measured" in req.reason, req.reason
            index = watch.status.state_index
            watch.until(lambda: False, 3.0)  # no answer yet: it keeps holding, repeating
            assert watch.holding("awaiting_approval") and watch.status.state_index == index
            assert len({r.utime for r in requests if r.status == "pending"}) >= 2
            assert "approve the replanned motion" in err.read_text()
            station.stdin.write("y\n")  # the operator, at the station's terminal
            station.stdin.flush()
            assert watch.until(lambda: not watch.state.holding, 30), "approval did not release"
            out, _ = station.communicate(timeout=200)
        finally:
            if station.poll() is None:
                station.kill()
        report = json.loads(out.strip().splitlines()[-1])
        assert report["success"], report
        assert report["reviewed_motions"] >= 2
        assert [r["decision"] for r in report["motion_requests"]] == ["approved"]
        watch.until(lambda: False, 2.0)
        assert any(r.status == "approved" for r in requests)
    records = _records(rig.logs / "robot.jsonl")
    kinds = [r["event"] for r in records]
    assert "motion_as_approved" in kinds  # the motions before the mug: as reviewed
    held = kinds.index("held_for_approval")
    assert kinds[held + 1] == "motion_approved"
    assert kinds.index("motion_as_approved") < held
    assert records[held]["state"] == req.state_index
    assert records[-1]["event"] == "finished" and records[-1]["success"]


@pytest.mark.slow
def test_a_rejected_motion_stops_the_run_with_the_arm_held_and_the_log_kept(
        tmp_path, kitchen, networks) -> None:
    log = tmp_path / "robot.jsonl"
    report, robot_code = _headless_run(tmp_path, kitchen, networks[0], log, "reject")
    assert robot_code == 5  # the run failed
    assert not report["success"] and report["phase"] == "failed", report
    assert [r["decision"] for r in report["motion_requests"]] == ["rejected"]
    records = _records(log)  # every line whole
    kinds = [r["event"] for r in records]
    held = kinds.index("held_for_approval")
    assert kinds[held + 1] == "motion_rejected"
    assert "motion_planned" not in kinds[held:]  # the rejected motion never ran
    fault = next(r for r in records[held:] if r["event"] == "fault")
    assert "rejected" in fault["message"]
    entered = [r["state"] for r in records if r["event"] == "state_entered"]
    assert entered[-1] == records[held]["state"]  # it went no further
    assert records[-1]["event"] == "finished" and not records[-1]["success"]


@pytest.mark.slow
def test_with_local_replanning_allowed_the_robot_replans_without_holding(
        tmp_path, kitchen, networks) -> None:
    log = tmp_path / "robot.jsonl"
    report, _ = _headless_run(tmp_path, kitchen, networks[0], log, "local")
    assert report["success"], report
    assert report["motion_requests"] == [] and "awaiting_approval" not in report["holds"]
    kinds = [r["event"] for r in _records(log)]
    assert "motion_replanned_locally" in kinds and "held_for_approval" not in kinds


@pytest.mark.slow
def test_the_viser_station_shows_the_replanned_motion_and_only_the_holder_answers(
        tmp_path, kitchen, cats_dir, networks) -> None:
    from costeer.errors import InputError
    from costeer.pipeline import load_inputs
    from costeer.ui import OperatorStation
    from costeer.ui.remote_session import RemoteSession

    url = networks[0]
    log = tmp_path / "robot.jsonl"
    robot = _costeer("robot", "--world", str(_moved_world(kitchen, tmp_path)), "--lcm", url,
                     "--once", "--wait", "300", "--log", str(log))
    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    station = OperatorStation(RemoteSession(world, library, url), host="127.0.0.1", port=0,
                              shadows=False)
    session = station.session
    watch = Watch(url)

    def until(cond, what: str, timeout_s: float = 120.0) -> None:
        assert watch.until(cond, timeout_s), f"timed out waiting for: {what}"

    try:
        until(lambda: session.connected, "the robot side")
        assert station.lock.take(3)
        station.plan(3, GRASP)
        until(lambda: bool(session.remote_view().review), "the motions planned for review")
        station.execute(3)  # approve the plan (with its reviewed motions)
        until(lambda: bool(session.remote_view().replan), "the replanned motion shown")
        view = session.remote_view()
        assert "replanned because the goal as measured" in view.replan[0]
        assert "waiting for the control holder" in view.replan[1]
        assert len(view.replan_path_m) >= 2  # drawn in the 3-D view
        until(lambda: station.overlay.replan_m == view.replan_path_m, "the path drawn", 10)
        assert watch.holding("awaiting_approval")
        with pytest.raises(InputError):
            station.decide_motion(4, True)  # a watcher may not answer
        with pytest.raises(InputError):
            station.set_local_replan(4, True)
        watch.until(lambda: False, 1.0)
        assert watch.holding("awaiting_approval")
        station.decide_motion(3, True)
        until(lambda: not watch.state.holding, "the robot moving again", 30)
        until(lambda: session.task is None and not session.running, "the run ends", 150)
        assert any("done, the goal reached" in m for m in session.messages)
        assert not session.remote_view().replan_path_m  # cleared once decided
        until(lambda: not station.overlay.replan_m, "the drawn path removed", 10)
    finally:
        station.close()
        if robot.poll() is None:
            robot.terminate()
        robot.wait(timeout=30)
    kinds = [r["event"] for r in _records(log)]
    assert kinds[kinds.index("held_for_approval") + 1] == "motion_approved"
