"""The operator station's handlers, called directly: table rows and fuzzing.

The contract: a request from a client without control is refused with an ``InputError`` (the
panel shows it) and changes nothing anyone else sees; junk input is dropped, never raised;
whatever the holder sends, the station keeps serving.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from costeer.errors import CosteerError, InputError
from costeer.geometry import Pose
from costeer.ui.input import InputSample, parse_input

from .contract import CATS, KITCHEN
from .strategies import FUZZ, json_values, pddl_texts

TOKEN = "s3cret-token"
HOLDER, WATCHER, STRANGER = 1, 2, 3
"""The holder and a watcher presented the token; the stranger did not."""



@pytest.fixture(scope="module")
def station():  # type: ignore[no-untyped-def]
    from costeer.pipeline import load_inputs
    from costeer.ui import OperatorStation, Session

    world, library, _ = load_inputs(KITCHEN / "demo1.yaml", CATS)
    st_ = OperatorStation(Session(world, library), host="127.0.0.1", port=0, token=TOKEN,
                          shadows=False)
    assert st_.lock.authorise(HOLDER, TOKEN) and st_.lock.authorise(WATCHER, TOKEN)
    st_.take(HOLDER)
    yield st_
    st_.close()


def snapshot(station) -> tuple:  # type: ignore[no-untyped-def]
    """Everything a request could change that other viewers see."""
    s, src = station.session, station.session.source
    with src._lock:
        source = (tuple(src._axes), src._held, tuple(sorted(src._latched)), src._stamp)
    return (s.mode, id(s.task), s.goal_text, id(s.world), s.running, s.relay.is_open,
            station.overlay.show_frames, station.lock.holder, source,
            tuple(m for m in s.messages if "viewer error" not in m))


# -- the table's rows ---------------------------------------------------------------------------
def test_a_watcher_toggling_show_frames_changes_nothing(station) -> None:
    before = snapshot(station)
    for cid in (WATCHER, STRANGER):
        with pytest.raises(InputError):
            station.set_frames_visible(cid, False)
    assert snapshot(station) == before and station.overlay.show_frames
    station.set_frames_visible(HOLDER, False)  # the holder decides for the shared scene
    assert not station.overlay.show_frames
    station.set_frames_visible(HOLDER, True)


class _Box:
    """A checkbox handle as the panel sees it."""

    def __init__(self, value: bool):
        self.value = value


def _panel(station, cid: int, frames: bool):  # type: ignore[no-untyped-def]
    from costeer.ui.panels import ClientPanel

    panel = ClientPanel.__new__(ClientPanel)  # the callbacks, without a browser
    panel.station, panel.cid, panel.frames = station, cid, _Box(frames)
    return panel


def test_a_watchers_show_frames_box_springs_back(station) -> None:
    watcher = _panel(station, WATCHER, frames=False)  # unticked by the watcher
    with pytest.raises(InputError, match="take control first"):
        watcher._frames_changed()
    assert watcher.frames.value is True and station.overlay.show_frames
    holder = _panel(station, HOLDER, frames=False)
    holder._frames_changed()
    assert holder.frames.value is False and not station.overlay.show_frames
    holder.frames.value = True
    holder._frames_changed()
    assert station.overlay.show_frames


def test_a_gamepad_axis_of_400_digits_is_dropped_not_raised(station) -> None:
    huge = int("4" * 400)
    payload = json.loads(json.dumps({"pads": [{"axes": [huge, -huge, 0.5, huge],
                                               "buttons": [huge], "mapping": "standard"}],
                                     "jog": [huge, 1e308, -huge], "seq": huge}))
    sample = parse_input(payload)
    assert sample.gamepads[0].axes[:3] == (0.0, 0.0, 0.5) and sample.jog[0] == 0.0
    station._input(HOLDER, sample)
    axes, _ = station.session.source.current()
    assert np.all(np.isfinite(axes)) and np.all(np.abs(axes) <= 1.0)
    station.session.source.clear()


def test_a_100k_goal_is_refused_and_not_echoed_to_everyone(station) -> None:
    before = len(station.session.messages)
    with pytest.raises(InputError) as err:
        station.plan(HOLDER, "(on red_mug " + "x" * 100_000 + ")")
    assert "the limit is 20000" in str(err.value) and len(str(err.value)) < 300
    # A long goal under the limit plans, and the log quotes it clipped.
    goal = "(and " + "(on red_mug lab_microwave) " * 700 + ")"
    assert len(goal) < 20_000
    station.plan(HOLDER, goal)
    new = list(station.session.messages)[before:]
    assert new and all(len(m) < 500 for m in new)


def test_a_goal_nested_3000_deep_is_bad_input_in_the_station(station) -> None:
    goal = "(not " * 3000 + "(open lab_microwave)" + ")" * 3000
    with pytest.raises(InputError, match="nested deeper than 100"):
        station.plan(HOLDER, goal)


def test_a_nan_pose_from_a_dragged_handle_is_refused(station) -> None:
    class Handle:
        position = (float("nan"), 0.0, 0.0)
        wxyz = (1.0, 0.0, 0.0, 0.0)

    panel = _panel(station, HOLDER, frames=True)
    world = station.session.world
    with pytest.raises(InputError, match="red_mug: the dragged pose is not valid"):
        panel._moved("red_mug", Handle())
    assert station.session.world is world


# -- fuzzing ------------------------------------------------------------------------------------
poses = st.builds(lambda xyz, q: Pose.from_xyz_quat(xyz, q),
                  st.tuples(*[st.floats(-5, 5)] * 3),
                  st.tuples(*[st.floats(0.1, 1)] * 4))
names = st.one_of(st.sampled_from(["red_mug", "lab_table", "edan_arm"]), st.text(max_size=20))
requests = st.one_of(
    st.tuples(st.just("plan"), pddl_texts),
    st.tuples(st.just("execute")),
    st.tuples(st.just("set_mode"), st.one_of(st.sampled_from(["auto", "shared"]), st.text())),
    st.tuples(st.just("reset")),
    st.tuples(st.just("move_instance"), names, poses),
    st.tuples(st.just("set_frames_visible"), st.booleans()),
    st.tuples(st.just("jog"), st.tuples(*[st.floats(-1, 1)] * 3)),
    st.tuples(st.just("take")),
    st.tuples(st.just("release")),
)
payloads = st.dictionaries(
    st.sampled_from(["keys", "pads", "jog", "seq", "taps", "token", "extra"]),
    json_values, max_size=6)
real_payloads = st.fixed_dictionaries({
    "keys": st.lists(st.sampled_from(["KeyW", "KeyX", "Escape", "KeyT", "KeyM", "Space",
                                      "Nope"]), max_size=4),
    "pads": st.lists(st.fixed_dictionaries({
        "axes": st.lists(st.one_of(st.floats(), st.integers(), st.text(max_size=3)),
                         max_size=6),
        "buttons": st.lists(st.one_of(st.booleans(), st.integers()), max_size=12),
        "mapping": st.sampled_from(["standard", "", "xinput"])}), max_size=2),
    "taps": st.dictionaries(st.sampled_from(["KeyX", "KeyT", "KeyM", "KeyQ"]),
                            st.integers(-5, 10**30), max_size=3),
    "seq": st.integers(min_value=-(10**20), max_value=10**20)})


@FUZZ
@given(request=requests)
def test_requests_without_control_change_nothing(station, request) -> None:
    name, *args = request
    for cid in (WATCHER, STRANGER):
        if name == "take" and cid == WATCHER and station.lock.holder is None:
            continue
        before = snapshot(station)
        try:
            getattr(station, name)(cid, *args)
        except InputError:
            pass
        assert snapshot(station) == before, (cid, request)
    with pytest.raises(InputError):
        station.stop(STRANGER)


@FUZZ
@given(payload=st.one_of(payloads, real_payloads))
def test_junk_input_is_dropped_and_strangers_move_nothing(station, payload) -> None:
    sample = parse_input(payload)
    assert isinstance(sample, InputSample)
    before = snapshot(station)
    station._input(STRANGER, sample)
    station._input(WATCHER, _without_stop(sample))
    assert snapshot(station) == before, payload


def _without_stop(sample: InputSample) -> InputSample:
    """A watcher may press Stop (anyone authorised may); everything else is the holder's."""
    from dataclasses import replace

    from costeer.ui.input import KEYS

    keys = frozenset(k for k in sample.keys if KEYS[k][1] != "stop")
    taps = {k: v for k, v in sample.taps.items() if KEYS[k][1] != "stop"}
    pads = tuple(replace(p, buttons=p.buttons[:9]) for p in sample.gamepads)
    return replace(sample, keys=keys, taps=taps, gamepads=pads)


@FUZZ
@given(payload=st.one_of(payloads, real_payloads), goal=pddl_texts)
def test_the_holder_cannot_break_the_station(station, payload, goal) -> None:
    station._input(HOLDER, parse_input(payload))
    axes, _ = station.session.source.current()
    assert np.all(np.isfinite(axes)) and np.all(np.abs(axes) <= 1.0)
    try:
        station.plan(HOLDER, goal)
    except CosteerError:
        pass
    station.session.source.clear()
    station.session.relay.close()
    assert station.lock.holder == HOLDER
    assert all(len(m) < 500 for m in station.session.messages)


def test_the_station_still_plans_after_the_fuzzing(station) -> None:
    task = station.session.plan("(on red_mug lab_microwave)")
    assert task.found and len(task.result.steps) == 3
