"""The operator station in a real browser: demo 1 in shared control and autonomy, keys, Stop.

One scenario, in the order an operator works: the scene renders (screenshot not blank), take
control, pick the demo goal, plan (the panel shows the plan and the SCT), hand over to the
Automaton and execute, take control back with the hand-over key, steer with held keys and
see the end effector move, hand over again, then press Stop and see the robot hold.
"""

from __future__ import annotations

import io
import os
import re
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("playwright.sync_api")
from playwright.sync_api import expect
from tests.ui.browser import (
    click,
    expect_status,
    focus_scene,
    open_station,
    text_field,
    wait_until,
)

pytestmark = pytest.mark.slow


def _hand(station) -> np.ndarray:
    return np.array(station.session.hand_pose().translation_m)


def _scene_has_nodes(page) -> bool:
    return bool(page.evaluate(
        "() => { const t = window.__viserSceneTree; if (!t) return false;"
        " return Object.keys(t.getState()).some(k => k.startsWith('/sim/')); }"))


def test_scene_renders(browser, station, tmp_path: Path) -> None:
    from PIL import Image

    page = open_station(browser, station.port)
    wait_until(lambda: _scene_has_nodes(page), "the simulated scene in the page")
    # Wait until the canvas shows the robot: enough distinct colours, not a blank background.
    out = Path(os.environ.get("COSTEER_UI_SCREENSHOT", tmp_path / "ui.png"))

    def rendered() -> bool:
        png = page.screenshot(path=str(out))
        pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))[:, :700]
        colours = len(np.unique(pixels.reshape(-1, 3) // 16, axis=0))
        return colours > 40 and float(pixels.std()) > 20.0

    wait_until(rendered, "a non-blank 3-D view")
    page.close()


def _log(station) -> str:
    return "\n".join(station.session.view().messages[-8:])


def _at_state(station, index: int) -> bool:
    current = station.session.view().current
    return current is not None and current >= index


def test_demo1_shared_auto_keys_stop(browser, station) -> None:
    page = open_station(browser, station.port)
    click(page, "Take control")
    expect(page.get_by_text("You hold control")).to_be_visible()

    # Goal from the pick list, then Plan: the panel shows the plan and the SCT.
    page.get_by_label("Reachable goals").click()
    page.get_by_role("option", name="(on red_mug lab_microwave)").click()
    expect(text_field(page, "Goal (PDDL)")).to_have_value("(on red_mug lab_microwave)")
    click(page, "Plan")
    expect(page.get_by_text(re.compile(r"plan for \(on red_mug lab_microwave\): 3 CATs, "
                                       r"16 states"))).to_be_visible()
    expect(page.get_by_text("_microwave.open(lab_microwave, edan_arm)").first).to_be_visible()

    # Execute in shared control: Space drives the path of state 1 (reach_full_pose).
    click(page, "Shared")
    click(page, "Execute")
    expect_status(page, r"Mode: SHARED .*running")
    focus_scene(page)
    page.keyboard.down("Space")
    try:
        wait_until(lambda: _at_state(station, 3), "Space to drive the path to state 3")
    finally:
        page.keyboard.up("Space")

    # State 3 steers in 3-D inside a cone: W moves the end effector ahead (+X).
    assert station.session.view().rows[3].operation == "reach_position"
    start = _hand(station)
    page.keyboard.down("KeyW")
    try:
        wait_until(lambda: _hand(station)[0] - start[0] > 0.005,
                   "the end effector to move ahead (+X) while W is held")
    finally:
        page.keyboard.up("KeyW")

    # Hand over to the Automaton with the key (test_browser_keyboard runs whole demos so).
    page.keyboard.press("KeyT")
    expect_status(page, r"Mode: AUTO .*running")

    # Take control back with the key, then hand over again with the switch.
    page.keyboard.press("KeyM")
    expect_status(page, r"Mode: SHARED .*running")
    click(page, "Auto")
    expect_status(page, r"Mode: AUTO .*running")

    # Stop: the run ends and the robot holds, whatever keys are held.
    click(page, "STOP")
    expect_status(page, r"STOPPED")
    wait_until(lambda: not station.session.running, "the run to end")
    assert "stopped by the operator" in str(station.session.result.fault)
    held = _hand(station)
    focus_scene(page)
    page.keyboard.down("KeyW")
    try:
        before = station.session.relay.time_s
        wait_until(lambda: station.session.relay.time_s - before > 1.0, "1 s of physics")
    finally:
        page.keyboard.up("KeyW")
    assert np.linalg.norm(_hand(station) - held) < 0.003
    page.close()


@pytest.fixture(scope="module")
def station3(kitchen: Path, cats_dir: Path):  # type: ignore[no-untyped-def]
    from tests.ui.conftest import make_station

    st = make_station(kitchen / "demo3.yaml", cats_dir)
    yield st
    st.close()


def test_demo3_to_the_goal_from_the_browser(browser, station3) -> None:
    """Start in shared control with the keyboard, hand over, and finish: the door is open."""
    page = open_station(browser, station3.port)
    click(page, "Take control")
    click(page, "Plan")
    expect(page.get_by_text("Planned: 1 CATs.")).to_be_visible()
    click(page, "Execute")
    expect_status(page, r"Mode: SHARED .*running")
    focus_scene(page)
    page.keyboard.down("Space")
    try:
        wait_until(lambda: _at_state(station3, 2), "Space to drive the path to the button")
    finally:
        page.keyboard.up("Space")
    page.keyboard.press("KeyT")
    expect(page.locator("p", has_text="Mode:").first).to_contain_text("done: goal reached")
    assert station3.session.result.goal_satisfied
    assert station3.session.sim.truth.door_angle_rad("lab_microwave") > 0.3
    # The symbolic state panel follows the block effects: the microwave is no longer enclosed.
    expect(page.locator("li code", has_text=re.compile(r"^\(enclosed lab_microwave\)$"))
           ).to_have_count(0)
    expect(page.locator("li code", has_text="(free edan_arm)")).to_have_count(1)
    page.close()
