"""The executor on a kinematic point robot: autonomy, shared control, block effects, log."""

from __future__ import annotations

import json

import numpy as np
import pytest

from costeer.execution import (
    Arbiter,
    Automaton,
    EventLog,
    Executor,
    ExecutorConfig,
    SimulatedUser,
)

from .scenario import WALL_X, press_robot, press_sct


def _run(user=None, auto=True, initial="auto", log=None, **cfg):  # type: ignore[no-untyped-def]
    robot = press_robot()
    arbiter = Arbiter(user, Automaton() if auto else None, initial=initial)
    ex = Executor(press_sct(), robot, arbiter, log=log or EventLog(),
                  config=ExecutorConfig(**cfg))
    return ex.run(), robot, ex


def test_automaton_completes_and_applies_block_effects(tmp_path) -> None:
    path = tmp_path / "run.jsonl"
    with EventLog(path) as log:
        result, robot, _ex = _run(log=log)
    assert result.success and result.goal_satisfied
    assert result.final_facts == ("(free bot)", "(pressed box)")
    assert result.states == 4 and result.switches == 0
    events = [json.loads(line) for line in path.read_text().splitlines()]
    left = [e for e in events if e["event"] == "state_left"]
    assert [e["state"] for e in left] == [0, 1, 2, 3]
    assert [e["cause"] for e in left] == ["fingers_done", "pose_reached", "force",
                                         "displacement"]
    effects = [e for e in events if e["event"] == "block_effect"]
    assert [e["block"] for e in effects] == ["prepare", "press", "back"]
    assert effects[0]["facts"] == []  # (not (free bot)) after the approach
    assert events[-1]["event"] == "finished" and events[-1]["success"] is True
    # it pushed into the wall (force), then backed off 5 cm along the wall's normal
    assert robot.hand.translation_m[0] < WALL_X - 0.04


def test_simulated_user_completes_in_shared_control() -> None:
    result, _robot, ex = _run(user=SimulatedUser(seed=3), auto=False, initial="user")
    assert result.success, result.fault
    assert result.goal_satisfied
    assert all(e["source"] == "user" for e in ex.log.of("state_left"))


def test_same_seed_same_run() -> None:
    a, _, _ = _run(user=SimulatedUser(seed=5), auto=False, initial="user")
    b, _, _ = _run(user=SimulatedUser(seed=5), auto=False, initial="user")
    c, _, _ = _run(user=SimulatedUser(seed=6), auto=False, initial="user")
    assert a.sim_time_s == b.sim_time_s
    assert a.sim_time_s != c.sim_time_s


def test_line_constraint_holds_the_set_point_on_the_line() -> None:
    """While pushing in shared control, the set-points reach the contact line and stay on it."""
    from costeer.execution import ticks

    seen = []
    original = ticks.Tick._move

    def spy(self, command, obs, snap, now):  # type: ignore[no-untyped-def]
        original(self, command, obs, snap, now)
        if self.state.index == 2:
            seen.append(self.T_w_set.translation_m.copy())

    ticks.Tick._move = spy
    try:
        result, _, _ = _run(user=SimulatedUser(seed=1), auto=False, initial="user")
    finally:
        ticks.Tick._move = original
    assert result.success
    pts = np.array(seen)
    off = np.hypot(pts[:, 1], pts[:, 2] - 0.5)
    first = int(np.argmax(off < 1e-9))  # entering, it glides onto the line in a few ticks
    assert first <= 5 and len(pts) > first + 10
    assert np.all(off[first:] < 1e-9)
    assert np.all(np.diff(off[: first + 1]) <= 1e-12)  # never moving away from it


def test_tick_times_are_recorded_for_every_tick() -> None:
    result, _, ex = _run()
    assert len(result.tick_s) == ex.tick
    assert all(t >= 0 for t in result.tick_s)


@pytest.mark.parametrize("rate_hz", [100.0, 500.0])
def test_runs_at_other_rates(rate_hz: float) -> None:
    result, _, ex = _run(rate_hz=rate_hz)
    assert result.success
    assert ex.dt_s == pytest.approx(1.0 / rate_hz)


@pytest.mark.parametrize("freeze", [
    pytest.param(True, marks=pytest.mark.slow),  # a full collection of the suite's heap: 6 s
    False,
])
def test_the_heap_is_frozen_for_the_run_and_released_after(freeze: bool) -> None:
    # A full garbage collection of the heap the planner and the simulator leave behind
    # took 100-400 ms inside one tick; the run moves it out of the collector's reach.
    import gc

    robot = press_robot()
    seen = []
    original_step = robot.step

    def step(duration_s: float) -> None:
        seen.append(gc.get_freeze_count())
        original_step(duration_s)

    robot.step = step  # type: ignore[method-assign]
    before = gc.get_freeze_count()
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"),
                  config=ExecutorConfig(freeze_gc=freeze))
    assert ex.run().success
    assert (min(seen) > before) if freeze else (max(seen) == before)
    assert gc.get_freeze_count() == before


