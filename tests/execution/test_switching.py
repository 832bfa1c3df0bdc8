"""Hand-overs between a person and the Automaton, in both directions, at any tick."""

from __future__ import annotations

import numpy as np

from costeer.execution import (
    Arbiter,
    Automaton,
    Command,
    CommandSource,
    Executor,
    Observation,
    ScheduleEntry,
    SimulatedUser,
    parse_schedule,
)

from .scenario import press_robot, press_sct


class Pressing(CommandSource):
    """A simulated user that also presses buttons or grabs the stick at given ticks."""

    name = "user"
    is_person = True

    def __init__(self, presses: dict[int, str], grab_ticks: range = range(0)):
        self.inner = SimulatedUser(seed=2)
        self.presses = presses
        self.grab_ticks = grab_ticks

    def state_entered(self, obs: Observation) -> None:
        self.inner.state_entered(obs)

    def command(self, obs: Observation) -> Command:
        c = self.inner.command(obs)
        if obs.tick in self.presses:
            return Command(c.axes, c.buttons | {self.presses[obs.tick]}, obs.time_s)
        if obs.tick in self.grab_ticks:
            return Command(np.array([-0.9, 0.0, 0.0]), frozenset(), obs.time_s)
        return c


def _record_setpoints(ex: Executor) -> list[np.ndarray]:
    from costeer.execution import ticks

    seen: list[np.ndarray] = []
    original = ticks.Tick.once

    def once(self):  # type: ignore[no-untyped-def]
        out = original(self)
        seen.append(self.T_w_link_set.translation_m.copy())
        return out

    ticks.Tick.once = once  # type: ignore[method-assign]
    ex._restore = (ticks.Tick, original)  # type: ignore[attr-defined]
    return seen


def _run_recorded(ex: Executor):  # type: ignore[no-untyped-def]
    seen = _record_setpoints(ex)
    try:
        result = ex.run()
    finally:
        cls, original = ex._restore  # type: ignore[attr-defined]
        cls.once = original
    return result, np.array(seen)


def test_schedule_hands_over_and_back() -> None:
    arbiter = Arbiter(SimulatedUser(seed=4), Automaton(), initial="user",
                      schedule=[ScheduleEntry(1, 2, "auto")])
    ex = Executor(press_sct(), press_robot(), arbiter)
    result, points = _run_recorded(ex)
    assert result.success and result.switches == 2
    switched = ex.log.of("source_switched")
    assert [(e["previous"], e["source"], e["reason"], e["state"]) for e in switched] == [
        ("user", "auto", "schedule", 1), ("auto", "user", "schedule", 3)]
    assert [e["source"] for e in ex.log.of("state_left")] == ["user", "auto", "auto", "user"]
    # seamless: no set-point jump larger than one tick at the fastest mapping speed
    assert np.linalg.norm(np.diff(points, axis=0), axis=1).max() <= 0.15 * 0.01 + 1e-9


def test_buttons_hand_over_mid_state_in_both_directions() -> None:
    user = Pressing({30: "autonomy", 60: "manual"})
    ex = Executor(press_sct(), press_robot(), Arbiter(user, Automaton(), initial="user"))
    result, points = _run_recorded(ex)
    assert result.success and result.switches == 2
    switched = ex.log.of("source_switched")
    assert [(e["source"], e["reason"], e["tick"]) for e in switched] == [
        ("auto", "button:autonomy", 30), ("user", "button:manual", 60)]
    entered = {e["state"]: e["tick"] for e in ex.log.of("state_entered")}
    assert entered[1] < 30 < 60 < entered[2]  # both switches inside the path state
    assert np.linalg.norm(np.diff(points, axis=0), axis=1).max() <= 0.15 * 0.01 + 1e-9


def test_grabbing_the_stick_takes_over_from_the_automaton() -> None:
    user = Pressing({}, grab_ticks=range(40, 45))
    ex = Executor(press_sct(), press_robot(), Arbiter(user, Automaton(), initial="auto"))
    result = ex.run()
    assert result.success
    first = ex.log.of("source_switched")[0]
    assert (first["source"], first["reason"], first["tick"]) == ("user", "stick", 40)


def test_parse_schedule() -> None:
    import pytest

    from costeer.errors import InputError

    assert parse_schedule("3-5, 8") == (ScheduleEntry(3, 5), ScheduleEntry(8, 8))
    with pytest.raises(InputError):
        parse_schedule("5-3")
    with pytest.raises(InputError):
        parse_schedule("a-b")
