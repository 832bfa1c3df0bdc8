"""Fault: the browser operator station (``costeer station --ui``) killed and restarted mid-task.

Real processes: ``costeer robot`` and the ``--ui`` station process on one LCM network (the
shapers and the link are ``tests/comms/test_station_attach.py``'s), driven in Chromium. The operator
plans, approves in supervised autonomy and the robot runs; the station process is killed
(SIGKILL); the robot holds (heartbeat lost). A new ``--ui`` station attaches to the
executing SCT: its page shows the robot's plan and SCT table with the held state marked,
the robot's status and why it holds; the robot holds until the operator presses Resume in
the new page, then the task runs to its end and the page says so.

Two races the test once lost (a clean-clone CI run, "the task never started"): Approve
pressed before the motions planned for review were shown is refused (the click raced the
check; it usually lost only because a loaded browser clicks late), so the test approves once
they are shown, as the operator must; and the held state is the one the robot reports once
the station attached (its executor may still enter the state it was preparing when the arm
was held), not the one the status showed at the hold's first sight.
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("playwright.sync_api")
from playwright.sync_api import expect
from tests.comms.conftest import _PORTS
from tests.comms.rig import GOAL, Watch
from tests.ui.browser import WAIT_S, click, open_station, text_field

from costeer.remote.local import end_processes

pytestmark = pytest.mark.slow


def _ui_station(url: str, tmp: Path, name: str) -> tuple[subprocess.Popen, int]:
    """``costeer station --ui`` on any free port; returns the process and its port."""
    proc = subprocess.Popen([sys.executable, "-m", "costeer", "station", "--ui", "--lcm", url,
                             "--port", "0"], stdout=subprocess.PIPE,
                            stderr=open(tmp / f"{name}.err", "w"), text=True)
    assert proc.stdout is not None
    found = None
    for line in proc.stdout:  # viser's banner, then "costeer: operator station ... at URL"
        found = re.search(r"^costeer: .* at http://127\.0\.0\.1:(\d+)/", line)
        if found:
            break
    if not found:
        proc.kill()
        proc.wait()
        raise AssertionError((tmp / f"{name}.err").read_text()[-500:])
    return proc, int(found.group(1))


def _shown_state(line) -> int | None:
    """The SCT state (1-based) a page's robot line shows, None before it shows one."""
    found = re.search(r"state (\d+)/12", line.first.inner_text()) if line.count() else None
    return int(found.group(1)) if found else None


def test_a_killed_ui_station_restarted_attaches_shows_the_held_sct_and_resumes(
        browser, tmp_path) -> None:
    url = f"udpm://239.255.76.68:{next(_PORTS) + 300}?ttl=0&recv_buf_size=4194304"
    robot = subprocess.Popen([sys.executable, "-m", "costeer", "robot", "--lcm", url, "--once",
                              "--wait", "600"], stdout=subprocess.DEVNULL,
                             stderr=open(tmp_path / "robot.err", "w"))
    try:
        watch = Watch(url)
        first, port = _ui_station(url, tmp_path, "first")
        try:
            page = open_station(browser, port)
            expect(page.get_by_text("robot connected").first).to_be_visible()
            click(page, "Take control")
            expect(page.get_by_text("You hold control")).to_be_visible()
            click(page, "Auto")  # supervised autonomy, whatever the link offers
            text_field(page, "Goal (PDDL)").fill(GOAL)
            click(page, "Plan")
            # Approval waits for the motions planned for review (they go with the plan): an
            # Approve pressed while they are planned is refused, and nothing would start.
            expect(page.get_by_text("Planned motions (for review)")).to_be_visible()
            click(page, "Approve and execute")
            expect(page.get_by_text("sent to the robot (supervised)").first).to_be_visible()
            assert watch.until(lambda: watch.running_at(1), WAIT_S), "the task never started"
            # the operator's machine dies mid-task, at once (with the page closed first, a run
            # under load got to state 9 of 12 before the robot held: near its end)
            first.send_signal(signal.SIGKILL)
            first.wait()
            page.close()
        finally:
            first.kill()
            first.wait()
        assert watch.until(lambda: watch.holding("heartbeat_lost"), 10), \
            "the robot did not hold when the station went silent"
        first_held = watch.status.state_index  # as the status said when the hold began
        moved: list[str] = []  # robot states not holding, before the operator's Resume
        watch.bus.on("ROBOT_STATE", lambda m: None if m.holding else moved.append("moved"))

        second, port = _ui_station(url, tmp_path, "second")
        try:
            page = open_station(browser, port)
            line = page.get_by_text(re.compile(
                r"robot connected · holding · state \d+/12 .* HOLDING \(heartbeat_lost\)"))
            expect(line).to_be_visible()
            expect(page.get_by_text("attached to the robot's executing plan").first
                   ).to_be_visible()
            # The arm holds at once, but the robot's executor may still enter the state it was
            # preparing when the hold began (its motion loaded at the state's entry, seconds
            # under load): the held state is the one the robot reports now, not at the hold.
            assert watch.until(lambda: _shown_state(line) == watch.status.state_index + 1,
                               WAIT_S), (f"the page shows state {_shown_state(line)}, the robot "
                                         f"holds in {watch.status.state_index + 1}")
            held_at = watch.status.state_index
            print(f"held: at state {first_held + 1} when the hold began, {held_at + 1} now")
            expect(page.get_by_text("executing (and (not (enclosed lab_microwave))")
                   ).to_be_visible()
            # the SCT table, the held state marked as the running one
            marked = page.locator("tr", has_text="\u25b6" + str(held_at))
            expect(marked).to_have_count(1)
            expect(marked).to_have_attribute("style", re.compile("ffe08a"))
            watch.until(lambda: False, 1.0)
            assert not moved and watch.holding("heartbeat_lost")  # held meanwhile
            click(page, "Take control")
            expect(page.get_by_text("You hold control")).to_be_visible()
            click(page, "Resume")  # the operator's approval to go on
            assert watch.until(lambda: bool(moved), 30), "the robot did not go on after Resume"
            expect(page.get_by_text("robot: done, the goal reached").first
                   ).to_be_visible(timeout=WAIT_S * 1000)
            assert watch.until(lambda: watch.status.phase == "done", 10)
            page.close()
        finally:
            second.send_signal(signal.SIGTERM)
            assert second.wait(timeout=30) == 0  # SIGTERM stops the --ui station cleanly
    finally:
        end_processes(robot)