def test_a_force_transition_hands_on_the_measured_pose_not_the_push() -> None:
    """Leaving a state on force stops pushing: the next state starts at the measured pose."""
    from costeer.execution import ticks

    handed = {}
    original = ticks.Tick.__init__

    def spy(self, ex, state, T_w_link_set, press=False):  # type: ignore[no-untyped-def]
        if state.index == 3:
            handed["set"] = T_w_link_set
            handed["measured"] = ex.robot.frame_pose(ex.hand_frame)
        original(self, ex, state, T_w_link_set, press)

    ticks.Tick.__init__ = spy  # type: ignore[method-assign]
    try:
        result, _robot, _ex = _run(user=SimulatedUser(seed=3), auto=False, initial="user")
    finally:
        ticks.Tick.__init__ = original  # type: ignore[method-assign]
    assert result.success, result.fault
    d_m, _ = handed["set"].distance_to(handed["measured"])
    assert d_m < 1e-9
    assert handed["measured"].translation_m[0] > WALL_X - 0.01  # in contact with the wall


def test_a_threshold_motion_stops_where_its_transition_fired() -> None:
    """A 1-D motion's threshold (the back-off's 5 cm) hands the measured pose on, not the
    set-point leading the arm (which would carry a swung door past the checked angle)."""
    from dataclasses import replace

    from costeer.execution import ticks
    from costeer.sct import SCT

    from .fakes import fingers

    base = press_sct()
    sct = SCT((*base.states, fingers(4, [0.0, 0.0], block="back")), base.blocks, base.plan,
              base.initial_facts, base.goal)
    sct = replace(sct, blocks=tuple(replace(b, last=4) if b.name == "back" else b
                                    for b in sct.blocks))
    handed = {}
    original = ticks.Tick.__init__

    def spy(self, ex, state, T_w_link_set, press=False):  # type: ignore[no-untyped-def]
        if state.index == 4:
            handed["set"] = T_w_link_set
            handed["measured"] = ex.robot.frame_pose(ex.hand_frame)
        original(self, ex, state, T_w_link_set, press)

    ticks.Tick.__init__ = spy  # type: ignore[method-assign]
    try:
        ex = Executor(sct, press_robot(), Arbiter(None, Automaton(), initial="auto"))
        result = ex.run()
    finally:
        ticks.Tick.__init__ = original  # type: ignore[method-assign]
    assert result.success, result.fault
    d_m, _ = handed["set"].distance_to(handed["measured"])
    assert d_m < 1e-9


def test_a_force_transition_holds_the_robot_before_the_measured_pose() -> None:
    """The controller's own eased set-point may still lead into the contact: hold drops it."""
    robot = press_robot()
    calls: list[tuple[str, float]] = []
    hold, command_pose = robot.hold, robot.command_pose

    def spy_hold() -> None:
        calls.append(("hold", robot.t))
        hold()

    def spy_pose(frame, T, **kw):  # type: ignore[no-untyped-def]
        calls.append(("pose", robot.t))
        command_pose(frame, T, **kw)

    robot.hold, robot.command_pose = spy_hold, spy_pose  # type: ignore[method-assign]
    arbiter = Arbiter(None, Automaton(), initial="auto")
    ex = Executor(press_sct(), robot, arbiter, log=EventLog())
    result = ex.run()
    assert result.success, result.fault
    t_force = next(e["t"] for e in ex.log.of("state_left") if e["cause"] == "force")
    at_force = [name for name, t in calls if abs(t - t_force) < 1e-9]
    assert "hold" in at_force and at_force.index("hold") < len(at_force) - 1
    assert at_force[at_force.index("hold") + 1] == "pose"


def test_fingers_that_creep_and_chatter_on_a_held_object_count_as_stalled() -> None:
    """Fingers squeezing something that turns slowly between the pads (a mug's handle) creep
    and chatter a little every tick: they have stopped closing, and the state ends on the
    stall, not on its timeout (the Jaco's handle grasp, demo 1 wide seed 4)."""
    from .fakes import PointRobot

    class Creeping(PointRobot):
        def step(self, duration_s: float) -> None:
            super().step(duration_s)
            if self.finger_stop is not None and np.all(self.fingers <= self.finger_stop):
                chatter = 5e-5 if round(self.t * 100) % 2 else -5e-5
                self.finger_stop -= 0.002 * duration_s  # the object turns in the pads
                self.fingers = np.full(2, self.finger_stop + chatter)

    robot = Creeping(objects={"box": press_robot().objects["box"]},
                     wall=press_robot().wall)
    robot.finger_stop = 0.03  # state 0 closes to 0.02: an object stops the fingers at 0.03
    ex = Executor(press_sct(), robot, Arbiter(None, Automaton(), initial="auto"))
    result = ex.run()
    assert result.success, result.fault
    first = ex.log.of("state_left")[0]
    assert first["cause"] == "fingers_stalled" and first["duration_s"] < 1.0
