"""Several viewers, one controller, an access token, bad input, affordance markers.

A station served with a token: a browser without it may watch but cannot take control or
stop; the one with the token takes control and the others see who holds it; a wrong goal
shows a clear message and the station keeps serving; "Adjust affordances" puts transform
controls on the objects for the controller only; control is released explicitly.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

pytest.importorskip("playwright.sync_api")
from playwright.sync_api import expect
from tests.ui.browser import click, open_station, text_field, wait_until
from tests.ui.conftest import make_station

from costeer.ui.control import new_token

pytestmark = pytest.mark.slow
TOKEN = new_token()


@pytest.fixture(scope="module")
def guarded(kitchen: Path, cats_dir: Path) -> Iterator[object]:
    st = make_station(kitchen / "demo1.yaml", cats_dir, token=TOKEN)
    yield st
    st.close()


def _has_node(page, prefix: str) -> bool:
    return bool(page.evaluate(
        "(p) => { const t = window.__viserSceneTree; if (!t) return false;"
        " return Object.keys(t.getState()).some(k => k.startsWith(p)); }", prefix))


def test_token_control_lock_bad_goal_and_markers(browser, guarded) -> None:
    viewer = open_station(browser, guarded.port)
    operator = open_station(browser, guarded.port, f"?token={TOKEN}")

    # Without the token: watch only.
    click(viewer, "Take control")
    expect(viewer.get_by_text("not authorised").first).to_be_visible()
    click(viewer, "STOP")
    assert not guarded.session.relay.is_open
    text_field(viewer, "Access token").fill("not-the-token")
    click(viewer, "Unlock")
    expect(viewer.get_by_text("wrong access token")).to_be_visible()

    # With the token (from the URL, through the input shim): control.
    click(operator, "Take control")
    expect(operator.get_by_text("You hold control")).to_be_visible()
    expect(viewer.get_by_text("holds control; you are watching")).to_be_visible()

    # A bad goal: a clear message, and the station keeps serving.
    text_field(operator, "Goal (PDDL)").fill("(on red_mug")
    click(operator, "Plan")
    expect(operator.locator("p", has_text="Error:").first).to_contain_text("goal:1:")
    text_field(operator, "Goal (PDDL)").fill("(on red_mug lab_microwave)")
    click(operator, "Plan")
    expect(operator.get_by_text("Planned: 3 CATs.")).to_be_visible()

    # Affordance markers: transform controls for the controller only.
    operator.get_by_text("View", exact=True).click()
    operator.get_by_text("Adjust affordances").click()
    wait_until(lambda: _has_node(operator, "/adjust/lab_microwave"),
               "transform controls on the microwave")
    assert not _has_node(viewer, "/adjust/")

    # Release; now the viewer unlocks with the right token and takes control.
    click(operator, "Release control")
    text_field(viewer, "Access token").fill(TOKEN)
    click(viewer, "Unlock")
    expect(viewer.get_by_text("Token accepted")).to_be_visible()
    click(viewer, "Take control")
    expect(viewer.get_by_text("You hold control")).to_be_visible()
    wait_until(lambda: not _has_node(operator, "/adjust/"), "the markers to go with control")
    click(viewer, "STOP")
    wait_until(lambda: guarded.session.relay.is_open, "an authorised Stop")
    viewer.close()
    operator.close()
