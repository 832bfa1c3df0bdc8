"""The humanoid station without a browser: the panel's handlers drive the real session
(footstep planner, walking controller in MuJoCo) through the station's control lock."""

from __future__ import annotations

import time
from collections.abc import Iterator
from types import SimpleNamespace

import numpy as np
import pytest

from costeer.errors import InputError
from costeer.ui.humanoid import HumanoidStation, WalkSession
from costeer.ui.humanoid.drawing import yaw_quat
from costeer.ui.humanoid.panel import HumanoidPanel

pytestmark = pytest.mark.slow


def _wait(condition, what: str, timeout_s: float = 120.0) -> None:  # type: ignore[no-untyped-def]
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.fixture(scope="module")
def station() -> Iterator[HumanoidStation]:
    st = HumanoidStation(WalkSession("step", realtime=False, steps_per_chunk=4), port=0,
                         shadows=False)
    yield st
    st.close()


def _panel(station: HumanoidStation, cid: int) -> HumanoidPanel:
    """A panel on the server's own GUI and scene (the same API as a client's)."""
    client = SimpleNamespace(client_id=cid, gui=station.server.gui, scene=station.server.scene)
    return HumanoidPanel(station, client)


def _nodes(station: HumanoidStation) -> set[str]:
    return set(station.server.scene._handle_from_node_name)


def test_only_the_holder_moves_the_goal_and_approves(station: HumanoidStation) -> None:
    watcher = _panel(station, 21)
    with pytest.raises(InputError, match="take control"):
        watcher.plan()
    watcher._guard(watcher.plan)()  # as the Plan button calls it: the panel says why
    assert "take control" in watcher._drawn["message"]
    with pytest.raises(InputError, match="take control"):
        station.approve(21)
    with pytest.raises(InputError, match="take control"):
        station.set_goal(21, 1.0, 0.0, 0.0)


def test_plan_draw_approve_walk_the_goal(station: HumanoidStation) -> None:
    panel = _panel(station, 7)
    station.take(7)
    panel.refresh(station.session.view())
    assert "/drag_goal" in _nodes(station)  # the holder's transform control on the floor
    panel.x.value, panel.y.value, panel.yaw.value = 0.6, 0.1, 0.2
    panel.plan()
    plan = station.session.plan
    assert plan is not None and plan.reached and plan.n_steps >= 2
    _wait(lambda: station.footsteps.count == plan.n_steps, "the planned steps drawn")
    assert {f"/footsteps/{i}" for i in range(plan.n_steps)} <= _nodes(station)

    # dragging the goal onto the step replans (the preview); the steps follow the goal
    panel.dragged((1.3, 0.0, 0.02), yaw_quat(0.0), final=True)
    dragged = station.session.plan
    assert dragged is not None and dragged is not plan and dragged.reached
    last_two = dragged.steps[-2:]
    mid = np.mean([s.xy for s in last_two], axis=0)
    assert np.linalg.norm(mid - [1.3, 0.0]) < 0.02 and all(s.z_m > 0.09 for s in last_two)
    assert (panel.x.value, panel.y.value) == (1.3, 0.0)
    _wait(lambda: station.footsteps.count == dragged.n_steps, "the replanned steps drawn")

    z0 = station.session.body_poses()[0][1][2]
    panel.approve()
    assert station.session.walking
    with pytest.raises(InputError, match="walking"):
        station.set_goal(7, 0.5, 0.0, 0.0)
    station.session.wait(300.0)
    view = station.session.view()
    assert not view.fell and view.walked_steps == dragged.n_steps
    feet = station.session.walker.stance()
    mid_now = 0.5 * (feet.left.xy + feet.right.xy)
    assert np.linalg.norm(mid_now - [1.3, 0.0]) < 0.03  # the robot stands at the goal
    assert feet.left.z_m > 0.09  # on the step
    pelvis_z = station.session.body_poses()[0][1][2]
    assert pelvis_z > z0 + 0.05  # the scene's poses followed the walk up the step
    _wait(lambda: station.footsteps.count == 0, "the walked plan cleared")


def test_an_unreachable_goal_cannot_be_approved(station: HumanoidStation) -> None:
    station.lock.take(7)
    station.session.max_steps = 2
    try:
        plan = station.set_goal(7, 2.2, 0.0, 0.0)
    finally:
        station.session.max_steps = 10
    assert not plan.reached
    with pytest.raises(InputError, match="does not reach"):
        station.approve(7)
    station.cancel(7)
    assert station.session.plan is None


def test_a_humanoid_world_gives_the_session_its_terrain() -> None:
    from costeer.humanoid.world_terrain import terrain_of_world
    from costeer.pipeline import load_inputs
    from costeer.resources import default_cats, library_dir

    world, _, _ = load_inputs(library_dir() / "kitchen" / "humanoid" / "demo1.yaml",
                              default_cats())
    session = WalkSession(terrain_of_world(world), name="demo1.yaml", realtime=False)
    try:
        before = session.set_goal(1.5, 0.0, 0.0)
        assert before.reached  # in front of the table
        with pytest.raises(InputError, match="off the terrain"):  # under the table
            session.set_goal(2.2, 0.0, 0.0)
        assert session.goal == (1.5, 0.0, 0.0) and session.plan is before  # as they were
    finally:
        session.close()
