"""Browser input -> the executor's normalised command: keys, gamepads, jog, junk, taps."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from costeer.ui.input import (
    KEY_SPEED,
    KEYS,
    Gamepad,
    InputSample,
    input_to_command,
    parse_input,
    tapped_buttons,
)


def _axes(**kw) -> np.ndarray:
    return input_to_command(InputSample(**kw))[0]


def test_no_input_holds_still() -> None:
    axes, buttons = input_to_command(InputSample())
    assert np.array_equal(axes, np.zeros(3)) and buttons == frozenset()


def test_keys_follow_the_users_frame() -> None:
    assert np.allclose(_axes(keys=frozenset({"KeyW"})), [KEY_SPEED, 0, 0])
    assert np.allclose(_axes(keys=frozenset({"ArrowLeft"})), [0, KEY_SPEED, 0])
    assert np.allclose(_axes(keys=frozenset({"KeyF"})), [0, 0, -KEY_SPEED])
    assert np.allclose(_axes(keys=frozenset({"KeyW", "KeyS"})), [0, 0, 0])
    assert np.allclose(_axes(keys=frozenset({"KeyW", "KeyA", "KeyR"})), [KEY_SPEED] * 3)


def test_buttons_of_keys() -> None:
    _, buttons = input_to_command(InputSample(keys=frozenset({"Space", "KeyT", "Escape"})))
    assert buttons == {"go", "autonomy", "stop"}


def test_standard_gamepad_sticks() -> None:
    # Left stick pushed up (negative y) and left (negative x); right stick up: +X, +Y, +Z.
    pad = Gamepad(axes=(-0.5, -1.0, 0.0, -0.25), buttons=(True, False, False, True),
                  standard=True)
    axes, buttons = input_to_command(InputSample(gamepads=(pad,)))
    assert np.allclose(axes, [1.0, 0.5, 0.25])
    assert buttons == {"go", "autonomy"}


def test_3d_joystick_axes_and_buttons() -> None:
    pad = Gamepad(axes=(0.2, -0.4, -0.6), buttons=(False, True), standard=False)
    axes, buttons = input_to_command(InputSample(gamepads=(pad,)))
    assert np.allclose(axes, [0.4, -0.2, 0.6])
    assert buttons == {"manual"}


def test_jog_is_a_key_press() -> None:
    assert np.allclose(_axes(jog=(0.0, 0.0, 1.0)), [0, 0, KEY_SPEED])


@settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])  # load: slow, not wrong
@given(st.lists(st.sampled_from(sorted(KEYS)), max_size=8),
       st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=6))
def test_axes_always_in_range(keys: list[str], pad_axes: list[float]) -> None:
    sample = parse_input({"keys": keys, "pads": [{"axes": pad_axes, "buttons": [],
                                                  "mapping": "standard"}]})
    axes, _ = input_to_command(sample)
    assert axes.shape == (3,) and np.all(np.isfinite(axes)) and np.all(np.abs(axes) <= 1.0)


def test_junk_payload_is_dropped_not_fatal() -> None:
    sample = parse_input({"keys": ["KeyW", 3, "KeyQ", None], "pads": "x", "jog": ["a", 1],
                          "token": 5, "seq": "7", "taps": {"KeyT": "1", "KeyM": 2, "Nope": 1}})
    assert sample.keys == {"KeyW"} and sample.gamepads == ()
    assert sample.jog == (0.0, 1.0, 0.0) and sample.token is None and sample.seq == 0
    assert sample.taps == {"KeyM": 2}
    assert parse_input({}).keys == frozenset()


def test_taps_count_presses_shorter_than_a_message() -> None:
    assert tapped_buttons({"KeyT": 1}, {"KeyT": 2, "KeyW": 5}) == {"autonomy"}
    assert tapped_buttons({"KeyT": 2}, {"KeyT": 2}) == frozenset()
    assert tapped_buttons({}, {"KeyX": 1, "KeyM": 1}) == {"stop", "manual"}
