"""The browser command source: stale input holds still, short taps are not lost."""

from __future__ import annotations

import numpy as np

from costeer.ui.source import BrowserSource


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def test_fresh_input_then_stale_holds_still() -> None:
    clock = Clock()
    src = BrowserSource(stale_after_s=0.3, clock=clock)
    src.update(np.array([0.5, 0.0, -0.2]), {"go"})
    axes, buttons = src.current()
    assert np.allclose(axes, [0.5, 0.0, -0.2]) and buttons == {"go"}
    clock.t = 0.31
    axes, buttons = src.current()
    assert np.allclose(axes, 0.0) and buttons == frozenset()


def test_latched_buttons_are_delivered_once() -> None:
    clock = Clock()
    src = BrowserSource(clock=clock)
    src.update(np.zeros(3), {"autonomy"})
    src.update(np.zeros(3), set())  # released before any tick saw it
    assert "autonomy" in src.current()[1]

    command = src.command(_obs(False, "user"))
    assert command.pressed("autonomy") and command.time_s == 1.0
    assert not src.command(_obs(False, "user")).pressed("autonomy")


def test_press_and_clear() -> None:
    src = BrowserSource()
    src.press("manual")
    assert src.current()[1] == {"manual"}
    src.update(np.ones(3), set())
    src.clear()
    axes, buttons = src.current()
    assert np.allclose(axes, 0.0) and buttons == frozenset()


def _obs(force: bool, steering: str):  # type: ignore[no-untyped-def]
    from types import SimpleNamespace

    from costeer.execution.command import Shaping

    transition = SimpleNamespace(force=object() if force else None)
    return SimpleNamespace(state=SimpleNamespace(transition=transition), steering=steering,
                           mapping=SimpleNamespace(shaping=Shaping()), time_s=1.0)


def test_keys_push_gently_in_a_force_state() -> None:
    """A held key (0.7) is capped to the Automaton's contact speed while the person steers."""
    src = BrowserSource(stale_after_s=10.0)
    src.update(np.array([0.7, 0.0, 0.0]), set())
    assert np.allclose(src.command(_obs(False, "user")).axes, [0.7, 0, 0])
    capped = src.command(_obs(True, "user")).axes
    assert 0.2 < np.linalg.norm(capped) < 0.3 and capped[0] > 0
    # While the Automaton steers the stick is passed on whole: a push still takes over.
    assert np.allclose(src.command(_obs(True, "auto")).axes, [0.7, 0, 0])
