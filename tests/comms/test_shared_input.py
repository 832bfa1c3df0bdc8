"""Shared control through LCM: the robot side's person source and the station's person.

Real LCM (a network per test). The station's input reaches the robot side's source stamped
in robot time, so the executor's 200 ms stale rule holds it when it is late; input made for
another SCT state is not applied; the station's simulated person steers from SCT_GUIDANCE,
and what it sends is what the robot side's source gives the executor.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.execution.monitors import SafetyLimits
from costeer.execution.observation import Observation
from costeer.execution.sources.guidance import FORCE_APPROACH_SPEED
from costeer.geometry import Pose
from costeer.remote import Bus, now_us
from costeer.remote.shared_input import RemoteOperatorSource, buttons_from_bits, buttons_to_bits
from costeer.remote.station_user import StationUser, observation_from_guidance

STALE_S = SafetyLimits().stale_after_s


@pytest.fixture(scope="module")
def sct(kitchen, cats_dir):
    from costeer.pipeline import load_inputs, plan_task

    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    return plan_task(world, library).sct


def _obs(sct, index: int, time_s: float = 10.0) -> Observation:
    """An observation of state ``index`` as the robot side's executor would make it."""
    from costeer.execution.mappings import make_mapping

    state = sct.states[index]
    here = Pose.from_xyz_quat([0.5, 0.0, 1.0], [1, 0, 0, 0])
    target = Pose.from_xyz_quat([0.6, 0.1, 1.0], [1, 0, 0, 0])
    return Observation(time_s=time_s, tick=1, state=state, state_time_s=1.0,
                       mapping=make_mapping(state.mapping.kind, state.mapping.axis),
                       T_w_actuated=here, T_w_measured=here, T_w_target=target,
                       T_w_entry=here, dt_s=0.01, steering="user")


def _input(axes, *, age_s: float = 0.0, state: int = -1, buttons=()) -> t.shared_input_t:
    msg = t.shared_input_t()
    msg.utime = now_us() - int(age_s * 1e6)
    msg.num_axes, msg.axes = 3, list(axes)
    msg.buttons, msg.state_index = buttons_to_bits(buttons), state
    return msg


def _deliver(source: RemoteOperatorSource, bus: Bus, msg) -> None:
    n = source.received
    bus.publish("SHARED_INPUT", msg)
    deadline = time.monotonic() + 5.0
    while source.received == n and time.monotonic() < deadline:
        time.sleep(0.01)
    assert source.received > n, "the input never arrived"


def _free_motion_state(sct) -> int:
    return next(s.index for s in sct.states
                if s.mapping.kind == "translation_3d" and s.transition.force is None)


def test_fresh_input_steers_and_late_input_is_stale_for_the_executor(networks, sct) -> None:
    url = networks[0]
    station = Bus(url)
    source = RemoteOperatorSource(url, "plan-1")
    try:
        i = _free_motion_state(sct)
        obs = _obs(sct, i)
        assert source.command(obs) is None  # nothing received: the executor holds
        _deliver(source, station, _input([0.5, -0.2, 0.1], state=i, buttons={"go"}))
        cmd = source.command(obs)
        assert cmd is not None
        np.testing.assert_allclose(cmd.axes, [0.5, -0.2, 0.1])
        assert "go" in cmd.buttons
        assert obs.time_s - cmd.time_s <= STALE_S  # fresh: the executor applies it
        _deliver(source, station, _input([0.5, 0.0, 0.0], age_s=0.6, state=i))
        late = source.command(obs)  # older than the one before: not taken
        np.testing.assert_allclose(late.axes, [0.5, -0.2, 0.1])
        time.sleep(STALE_S + 0.05)  # nothing new comes: the last input goes stale
        stale = source.command(obs)
        assert obs.time_s - stale.time_s > STALE_S
    finally:
        source.close()


def test_input_made_for_another_state_is_not_applied_and_force_states_are_capped(
        networks, sct) -> None:
    url = networks[0]
    station = Bus(url)
    source = RemoteOperatorSource(url, "plan-1")
    try:
        i = _free_motion_state(sct)
        _deliver(source, station, _input([0.9, 0.0, 0.0], state=i))
        assert source.command(_obs(sct, i + 1)) is None  # the person has not seen i + 1
        pushes = [s.index for s in sct.states if s.transition.force is not None]
        assert pushes, "demo 1 presses a button"
        j = pushes[0]
        _deliver(source, station, _input([0.0, 0.9, 0.0], state=j))
        obs = _obs(sct, j)
        cmd = source.command(obs)
        limit = float(obs.mapping.shaping.unshape(np.array([FORCE_APPROACH_SPEED]))[0])
        assert float(np.linalg.norm(cmd.axes)) <= limit + 1e-9 < 0.9
    finally:
        source.close()


def test_set_level_and_take_over_become_the_arbiters_hand_over_buttons(networks, sct) -> None:
    url = networks[0]
    station = Bus(url)
    source = RemoteOperatorSource(url, "plan-1")
    try:
        obs = _obs(sct, _free_motion_state(sct))
        for kind, arg, button in (("set_level", "supervised", "autonomy"),
                                  ("take_over", "", "manual")):
            cmd_msg = t.operator_command_t()
            cmd_msg.utime, cmd_msg.kind, cmd_msg.argument = now_us(), kind, arg
            station.publish("OPERATOR_COMMAND", cmd_msg)
            deadline = time.monotonic() + 5.0
            got = None
            while time.monotonic() < deadline:
                got = source.command(obs)
                if got is not None and button in got.buttons:
                    break
                time.sleep(0.02)
            assert got is not None and button in got.buttons
            again = source.command(obs)  # one-shot: delivered once
            assert again is None or button not in again.buttons
    finally:
        source.close()


def test_the_station_person_steers_from_the_guidance_the_robot_publishes(networks, sct) -> None:
    url = networks[0]
    guidance: list[t.sct_guidance_t] = []
    bus = Bus(url)
    bus.on("SCT_GUIDANCE", guidance.append)
    source = RemoteOperatorSource(url, "plan-7")
    try:
        i = _free_motion_state(sct)
        obs = _obs(sct, i)
        source.command(obs)  # a person steers: the source publishes the state's poses
        deadline = time.monotonic() + 5.0
        while not guidance and time.monotonic() < deadline:
            bus.poll(0.05)
        assert guidance and guidance[-1].sct_id == "plan-7"
        seen = observation_from_guidance(sct, guidance[-1])
        assert seen is not None and seen.state.index == i
        np.testing.assert_allclose(seen.T_w_target.translation_m, obs.T_w_target.translation_m)
        user = StationUser(sct, "plan-7", seed=3)
        user.on_guidance(guidance[-1])
        sample = user.sample()
        assert sample is not None and sample.state_index == i
        # the person pushes towards the target (+x, +y from here), whatever the tremor
        assert sample.axes[0] > 0.1 and sample.axes[1] > 0.0
        assert buttons_from_bits(sample.buttons) <= {"go", "back", "autonomy", "manual"}
        other = StationUser(sct, "another-plan")
        other.on_guidance(guidance[-1])
        assert other.sample() is None  # guidance of another SCT is not this person's
    finally:
        source.close()
