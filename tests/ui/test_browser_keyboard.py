"""Demos 1 and 2 to their goals by a person at the keyboard, in a real browser.

Plan from the page, Execute in Shared, then steer as a person does: hold Space through the
path states, hold the translation keys the guide line names during the reach_position and
local_axis_motion states (:class:`tests.ui.keydriver.KeyDriver`, which reads only the page),
press T to hand a stretch to the Automaton and M to take it back. The button push (states 4
and 5) is always handed over: pushed by a key it trips the 60 N force limit in about half
the runs (docs/ui.md). The run ends with the goal
facts in the Symbolic state panel; the physics agrees (the mug is where the goal says).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

pytest.importorskip("playwright.sync_api")
from playwright.sync_api import Page, expect
from tests.ui.browser import WAIT_S, click, expect_status, focus_scene, open_station
from tests.ui.conftest import make_station
from tests.ui.keydriver import KeyDriver, read_guide

pytestmark = pytest.mark.slow
RUN_S = 2 * WAIT_S
"""A whole demo at the keyboard, in real time: bounds a hang on a loaded machine [s]."""


@pytest.fixture(scope="module")
def station2(kitchen: Path, cats_dir: Path) -> Iterator[object]:
    st = make_station(kitchen / "demo2.yaml", cats_dir)
    yield st
    st.close()


def _plan_and_execute(page: Page, goal: str) -> None:
    click(page, "Take control")
    expect(page.get_by_text("You hold control")).to_be_visible()
    page.get_by_label("Reachable goals").click()
    page.get_by_role("option", name=goal).click()
    click(page, "Plan")
    expect(page.get_by_text("Planned: 3 CATs.")).to_be_visible()
    click(page, "Shared")
    click(page, "Execute")
    expect_status(page, r"Mode: SHARED .*running")
    focus_scene(page)


def _log(station) -> str:  # type: ignore[no-untyped-def]
    return "\n".join(station.session.view().messages[-12:])


def _hand_over(page: Page, station, driver: KeyDriver, at: int, back_at: int) -> None:  # type: ignore[no-untyped-def]
    """Steer to state ``at``, press T; the Automaton steers until ``back_at``; press M."""
    driver.drive(lambda r: r.state >= at, f"state {at}")
    assert read_guide(page) is not None, f"the run ended before state {at}:\n{_log(station)}"
    page.keyboard.press("KeyT")
    expect_status(page, r"Mode: AUTO .*running")
    driver.drive(lambda r: r.state >= back_at, f"the Automaton to reach state {back_at}")
    page.keyboard.press("KeyM")
    expect_status(page, r"Mode: SHARED .*running")


def _finish(page: Page, station, driver: KeyDriver, goal: str) -> None:  # type: ignore[no-untyped-def]
    driver.drive(lambda r: False, "the goal", timeout_s=RUN_S)
    expect(page.locator("p", has_text="Mode:").first).to_contain_text(
        "done: goal reached", timeout=WAIT_S * 1000)
    assert read_guide(page) is None
    result = station.session.result
    assert result is not None and result.success and result.goal_satisfied, result
    assert result.switches >= 2  # handed over and taken back, at least once
    expect(page.locator("li code", has_text=re.compile(rf"^{re.escape(goal)}$"))).to_have_count(1)
    assert driver.pulses > 0 and driver.space_states


def test_demo1_at_the_keyboard(browser, station) -> None:
    page = open_station(browser, station.port)
    goal = "(on red_mug lab_microwave)"
    _plan_and_execute(page, goal)
    driver = KeyDriver(page)
    # By key: the approach (Space), the cone to the button. Push and back off: the Automaton.
    _hand_over(page, station, driver, at=4, back_at=6)
    # By key: the path to the mug (Space), into the grasp, the lift, the path to the
    # microwave (Space), the insert, the retreat.
    _finish(page, station, driver, goal)
    truth = station.session.sim.truth
    assert truth.door_angle_rad("lab_microwave") > 0.3
    page.close()


@pytest.mark.skipif(not os.environ.get("COSTEER_UI_ALL"),
                    reason="demo 2 at the keyboard takes 75-90 s: set COSTEER_UI_ALL=1")
def test_demo2_at_the_keyboard(browser, station2) -> None:
    page = open_station(browser, station2.port)
    goal = "(on red_mug lab_table)"
    _plan_and_execute(page, goal)
    driver = KeyDriver(page)
    _hand_over(page, station2, driver, at=4, back_at=6)  # the Automaton: the button
    # By key: the path into the microwave (Space), into the grasp, the lift.
    _hand_over(page, station2, driver, at=12, back_at=13)  # the Automaton: the path to the table
    _finish(page, station2, driver, goal)  # by key: lower (2 N), release, retreat
    page.close()
