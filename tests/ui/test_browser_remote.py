"""The operator station over LCM in a real browser: review, approve, watch, Stop.

``costeer station --ui`` serves :class:`~costeer.ui.remote_session.RemoteSession` with the
same panels as the embedded station; here against a real ``costeer robot`` process on its
own LCM network. The operator takes control, plans, sees the planned motions for review,
presses "Approve and execute", watches the robot's progress arrive, and presses Stop: the
robot side holds.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

pytest.importorskip("playwright.sync_api")
from playwright.sync_api import expect
from tests.ui.browser import click, open_station, text_field, wait_until

pytestmark = pytest.mark.slow
PORT = 27400 + (os.getpid() % 400) * 2
URL = f"udpm://239.255.76.67:{PORT}?ttl=0&recv_buf_size=4194304"


@pytest.fixture(scope="module")
def remote(kitchen: Path, cats_dir: Path) -> Iterator[object]:
    from costeer.pipeline import load_inputs
    from costeer.ui import OperatorStation
    from costeer.ui.remote_session import RemoteSession

    robot = subprocess.Popen([sys.executable, "-m", "costeer", "robot", "--lcm", URL,
                              "--once", "--wait", "300"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    station = OperatorStation(RemoteSession(world, library, URL), host="127.0.0.1", port=0,
                              shadows=False)
    yield station
    station.close()
    robot.terminate()
    robot.wait(timeout=10)


def test_review_approve_watch_and_stop_through_the_link(browser, remote) -> None:
    session = remote.session
    page = open_station(browser, remote.port)
    expect(page.get_by_text("robot connected").first).to_be_visible()
    click(page, "Take control")
    expect(page.get_by_text("You hold control")).to_be_visible()
    click(page, "Plan")
    expect(page.get_by_text("Planned motions (for review)")).to_be_visible(timeout=120_000)
    expect(page.get_by_text(re.compile(r"#1 reach_full_pose .*: ok"))).to_be_visible()
    assert not session.running  # nothing moves before the operator approves
    click(page, "Approve and execute")
    wait_until(lambda: (session.current_index() or -1) >= 1, "the robot runs the SCT", 120)
    expect(page.get_by_text(re.compile(r"robot connected · \w+ · state \d+/16"))
           ).to_be_visible()
    click(page, "STOP")
    wait_until(lambda: session.stopped, "the robot side holds after Stop", 30)
    expect(page.get_by_text("HOLDING (stop)")).to_be_visible()
    page.close()


def test_a_replanned_motion_is_shown_and_approved_in_the_browser(browser, kitchen, cats_dir,
                                                                 tmp_path) -> None:
    """The robot side's mug stands 4 cm from where the station's world model has it: the
    motion to it is replanned there, held, shown here with Approve / Reject; Approve runs it."""
    from costeer.pipeline import load_inputs
    from costeer.ui import OperatorStation
    from costeer.ui.remote_session import RemoteSession

    url = f"udpm://239.255.76.67:{PORT + 1}?ttl=0&recv_buf_size=4194304"
    moved = tmp_path / "moved.yaml"
    moved.write_text((kitchen / "demo1.yaml").read_text(encoding="utf-8").replace(
        "pose: {xyz: [0.72, -0.40, 0.72]", "pose: {xyz: [0.68, -0.40, 0.72]"), encoding="utf-8")
    robot = subprocess.Popen([sys.executable, "-m", "costeer", "robot", "--lcm", url,
                              "--world", str(moved), "--once", "--wait", "300"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    station = OperatorStation(RemoteSession(world, library, url), host="127.0.0.1", port=0,
                              shadows=False)
    session = station.session
    try:
        page = open_station(browser, station.port)
        expect(page.get_by_text("robot connected").first).to_be_visible(timeout=120_000)
        click(page, "Take control")
        text_field(page, "Goal (PDDL)").fill("(grasped red_mug edan_arm)")
        click(page, "Plan")
        expect(page.get_by_text("Planned motions (for review)")).to_be_visible(timeout=120_000)
        click(page, "Approve and execute")
        expect(page.get_by_text(re.compile(
            r"Replanned motion: #\d+ .*replanned because the goal as measured"))
        ).to_be_visible(timeout=120_000)
        expect(page.get_by_text("HOLDING (awaiting_approval)").first).to_be_visible()
        click(page, "Approve motion")
        wait_until(lambda: session.task is None and not session.running, "the run ends", 150)
        assert any("done, the goal reached" in m for m in session.messages)
        page.close()
    finally:
        station.close()
        if robot.poll() is None:
            robot.terminate()
        robot.wait(timeout=30)
