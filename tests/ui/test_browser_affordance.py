"""Affordance adjustment from the browser: move the mug's transform control, plan again.

The gizmo is viser's WebGL transform control; a Playwright mouse drag on it depends on where
software WebGL draws its handles, so the drag is sent the way the gizmo itself sends it:
viser's client messages (drag start, pose update, drag end) through the page's websocket
(``window.__viserMutable.sendMessage``, the hook the input shim uses). The server side is the
real one: the station's callback, the control lock, the world model and the planner.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("playwright.sync_api")
from playwright.sync_api import expect
from tests.ui.browser import click, open_station, wait_until

pytestmark = pytest.mark.slow
SHIFT_M = np.array([0.0, 0.04, 0.0])

_DRAG = """([name, owner, wxyz, position]) => {
  const m = window.__viserMutable;
  m.sendMessage({type: "TransformControlsDragStartMessage", name, owner});
  m.sendMessage({type: "TransformControlsUpdateMessage", name, owner, wxyz, position});
  m.sendMessage({type: "TransformControlsDragEndMessage", name, owner});
}"""


def _has_node(page, name: str) -> bool:
    return bool(page.evaluate(
        "(n) => { const t = window.__viserSceneTree; return !!t && n in t.getState(); }", name))


def _grasp_target(station) -> np.ndarray:  # type: ignore[no-untyped-def]
    sct = station.session.task.sct
    state = next(s for s in sct.states if s.block == "grasp" and s.operation == "reach_position")
    return np.array(state.target.frame.pose_world.translation_m)


def test_dragging_the_mug_moves_the_next_plan(browser, station) -> None:
    page = open_station(browser, station.port)
    click(page, "Take control")
    expect(page.get_by_text("You hold control")).to_be_visible()
    click(page, "Plan")
    expect(page.get_by_text("Planned: 3 CATs.")).to_be_visible()
    before = _grasp_target(station)

    page.get_by_text("View", exact=True).click()
    page.get_by_text("Adjust affordances").click()
    wait_until(lambda: _has_node(page, "/adjust/red_mug"), "the mug's transform control")
    pose = station.session.world.instances["red_mug"].pose
    moved = [float(v) for v in np.asarray(pose.translation_m) + SHIFT_M]
    owner = str(station.lock.holder)
    page.evaluate(_DRAG, ["/adjust/red_mug", owner, [float(q) for q in pose.quat_wxyz], moved])

    expect(page.get_by_text("red_mug corrected; the next plan uses the new pose.")
           ).to_be_visible()
    expect(page.get_by_text("no plan yet")).to_be_visible()  # the old plan was dropped
    click(page, "Plan")
    expect(page.get_by_text("Planned: 3 CATs.")).to_be_visible()
    after = _grasp_target(station)
    assert np.allclose(after - before, SHIFT_M, atol=1e-6), (before, after)
    # The simulated mug did not move: only the operator's model of it.
    truth = station.session.sim.truth.object_pose("red_mug").translation_m
    assert np.linalg.norm(np.asarray(truth) + SHIFT_M - moved) < 0.01
    page.close()
