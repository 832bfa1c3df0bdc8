"""The humanoid station in a real browser: take control, drag the walking goal (the steps
replan and are drawn), approve, and the G1 walks them in MuJoCo while the page watches.

The goal's gizmo is viser's WebGL transform control; as in ``test_browser_affordance.py``
the drag is sent the way the gizmo sends it (viser's client messages through the page's
websocket). Everything behind it is real: the station's callback, the control lock, the
footstep planner, the walking controller and the scene updates pushed to the page.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import numpy as np
import pytest

pytest.importorskip("playwright.sync_api")
from playwright.sync_api import expect
from tests.ui.browser import WAIT_S, click, wait_until
from tests.ui.test_browser_affordance import _DRAG, _has_node

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def humanoid() -> Iterator[object]:
    from costeer.ui.humanoid import HumanoidStation, WalkSession

    st = HumanoidStation(WalkSession("flat", realtime=True, steps_per_chunk=4), port=0,
                         shadows=False)
    yield st
    st.close()


def _pelvis_x(page) -> float:  # type: ignore[no-untyped-def]
    """Where the browser's scene has the pelvis (the pose the page was sent last)."""
    return float(page.evaluate(
        "() => { const p = window.__viserMutable.nodePoseData['/sim/pelvis'];"
        " return p && p.position ? p.position[0] : NaN; }"))


def test_drag_the_goal_approve_and_watch_the_walk(browser, humanoid) -> None:
    page = browser.new_page()
    page.goto(f"http://127.0.0.1:{humanoid.port}/")
    expect(page.get_by_role("button", name="STOP")).to_be_visible()
    click(page, "Take control")
    expect(page.get_by_text("You hold control")).to_be_visible()
    wait_until(lambda: _has_node(page, "/drag_goal"), "the walking goal's transform control")

    owner = str(humanoid.lock.holder)
    page.evaluate(_DRAG, ["/drag_goal", owner, [1.0, 0.0, 0.0, 0.0], [0.7, 0.1, 0.02]])
    expect(page.get_by_text(re.compile(r"Preview: \d+ steps\.")).first).to_be_visible()
    plan = humanoid.session.plan
    assert plan is not None and plan.reached
    wait_until(lambda: all(_has_node(page, f"/footsteps/{i}") for i in range(plan.n_steps)),
               "the planned footsteps drawn in the page")

    assert _pelvis_x(page) < 0.2
    click(page, "Approve")
    expect(page.get_by_text(re.compile(r"walked \d+ steps; the feet's midpoint")).first
           ).to_be_visible(timeout=4 * WAIT_S * 1000)
    feet = humanoid.session.walker.stance()
    assert np.linalg.norm(0.5 * (feet.left.xy + feet.right.xy) - [0.7, 0.1]) < 0.03
    wait_until(lambda: _pelvis_x(page) > 0.5, "the page's robot moved with the walk")
    page.close()
