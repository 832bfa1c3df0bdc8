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

    class Obs:
        time_s = 1.0

    command = src.command(Obs())  # type: ignore[arg-type]
    assert command.pressed("autonomy") and command.time_s == 1.0
    assert not src.command(Obs()).pressed("autonomy")  # type: ignore[arg-type]


def test_press_and_clear() -> None:
    src = BrowserSource()
    src.press("manual")
    assert src.current()[1] == {"manual"}
    src.update(np.ones(3), set())
    src.clear()
    axes, buttons = src.current()
    assert np.allclose(axes, 0.0) and buttons == frozenset()
